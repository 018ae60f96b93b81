//! The type checker: a syntax tree and its vocabulary to checked rules in
//! normal form ([`CheckedRule`]), with every diagnostic of the file.
//!
//! Which vocabulary a file is checked against:
//! - `USE Pioneer3AT` names the standard vocabulary (`stdlib/pioneer3at.srm`);
//!   `USE "path.srm"` a vocabulary file, read by the caller's [`Resolver`]
//!   (relative to the using file). A used file may not itself `USE`; its
//!   rules, if any, are not part of the using file and are not checked.
//! - A file with neither `USE` nor declarations uses the standard vocabulary.
//! - A file with declarations and no `USE` is a vocabulary of its own.
//! - `USE` plus declarations: the declarations extend the used vocabulary.
//!
//! Errors never cascade: a `USE` that fails is reported once and the rules
//! are not checked; a broken declaration is reported once and the rules
//! using its name are left unchecked without an error of their own.

pub mod describe;
pub mod expect;
mod lint;
mod rule;
pub mod suggest;
mod typing;
mod vocab;

use std::collections::HashMap;
use std::sync::{Arc, OnceLock};

use crate::ast::{self, Item, UseDecl, UseTarget};
use crate::codes::Code;
use crate::cond::{CheckedExpect, CheckedRule};
use crate::diag::{self, Diagnostic};
use crate::lex::{self, Tok};
use crate::render::line_col;
use crate::verify;
use crate::vocab::{STANDARD_NAME, STANDARD_SOURCE, Vocabulary};

pub use lint::lint;
use vocab::Broken;
pub use vocab::vocabulary;

/// The result of checking a file.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The vocabulary the rules were checked against.
    pub vocab: Arc<Vocabulary>,
    /// The rules that checked without error, in source order.
    pub rules: Vec<CheckedRule>,
    /// The expectations that checked without error, in source order.
    pub expects: Vec<CheckedExpect>,
    /// The prover's verdict on each expectation, in their order; empty when
    /// they were not judged: the file has errors, or no rules.
    pub verdicts: Vec<verify::Verdict>,
    /// Every diagnostic, sorted by position.
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    /// Whether some diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Reads a vocabulary file named by `USE "path"`: given the path as written,
/// returns its text, or an error message.
pub type Resolver<'a> = &'a dyn Fn(&str) -> Result<String, String>;

/// What rules are checked against: a vocabulary, and the names whose
/// declarations had errors.
pub(crate) struct Scope<'a> {
    pub vocab: &'a Vocabulary,
    pub broken: &'a Broken,
}

/// The standard vocabulary, `stdlib/pioneer3at.srm`, built once.
pub fn standard_vocabulary() -> Arc<Vocabulary> {
    static STANDARD: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    STANDARD
        .get_or_init(|| {
            let (file, mut diags) = crate::parse(STANDARD_SOURCE);
            let (vocab, more) = vocabulary(&file);
            diags.extend(more);
            assert!(
                diags.is_empty(),
                "stdlib/pioneer3at.srm must check clean (a test ensures it): {diags:?}"
            );
            Arc::new(vocab)
        })
        .clone()
}

/// Checks one rule against `vocab`: the rule in normal form, or its errors.
/// Warnings about the rule are not returned (see [`check`]).
pub fn check_rule(rule: &ast::Rule, vocab: &Vocabulary) -> Result<CheckedRule, Vec<Diagnostic>> {
    let broken = Broken::default();
    match rule::check(
        rule,
        &Scope {
            vocab,
            broken: &broken,
        },
    ) {
        (Some(r), _) => Ok(r),
        (None, diags) => {
            let mut errors: Vec<Diagnostic> =
                diags.into_iter().filter(Diagnostic::is_error).collect();
            tidy(&mut errors);
            Err(errors)
        }
    }
}

/// Checks one expectation against `vocab` into normal form, or gives its
/// errors, as [`check_rule`] does a rule.
pub fn check_expect(
    expect: &ast::Expect,
    vocab: &Vocabulary,
) -> Result<CheckedExpect, Vec<Diagnostic>> {
    let broken = Broken::default();
    let scope = Scope {
        vocab,
        broken: &broken,
    };
    match rule::check_expect(expect, &scope) {
        (Some(e), _) => Ok(e),
        (None, diags) => {
            let mut errors: Vec<Diagnostic> =
                diags.into_iter().filter(Diagnostic::is_error).collect();
            tidy(&mut errors);
            Err(errors)
        }
    }
}

