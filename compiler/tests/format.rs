//! The printer and `format_source`: snapshots of the formatted `stdlib/`,
//! `examples/` and the cases in `tests/format/`; on every fixture and on
//! random trees, formatting twice changes nothing, the re-parsed tree is the
//! same and the same comments come out; pest and logos agree on token
//! boundaries; bad and pathological input gives an error, never a panic.

use std::path::Path;

use pest::Parser as _;
use proptest::prelude::*;
use srm_compiler::ast::{File, Item, VisitSpans};
use srm_compiler::codes::Code;
use srm_compiler::lex::{self, Tok};
use srm_compiler::print::{format_number, print_file, print_file_annotated, print_rule};
use srm_compiler::{FormatError, arbitrary, comments, format_source, parse};

/// The grammar again, to read pest's own token spans.
#[derive(pest_derive::Parser)]
#[grammar = "../../grammar/srm.pest"]
struct Grammar;

/// The tree of `src` with spans cleared; panics on syntax errors.
fn tree(src: &str) -> File {
    let (mut file, diags) = parse(src);
    assert!(diags.is_empty(), "syntax errors in\n{src}\n{diags:?}");
    file.clear_spans();
    file
}

/// The three properties of a formatted text `out` of `src`: formatting it
/// again changes nothing, it parses to the same tree, it has the same
/// comments in the same order.
fn assert_faithful(src: &str, out: &str) {
    assert_eq!(
        format_source(out).as_deref(),
        Ok(out),
        "formatting twice changed\n{out}"
    );
    assert_eq!(tree(out), tree(src), "the tree changed:\n{src}\n---\n{out}");
    assert_eq!(
        comments::texts(out),
        comments::texts(src),
        "the comments changed:\n{out}"
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every `.srm` file of `stdlib/`, `examples/` and `tests/format/`.
fn fixtures() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut out = Vec::new();
    let mut stack = vec![
        root.join("stdlib"),
        root.join("examples"),
        root.join("compiler/tests/format"),
    ];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "srm") {
                out.push((path.display().to_string(), read(&path)));
            }
        }
    }
    out.sort();
    assert!(out.len() >= 3, "fixtures found: {out:?}");
    out
}

#[test]
fn snapshots_of_the_stdlib_and_the_examples() {
    insta::glob!("../..", "{stdlib,examples}/**/*.srm", |path| {
        insta::assert_snapshot!(format_source(&read(path)).unwrap());
    });
}

#[test]
fn snapshots_of_the_layout_cases() {
    insta::glob!("format/*.srm", |path| {
        insta::assert_snapshot!(format_source(&read(path)).unwrap());
    });
}

#[test]
fn every_fixture_formats_faithfully_and_stably() {
    for (name, src) in fixtures() {
        let out = format_source(&src).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_faithful(&src, &out);
    }
}

#[test]
fn crlf_input_formats_like_lf_input() {
    for (name, src) in fixtures() {
        let crlf = src.replace('\n', "\r\n");
        assert_eq!(format_source(&crlf), format_source(&src), "{name}");
    }
}

#[test]
fn the_papers_rule_prints_in_the_papers_layout() {
    let src = read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/paper_rule.srm"));
    let (file, _) = parse(&src);
    let Item::Rule(rule) = &file.items[0] else {
        panic!("a rule")
    };
    let expected = "\
RULE AvdFrontRobot (strength = 0.85)
IF    ( Stall = false AND
        No_of_tracks > 0 ) AND
EXIST ( Range < 2.5 AND
        Bearing = [-15, 15] AND
        Identity = Robot )
THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)
";
    assert_eq!(print_rule(rule), expected);
    assert_eq!(print_file(&file), expected);
}