/// Parses and checks `src`: syntax errors and all other diagnostics
/// together, sorted by position. Rules that use a name whose declaration did
/// not parse get no error of their own for it, and a `USE` that did not
/// parse leaves the rules unchecked.
pub fn check_source(src: &str, resolve: Resolver) -> (ast::File, Checked) {
    let (file, mut diags) = crate::parse(src);
    let unparsed = if diags.is_empty() {
        Unparsed::default()
    } else {
        unparsed(src, &file)
    };
    let mut checked = check_with(&file, resolve, unparsed);
    diags.append(&mut checked.diagnostics);
    tidy(&mut diags);
    checked.diagnostics = diags;
    (file, checked)
}

/// A W403 (duplicate) or W404 (never fires) with its fix: deleting the
/// rule it is about, after which every state gets the action it got (a
/// shadowed rule never fires; a duplicate's twin does what it did).
fn with_deletion(d: Diagnostic, file: &ast::File) -> Diagnostic {
    if !matches!(d.code, Code::DuplicateRuleBody | Code::Shadowed) {
        return d;
    }
    let Some(at) = d.labels.iter().find(|l| l.primary).map(|l| l.span.clone()) else {
        return d;
    };
    let rule = file.items.iter().find_map(|i| match i {
        Item::Rule(r) if r.name.span == at => Some(r.span.clone()),
        _ => None,
    });
    match rule {
        Some(span) => d.fix(span, ""),
        None => d,
    }
}

/// What the items that did not parse would have declared, read from the
/// token stream.
#[derive(Default)]
struct Unparsed {
    /// A `USE` did not parse.
    uses: bool,
    /// The names of `SENSOR`, `TRACK` and `ACTION` items that did not parse.
    names: Broken,
}

fn unparsed(src: &str, file: &ast::File) -> Unparsed {
    let tokens: Vec<lex::Token> = lex::tokens(src)
        .into_iter()
        .filter(|t| !t.tok.is_trivia())
        .collect();
    let parsed = |at: usize| file.items.iter().any(|i| i.span().start == at);
    let mut out = Unparsed::default();
    for (i, t) in tokens.iter().enumerate() {
        let set = match t.tok {
            Tok::Use if !parsed(t.span.start) => {
                out.uses = true;
                continue;
            }
            Tok::Sensor => &mut out.names.sensors,
            Tok::Track => &mut out.names.tracks,
            Tok::Action => &mut out.names.actions,
            _ => continue,
        };
        if let Some(name) = tokens
            .get(i + 1)
            .filter(|n| n.tok == Tok::Ident && !parsed(t.span.start))
        {
            set.insert(src[name.span.clone()].to_string());
        }
    }
    out
}

/// Checks a whole file: its vocabulary (used and declared), every rule, and
/// the warnings across rules. All diagnostics, sorted by position.
pub fn check(file: &ast::File, resolve: Resolver) -> Checked {
    check_with(file, resolve, Unparsed::default())
}