#[test]
fn annotations_go_before_their_items() {
    let (file, _) = parse(
        "RULE A (strength = 0.5) THEN Action = X\nRULE B (strength = 0.25) IF S = true THEN Action = Y",
    );
    let out = print_file_annotated(&file, &|i| match i {
        0 => vec![
            "fired 312 times".into(),
            "born in generation 4\nby WidenInterval of X".into(),
        ],
        _ => vec![String::new()],
    });
    let expected = "\
// fired 312 times
// born in generation 4
// by WidenInterval of X
RULE A (strength = 0.5)
THEN  Action = X

//
RULE B (strength = 0.25)
IF    S = true
THEN  Action = Y
";
    assert_eq!(out, expected);
    assert_faithful(&out, &format_source(&out).unwrap());
}

#[test]
fn syntax_errors_are_refused_with_every_diagnostic() {
    let src = "RULE A (strength = ) THEN Action = X\nRULE B (strength = 1) IF THEN Action = Y\n";
    let Err(FormatError::Syntax(diags)) = format_source(src) else {
        panic!("refused")
    };
    assert_eq!(diags.len(), 2);
    assert!(
        diags
            .iter()
            .all(|d| d.code == Code::Syntax && !d.labels.is_empty())
    );
}

#[test]
fn a_second_comment_on_one_printed_line_moves_below_it() {
    let src = "RULE A (strength = 0.5) IF S = true // one\nAND // two\nT = false THEN Action = X\n";
    let out = format_source(src).unwrap();
    assert_eq!(
        out,
        "RULE A (strength = 0.5)\nIF    ( S = true AND // one\n        // two\n        T = false )\nTHEN  Action = X\n"
    );
}

#[test]
fn trailing_comments_align_in_display_columns() {
    // `ロボ` is two characters four columns wide; `é` one column.
    let src = "USE \"ロボ.srm\" // wide\nUSE \"robot.srm\" // narrow\nUSE \"é.srm\" // accent\n";
    assert_eq!(
        format_source(src).unwrap(),
        "USE \"ロボ.srm\"  // wide\nUSE \"robot.srm\" // narrow\nUSE \"é.srm\"     // accent\n"
    );
}

#[test]
fn blank_lines_are_kept_between_items_only_and_never_doubled() {
    let src = "PLATFORM P\nSENSOR A : bool\n\n\n\nSENSOR B : bool\n// b\n\nSENSOR C : bool\n\
               RULE R (strength = 1)\n\nIF A = true\n\nTHEN Action = X\n\n\n";
    let out = format_source(src).unwrap();
    assert_eq!(
        out,
        "PLATFORM P\nSENSOR A : bool\n\nSENSOR B : bool\n// b\n\nSENSOR C : bool\n\n\
         RULE R (strength = 1)\nIF    A = true\nTHEN  Action = X\n"
    );
}

#[test]
fn empty_and_comment_only_files() {
    assert_eq!(format_source("").unwrap(), "");
    assert_eq!(format_source(" \n\n").unwrap(), "");
    assert_eq!(
        format_source("\n// a   \n\n\n// b\n").unwrap(),
        "// a\n\n// b\n"
    );
}

/// A unit may not start with a keyword (the item would be ambiguous with the
/// next one: `SENSOR A : bool SENSOR ...`), so `arbitrary::unit` makes none.
#[test]
fn a_unit_does_not_start_with_a_keyword() {
    for bad in [
        "TRACK A : bool int",
        "TRACK A : bool int/%",
        "SENSOR A : bool RULE",
    ] {
        assert!(!parse(bad).1.is_empty(), "{bad} parsed");
    }
    let (file, diags) = parse("TRACK A : bool m/int");
    assert!(diags.is_empty(), "{diags:?}");
    let Item::Track(decl) = &file.items[0] else {
        panic!("{file:?}")
    };
    assert_eq!(decl.unit.as_ref().map(|u| u.name.as_str()), Some("m/int"));
}