fn check_with(file: &ast::File, resolve: Resolver, unparsed: Unparsed) -> Checked {
    let mut diags = Vec::new();
    let uses: Vec<&UseDecl> = file
        .items
        .iter()
        .filter_map(|i| if let Item::Use(u) = i { Some(u) } else { None })
        .collect();
    for extra in uses.iter().skip(1) {
        diags.push(
            Diagnostic::new(Code::DuplicateHeader, "more than one USE")
                .primary(extra.span.clone(), "a second vocabulary")
                .secondary(uses[0].span.clone(), "the vocabulary is named here")
                .help("a file uses one vocabulary: to add to it, declare SENSOR, TRACK or ACTION items after the USE"),
        );
    }
    let declares = !unparsed.names.is_empty()
        || file.items.iter().any(|i| {
            matches!(
                i,
                Item::Platform(_) | Item::Sensor(_) | Item::Track(_) | Item::Action(_)
            )
        });
    let base = match uses.first() {
        // The USE is reported as a syntax error: judging rules without it would cascade.
        None if unparsed.uses => Err(None),
        None if declares => Ok(None),
        None => Ok(Some(standard_vocabulary())),
        Some(u) => load_use(u, resolve).map(Some).map_err(Some),
    };
    let (vocab, mut broken) = match base {
        Ok(Some(base)) if !declares => (base, Broken::default()),
        Ok(base) => {
            let (v, broken, more) = vocab::extend(base.as_deref(), file);
            diags.extend(more);
            (Arc::new(v), broken)
        }
        Err(d) => {
            diags.extend(d);
            let (v, _, _) = vocab::extend(None, file);
            let vocab = Arc::new(v);
            diags.extend(duplicate_rule_names(file).into_iter().map(|(_, d)| d));
            tidy(&mut diags);
            return Checked {
                vocab,
                rules: Vec::new(),
                expects: Vec::new(),
                verdicts: Vec::new(),
                diagnostics: diags,
            };
        }
    };
    broken.extend(unparsed.names);

    let duplicates = duplicate_rule_names(file);
    let scope = Scope {
        vocab: &vocab,
        broken: &broken,
    };
    let mut rules = Vec::new();
    let mut expects = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        match item {
            Item::Rule(r) => {
                let (checked, more) = rule::check(r, &scope);
                diags.extend(more);
                match duplicates.iter().position(|(at, _)| *at == i) {
                    Some(_) => {}
                    None => rules.extend(checked),
                }
            }
            Item::Expect(e) => {
                let (checked, more) = rule::check_expect(e, &scope);
                diags.extend(more);
                if !duplicates.iter().any(|(at, _)| *at == i) {
                    expects.extend(checked);
                }
            }
            _ => {}
        }
    }
    diags.extend(duplicates.into_iter().map(|(_, d)| d));
    diags.extend(
        lint(&rules, &vocab)
            .into_iter()
            .map(|d| with_deletion(d, file)),
    );
    // Expectations judge the rules as a whole: not while some are broken.
    let mut verdicts = Vec::new();
    if !diags.iter().any(Diagnostic::is_error) && !rules.is_empty() {
        verdicts = verify::verify_all(&rules, &expects, &vocab, verify::DEFAULT_BUDGET);
        for (e, verdict) in expects.iter().zip(&verdicts) {
            diags.extend(expect::diagnostic(&rules, e, &vocab, verdict, None));
        }
    }
    tidy(&mut diags);
    Checked {
        vocab,
        rules,
        expects,
        verdicts,
        diagnostics: diags,
    }
}

/// Sorts diagnostics by position, and each one's labels by position too, so
/// that a report reads top to bottom (ariadne starts a new section, with a
/// misleading location, for a label above the one before it).
pub(crate) fn tidy(diags: &mut [Diagnostic]) {
    for d in diags.iter_mut() {
        d.labels.sort_by_key(|l| l.span.start);
    }
    diag::sort(diags);
}

/// E207 for each rule whose name an earlier rule has, and each
/// expectation whose name an earlier expectation has, with the item index.
fn duplicate_rule_names(file: &ast::File) -> Vec<(usize, Diagnostic)> {
    let mut first: HashMap<(&str, &str), &ast::Ident> = HashMap::new();
    let mut out = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        let (name, what) = match item {
            Item::Rule(r) => (&r.name, "rule"),
            Item::Expect(e) => (&e.name, "expectation"),
            _ => continue,
        };
        match first.get(&(what, name.name.as_str())) {
            Some(f) => out.push((
                i,
                Diagnostic::new(
                    Code::DuplicateRule,
                    format!("two {what}s are called `{}`", name.name),
                )
                .primary(name.span.clone(), "the name is used again here")
                .secondary(f.span.clone(), "first used here")
                .help(format!("rename one of the two {what}s")),
            )),
            None => {
                first.insert((what, &name.name), name);
            }
        }
    }
    out
}

/// The vocabulary a `USE` names, or the one error that says why it cannot
/// be used.
fn load_use(u: &UseDecl, resolve: Resolver) -> Result<Arc<Vocabulary>, Diagnostic> {
    let (path, span) = match &u.target {
        UseTarget::Builtin(id) if id.name == STANDARD_NAME => return Ok(standard_vocabulary()),
        UseTarget::Builtin(id) => {
            let d = Diagnostic::new(
                Code::UnknownVocabulary,
                format!("unknown vocabulary `{}`", id.name),
            )
            .primary(id.span.clone(), "no vocabulary has this PLATFORM name");
            return Err(match suggest::closest(&id.name, [STANDARD_NAME]) {
                Some(c) => d.help(format!("did you mean `{c}`?")).fix(id.span.clone(), c),
                None => d.help(format!(
                    "the standard vocabulary is `{STANDARD_NAME}`; name a vocabulary file by its path in quotes: `USE \"my_robot.srm\"`"
                )),
            });
        }
        UseTarget::Path { path, span } => (path, span.clone()),
    };
    let text = resolve(path).map_err(|e| {
        Diagnostic::new(
            Code::UseUnreadable,
            format!("cannot read vocabulary `{path}`: {e}"),
        )
        .primary(span.clone(), "this file cannot be read")
        .help("the path is relative to this file; `USE Pioneer3AT` names the standard vocabulary")
    })?;
    let (used, mut errors) = crate::parse(&text);
    let (vocab, more) = vocabulary(&used);
    errors.extend(more.into_iter().filter(Diagnostic::is_error));
    diag::sort(&mut errors);
    if let Some(first) = errors.first() {
        let at = line_col(&text, first.offset());
        return Err(Diagnostic::new(
            Code::UseHasErrors,
            format!(
                "`{path}` has errors: {}:{}: {}",
                at.line, at.column, first.message
            ),
        )
        .primary(span, "this vocabulary does not check")
        .help(format!(
            "run `srmc check` on `{path}` to see all its errors"
        )));
    }
    if let Some(inner) = used.items.iter().find(|i| matches!(i, Item::Use(_))) {
        let at = line_col(&text, inner.span().start);
        return Err(Diagnostic::new(
            Code::UseChained,
            format!("`{path}` uses another vocabulary (at {}:{}); a used vocabulary must be self-contained", at.line, at.column),
        )
        .primary(span, "this vocabulary has a USE of its own")
        .help("copy the declarations it needs into it, or USE the other vocabulary here and declare the additions in this file"));
    }
    Ok(Arc::new(vocab))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn files(path: &str) -> Result<String, String> {
        match path {
            "arm.srm" => Ok("PLATFORM Arm\nSENSOR Holding : bool\nTRACK Dist : real [0, 1] m\nACTION Grab NEEDS EXIST (Dist < 0.1)".into()),
            "broken.srm" => Ok("PLATFORM B\nSENSOR A : real [1, 0]\nSENSOR A : bool".into()),
            "chained.srm" => Ok("USE Pioneer3AT\nSENSOR Extra : bool".into()),
            _ => Err("no such file".into()),
        }
    }

    fn codes(src: &str) -> Vec<Code> {
        check_source(src, &files)
            .1
            .diagnostics
            .iter()
            .map(|d| d.code)
            .collect()
    }

    const PAPER: &str = include_str!("../../../examples/paper_rule.srm");

    #[test]
    fn the_paper_and_the_stdlib_check_clean() {
        let (_, c) = check_source(PAPER, &files);
        assert_eq!(c.diagnostics, []);
        assert_eq!(c.rules.len(), 1);
        assert!(
            Arc::ptr_eq(&c.vocab, &standard_vocabulary()),
            "no copy of the standard vocabulary"
        );
        let (_, c) = check_source(STANDARD_SOURCE, &files);
        assert_eq!(c.diagnostics, []);
        assert_eq!(*c.vocab, *standard_vocabulary());
    }

    #[test]
    fn use_names_the_vocabulary() {
        let rule =
            "RULE R (strength = 0.5) IF Holding = false AND EXIST (Dist < 0.05) THEN Action = Grab";
        assert_eq!(codes(&format!("USE \"arm.srm\"\n{rule}")), []);
        assert_eq!(
            codes(rule),
            [
                Code::UnknownFeature,
                Code::UnknownFeature,
                Code::UnknownAction
            ],
            "the standard one by default"
        );
        assert_eq!(codes(&format!("USE Pioneer3AT\n{PAPER}")), []);
        let (_, c) = check_source(&format!("USE \"arm.srm\"\n{rule}"), &files);
        assert_eq!(c.vocab.platform, "Arm");
    }

    #[test]
    fn a_failing_use_is_one_error_at_the_use() {
        let rule = "\nRULE R (strength = 0.5) IF Nothing = 1 THEN Action = Nowhere";
        assert_eq!(
            codes(&format!("USE Pioner3AT{rule}")),
            [Code::UnknownVocabulary]
        );
        assert_eq!(
            codes(&format!("USE \"missing.srm\"{rule}")),
            [Code::UseUnreadable]
        );
        assert_eq!(
            codes(&format!("USE \"chained.srm\"{rule}")),
            [Code::UseChained]
        );
        let (_, c) = check_source(&format!("USE \"broken.srm\"{rule}"), &files);
        let [d] = c.diagnostics.as_slice() else {
            panic!("{:?}", c.diagnostics)
        };
        assert_eq!(d.code, Code::UseHasErrors);
        assert_eq!(
            d.message,
            "`broken.srm` has errors: 2:12: the declared range is empty"
        );
        assert_eq!(
            d.help.as_deref(),
            Some("run `srmc check` on `broken.srm` to see all its errors")
        );
        let help = check_source("USE Pioner3AT", &files).1.diagnostics[0]
            .help
            .clone();
        assert_eq!(help.as_deref(), Some("did you mean `Pioneer3AT`?"));
    }

    #[test]
    fn declarations_make_a_vocabulary_or_extend_the_used_one() {
        let own = "PLATFORM Mini\nSENSOR Bumped : bool\nACTION Stop\nRULE R (strength = 0.5) IF Bumped = true THEN Action = Stop";
        assert_eq!(codes(own), []);
        assert_eq!(
            codes(&format!(
                "{own}\nRULE S (strength = 0.5) IF Stall = true THEN Action = Stop"
            )),
            [Code::UnknownFeature]
        );
        let extended = "USE Pioneer3AT\nSENSOR Bumped : bool\nRULE R (strength = 0.5) IF Bumped = true AND Stall = false THEN Action = ConsumeTarget";
        assert_eq!(codes(extended), []);
        let (_, c) = check_source(extended, &files);
        assert_eq!(c.vocab.sensors.len(), 4);
        assert_eq!(
            codes("USE Pioneer3AT\nTRACK Range : real [0, 8] m"),
            [Code::DuplicateDecl]
        );
    }

    #[test]
    fn one_use_and_one_platform_at_most() {
        assert_eq!(
            codes("USE Pioneer3AT\nUSE Pioneer3AT"),
            [Code::DuplicateHeader]
        );
        assert_eq!(codes("PLATFORM A\nPLATFORM B"), [Code::DuplicateHeader]);
    }

    #[test]
    fn broken_declarations_do_not_cascade_into_rules() {
        let src = "SENSOR Bad : real [1, 0]\nACTION Worse (P : bool)\nACTION Ok\n\
                   RULE R (strength = 0.5) IF Bad < 0.5 THEN Action = Worse (P = 1)\n\
                   RULE S (strength = 0.5) IF Bad > 0.5 THEN Action = Ok";
        let (_, c) = check_source(src, &files);
        let codes: Vec<Code> = c.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::EmptyDeclRange, Code::ParamType]);
        assert!(
            c.rules.is_empty(),
            "rules using broken names are not checked rules"
        );
    }

    #[test]
    fn items_that_do_not_parse_cause_no_errors_in_the_rules() {
        let rule = "RULE R (strength = 0.5) IF Battery < 3 THEN Action = Dock (Speed = 1)";
        let broken = format!(
            "USE Pioneer3AT\nSENSOR Battery : real [0, 100] %%\nACTION Dock (Speed : real [0 1])\n{rule}"
        );
        assert_eq!(codes(&broken), [Code::Syntax, Code::Syntax]);
        let fixed = format!(
            "USE Pioneer3AT\nSENSOR Battery : real [0, 100] %\nACTION Dock (Speed : real [0, 1])\n{rule}"
        );
        assert_eq!(codes(&fixed), []);
        let src =
            "USE \"arm.srm\" junk\nRULE R (strength = 0.5) IF Holding = true THEN Action = Grab";
        assert_eq!(codes(src), [Code::Syntax]);
    }

    #[test]
    fn duplicate_rule_names_are_errors_with_both_places() {
        let src = "RULE A (strength = 0.5) THEN Action = ConsumeTarget\nRULE A (strength = 0.4) IF Stall = true THEN Action = ConsumeTarget";
        let (_, c) = check_source(src, &files);
        let [d] = c.diagnostics.as_slice() else {
            panic!("{:?}", c.diagnostics)
        };
        assert_eq!(d.code, Code::DuplicateRule);
        assert_eq!(d.labels.len(), 2);
        let first = d
            .labels
            .iter()
            .find(|l| !l.primary)
            .expect("a secondary label");
        assert_eq!(first.span, 5..6);
        assert_eq!(c.rules.len(), 1);
    }

    #[test]
    fn all_errors_of_a_file_come_at_once_in_order() {
        let src = "RULE A (strength = 2) IF Stal = false THEN Action = ConsumeTarget\n\
                   RULE B (strength = 0.5) IF broken syntax THEN\n\
                   RULE C (strength = 0.5) IF EXIST (Range < 9) THEN Action = TurnLeft (Speed = 0)\n";
        assert_eq!(
            codes(src),
            [
                Code::BadStrength,
                Code::UnknownFeature,
                Code::Syntax,
                Code::OutOfRange,
                Code::MissingParam
            ]
        );
    }

    /// Valid files the mutations start from.
    const SEEDS: &[&str] = &[
        PAPER,
        STANDARD_SOURCE,
        "USE \"arm.srm\"\nRULE R (strength = 0.5) IF Holding = false AND EXIST (Dist < 0.05) THEN Action = Grab",
        "RULE Free (strength = 0.2)\nIF NOT EXIST (Range < 1 AND Identity = {Robot, Obstacle})\nTHEN Action = MoveStraight (Speed = 0.5)",
    ];

    /// Words that make `.srm`-like text.
    const WORDS: &[&str] = &[
        "RULE",
        "EXPECT",
        "IF",
        "THEN",
        "AND",
        "EXIST",
        "NOT",
        "USE",
        "PLATFORM",
        "SENSOR",
        "TRACK",
        "ACTION",
        "NEEDS",
        "(",
        ")",
        "[",
        "]",
        "{",
        "}",
        ",",
        ":",
        "=",
        "<",
        "<=",
        ">",
        ">=",
        "strength",
        "Action",
        "bool",
        "int",
        "real",
        "enum",
        "Stall",
        "Range",
        "Identity",
        "Robot",
        "TurnLeft",
        "Speed",
        "\"arm.srm\"",
        "0",
        "1",
        "-15",
        "2.5",
        "1e308",
        "0.5",
        "\n",
        "\r\n",
        "°",
        "//",
    ];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        #[test]
        fn random_srm_like_text_never_panics(words in prop::collection::vec(prop::sample::select(WORDS), 0..60)) {
            let src = words.join(" ");
            let (_, c) = check_source(&src, &files);
            for d in &c.diagnostics {
                prop_assert!(d.labels.iter().all(|l| l.span.end <= src.len()));
            }
        }

        #[test]
        fn mutated_valid_files_never_panic(
            seed in prop::sample::select(SEEDS),
            edits in prop::collection::vec((any::<prop::sample::Index>(), prop::sample::select(WORDS), 0usize..4), 1..6),
        ) {
            let mut src = seed.to_string();
            for (at, word, cut) in edits {
                let mut i = at.index(src.len() + 1);
                while !src.is_char_boundary(i) { i -= 1; }
                let mut j = (i + cut).min(src.len());
                while !src.is_char_boundary(j) { j -= 1; }
                src.replace_range(i..j, word);
            }
            let (_, c) = check_source(&src, &files);
            for d in &c.diagnostics {
                prop_assert!(!d.labels.is_empty(), "{d:?}");
            }
        }
    }
}