#[test]
fn numbers_read_back_exactly() {
    let cases = [
        (0.85, "0.85"),
        (30.0, "30"),
        (-15.0, "-15"),
        (-0.0, "-0"),
        (0.1 + 0.2, "0.30000000000000004"),
        (1e-6, "0.000001"),
        (1e-7, "1e-7"),
        (1e15, "1000000000000000"),
        (1e16, "1e16"),
        (f64::MAX, "1.7976931348623157e308"),
        (5e-324, "5e-324"),
        (-2.5e-300, "-2.5e-300"),
    ];
    for (v, text) in cases {
        assert_eq!(format_number(v), text);
        assert_eq!(text.parse::<f64>().unwrap().to_bits(), v.to_bits());
    }
}

proptest! {
    #[test]
    fn any_finite_number_prints_as_one_number_token_that_reads_back(v in any::<f64>()) {
        prop_assume!(v.is_finite());
        let text = format_number(v);
        let toks = lex::tokens(&text);
        prop_assert_eq!(toks.len(), 1);
        prop_assert_eq!(toks[0].tok, Tok::Number);
        prop_assert_eq!(text.parse::<f64>().unwrap().to_bits(), v.to_bits());
    }

    #[test]
    fn random_trees_print_and_parse_back(file in arbitrary::file()) {
        let text = print_file(&file);
        prop_assert_eq!(tree(&text), file);
        prop_assert_eq!(format_source(&text), Ok(text.clone()));
    }

    #[test]
    fn random_layouts_format_to_the_canonical_text(
        file in arbitrary::file(),
        spaces in proptest::collection::vec(
            proptest::sample::select(vec![" ", "\n", "\t ", "  \n   ", "\r\n", "   "]), 1..64),
    ) {
        let canonical = print_file(&file);
        let mut messy = String::new();
        for (i, t) in lex::tokens(&canonical).iter().enumerate() {
            match t.tok {
                Tok::Space | Tok::Newline => messy.push_str(spaces[i % spaces.len()]),
                _ => messy.push_str(&canonical[t.span.clone()]),
            }
        }
        prop_assert_eq!(format_source(&messy), Ok(canonical));
    }

    #[test]
    fn random_comments_survive(
        file in arbitrary::file(),
        inserts in proptest::collection::vec((any::<proptest::sample::Index>(), any::<bool>()), 0..10),
    ) {
        let src = with_comments(&print_file(&file), &inserts);
        let out = format_source(&src).map_err(|e| TestCaseError::fail(format!("{e}\n{src}")))?;
        assert_faithful(&src, &out);
    }

    #[test]
    fn pest_and_logos_agree_on_random_files(
        file in arbitrary::file(),
        inserts in proptest::collection::vec((any::<proptest::sample::Index>(), any::<bool>()), 0..4),
    ) {
        assert_tokens_agree(&with_comments(&print_file(&file), &inserts));
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let src = String::from_utf8_lossy(&bytes);
        if let Ok(out) = format_source(&src) {
            assert_faithful(&src, &out);
        }
    }

    #[test]
    fn random_token_soup_never_panics(words in proptest::collection::vec(proptest::sample::select(SOUP), 0..60)) {
        let src = words.concat();
        if let Ok(out) = format_source(&src) {
            assert_faithful(&src, &out);
            assert_tokens_agree(&src);
        }
    }

    #[test]
    fn mutated_fixtures_never_panic(
        which in any::<proptest::sample::Index>(),
        edits in proptest::collection::vec(
            (any::<proptest::sample::Index>(), 0u8..3, proptest::sample::select(SOUP)), 1..4),
    ) {
        let all = fixtures();
        let mut src = all[which.index(all.len())].1.clone();
        for (at, kind, word) in edits {
            let toks = lex::tokens(&src);
            if toks.is_empty() {
                break;
            }
            let span = toks[at.index(toks.len())].span.clone();
            match kind {
                0 => src.replace_range(span, ""),
                1 => src.replace_range(span, word),
                _ => src.insert_str(span.start, word),
            }
        }
        if let Ok(out) = format_source(&src) {
            assert_faithful(&src, &out);
        }
    }
}

/// Pieces of `.srm` text, valid and not, for random soups and mutations.
const SOUP: &[&str] = &[
    "RULE ",
    "R ",
    "(strength = 0.5) ",
    "IF ",
    "THEN ",
    "Action = ",
    "X ",
    "AND ",
    "NOT ",
    "EXIST ",
    "( ",
    ") ",
    "[1, 2] ",
    "{A, B} ",
    "= ",
    "< ",
    ">= ",
    "-3.5e2 ",
    "// c\n",
    "\n",
    "\n\n",
    "\r\n",
    "SENSOR ",
    "S : bool ",
    "TRACK ",
    "T : real [0, 4] m ",
    "ACTION ",
    "NEEDS ",
    "USE ",
    "\"p.srm\" ",
    "PLATFORM ",
    ", ",
    "°",
    "\r",
    "\t",
];

/// `text` with a comment `// cK` inserted at chosen token boundaries: at
/// the end of the line (`trailing`) or on a line of its own. Units (`m/s`)
/// are single tokens to pest, so no comment goes next to a `/`.
fn with_comments(text: &str, inserts: &[(proptest::sample::Index, bool)]) -> String {
    let toks = lex::tokens(text);
    let gaps: Vec<usize> = (0..=toks.len())
        .filter(|&i| {
            let slash = |j: Option<usize>| {
                j.and_then(|j| toks.get(j))
                    .is_some_and(|t| t.tok == Tok::Slash)
            };
            !slash(i.checked_sub(1)) && !slash(Some(i))
        })
        .map(|i| toks.get(i).map_or(text.len(), |t| t.span.start))
        .collect();
    let mut at: Vec<(usize, bool, usize)> = inserts
        .iter()
        .enumerate()
        .map(|(k, (i, trailing))| (gaps[i.index(gaps.len())], *trailing, k))
        .collect();
    at.sort();
    let mut out = String::new();
    let mut last = 0;
    for (pos, trailing, k) in at {
        out.push_str(&text[last..pos]);
        out.push_str(&if trailing {
            format!(" // c{k}\n")
        } else {
            format!("\n// c{k}\n")
        });
        last = pos;
    }
    out.push_str(&text[last..]);
    out
}

#[test]
fn pest_and_logos_agree_on_the_fixtures() {
    for (_, src) in fixtures() {
        assert_tokens_agree(&src);
    }
}

/// Every token pest reports (names, numbers, paths, units, operators,
/// keywords) starts and ends on logos token boundaries, and is exactly one
/// logos token of the matching kind, except a unit (`m/s` is three).
fn assert_tokens_agree(src: &str) {
    let toks = lex::tokens(src);
    // Items one by one, cut where the parser cuts them.
    let starts: Vec<usize> = toks
        .iter()
        .filter(|t| t.tok.starts_item())
        .map(|t| t.span.start)
        .collect();
    let mut pairs = Vec::new();
    for (i, &start) in starts.iter().enumerate() {
        let text = &src[start..starts.get(i + 1).copied().unwrap_or(src.len())];
        let item = Grammar::parse(Rule::item_entry, text).unwrap_or_else(|e| panic!("{e}\n{src}"));
        pairs.extend(item.flatten().map(|p| (start, p)));
    }
    let mut checked = 0;
    for (base, pair) in pairs {
        let (s, e) = (base + pair.as_span().start(), base + pair.as_span().end());
        let kind = pair.as_rule();
        let expected = match kind {
            Rule::ident => Tok::Ident,
            Rule::number => Tok::Number,
            Rule::string => Tok::String,
            Rule::unit => {
                let start = toks.iter().position(|t| t.span.start == s);
                let end = toks.iter().position(|t| t.span.end == e);
                assert!(start.is_some() && end.is_some(), "unit {s}..{e} in\n{src}");
                checked += 1;
                continue;
            }
            Rule::op => match pair.as_str() {
                "=" => Tok::Eq,
                "<" => Tok::Lt,
                "<=" => Tok::Le,
                ">" => Tok::Gt,
                _ => Tok::Ge,
            },
            Rule::kw_platform => Tok::Platform,
            Rule::kw_use => Tok::Use,
            Rule::kw_sensor => Tok::Sensor,
            Rule::kw_track => Tok::Track,
            Rule::kw_action => Tok::Action,
            Rule::kw_needs => Tok::Needs,
            Rule::kw_rule => Tok::Rule,
            Rule::kw_if => Tok::If,
            Rule::kw_then => Tok::Then,
            Rule::kw_and => Tok::And,
            Rule::kw_not => Tok::Not,
            Rule::kw_exist => Tok::Exist,
            Rule::kw_strength
            | Rule::kw_action_lhs
            | Rule::kw_bool
            | Rule::kw_int
            | Rule::kw_real
            | Rule::kw_enum => Tok::Ident,
            _ => continue,
        };
        let tok = toks.iter().find(|t| t.span.start == s);
        assert!(
            tok.is_some_and(|t| t.span.end == e && t.tok == expected),
            "pest {kind:?} {s}..{e} `{}` is logos {tok:?} in\n{src}",
            pair.as_str()
        );
        checked += 1;
    }
    let code = toks.iter().filter(|t| !t.tok.is_trivia()).count();
    assert!(checked > 0 || code == 0, "nothing checked in\n{src}");
}

#[test]
fn truncated_fixtures_give_an_error_or_a_faithful_result() {
    for (_, src) in fixtures() {
        // Cut at every token boundary, and one character into every token.
        let cuts = lex::tokens(&src).into_iter().flat_map(|t| {
            let second = src[t.span.clone()].chars().next().map_or(0, char::len_utf8);
            [t.span.start, t.span.start + second]
        });
        for cut in cuts {
            let src = &src[..cut];
            if let Ok(out) = format_source(src) {
                assert_eq!(tree(&out), tree(src));
                assert_eq!(comments::texts(&out), comments::texts(src));
            }
        }
    }
}

#[test]
fn ten_thousand_nested_parentheses_are_an_error() {
    let src = format!(
        "RULE A (strength = 0.5) IF {}Stall = false{} THEN Action = X\n",
        "(".repeat(10_000),
        ")".repeat(10_000)
    );
    let Err(FormatError::Syntax(diags)) = format_source(&src) else {
        panic!("refused")
    };
    assert_eq!(diags[0].code, Code::TooDeep);
}

#[test]
fn a_ten_megabyte_file_formats() {
    // An evolved rulebase as the learner prints it: each rule annotated.
    let note = format!(
        "// {}\n",
        "fired 312 times, born in generation 4 by WidenInterval; ".repeat(4)
    );
    let rule = format!(
        "{note}{note}{note}RULE AvdFrontRobot (strength = 0.85) // the paper's\n\
         IF (Stall = false AND No_of_tracks > 0) AND\n\
         EXIST (Range < 2.5 AND Bearing = [-15, 15] AND Identity = Robot)\n\
         THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)\n"
    );
    let src = rule.repeat(10_000_000 / rule.len() + 1);
    assert!(src.len() >= 10_000_000);
    let out = format_source(&src).unwrap();
    assert_eq!(out.matches("RULE ").count(), src.matches("RULE ").count());
    assert_eq!(comments::texts(&out).len(), comments::texts(&src).len());
}

#[test]
fn a_rule_of_twenty_thousand_predicates_formats() {
    let src = format!(
        "RULE A (strength = 1) IF {}S = 1 THEN Action = X\n",
        "S = 1 AND ".repeat(20_000)
    );
    let out = format_source(&src).unwrap();
    assert_eq!(out.lines().count(), 1 + 20_001 + 1);
}
