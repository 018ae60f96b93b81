//! The journal of a pruning (`PRUNED.prune.csv`): every removal tried, with
//! its score, so that `--resume` replays them instead of scoring them again
//! and ends exactly as an uninterrupted pruning.
//!
//! ```text
//! # srmc prune journal 3, key 0123456789abcdef
//! pass,score,agreement,kept,rules,tests,removal
//! 1,0.6131666666666666,,true,17,40,"rule Mutant_3_9_0"
//! 1,0.6140833333333333,0.9962,false,17,40,"`Stall = false` of Wander"
//! 1,<0.603,,false,17,40,"`Range < 2` in `EXIST (...)` of Wander"
//! # done
//! ```
//!
//! Scores and agreements are written in Rust's shortest round-trip form, so
//! they read back to the same bits. A score or agreement below what a
//! removal needed is written as `<` that need: measuring stops once a
//! removal cannot reach it, so its value is not known (and, known or not,
//! writing it so keeps the journal the same whatever the thread count).
//! The agreement is empty
//! when it was not measured (no `--agreement`, or a score not enough); the
//! removal is a quoted CSV field (`""` is a quote). `# done` ends a
//! finished pruning. Format 2 (before scoring stopped early) reads as well,
//! its scores all means; format 1 (before `--agreement`) had no agreement
//! column: such a journal is refused as of other inputs.

use std::ops::Range;

use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_learn::prune::Step;

const MAGIC: &str = "# srmc prune journal 3, key ";
/// The first line of a journal of format 2, read as well.
const MAGIC_2: &str = "# srmc prune journal 2, key ";
/// The first line of a journal of format 1.
const MAGIC_1: &str = "# srmc prune journal 1, key ";
const COLUMNS: &str = "pass,score,agreement,kept,rules,tests,removal";
const DONE: &str = "# done";

/// One removal tried.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub pass: usize,
    /// The mean reward without the removal.
    pub score: Measure,
    /// [`Step::agreement`].
    pub agreement: Option<Measure>,
    pub kept: bool,
    pub rules: usize,
    pub tests: usize,
    /// [`Step::describe`].
    pub removal: String,
}

impl Entry {
    /// The entry of a finished step, which needed a score of `enough` and
    /// an agreement of `agreeing`.
    pub fn of(step: &Step, enough: f64, agreeing: Option<f64>) -> Entry {
        Entry {
            pass: step.pass,
            score: Measure::of(step.score, enough),
            agreement: step
                .agreement
                .map(|a| Measure::of(a, agreeing.unwrap_or(f64::NEG_INFINITY))),
            kept: step.kept,
            rules: step.rules,
            tests: step.tests,
            removal: step.describe(),
        }
    }
}

/// A score or an agreement: its value, or (`below`) only that it is below
/// `value`, what the removal needed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    pub value: f64,
    pub below: bool,
}

impl Measure {
    /// `x`, or below `need` if it is.
    pub fn of(x: f64, need: f64) -> Measure {
        if x < need {
            Measure {
                value: need,
                below: true,
            }
        } else {
            Measure {
                value: x,
                below: false,
            }
        }
    }

    /// A value known exactly.
    #[cfg(test)]
    pub fn exact(value: f64) -> Measure {
        Measure {
            value,
            below: false,
        }
    }

    /// What a scorer answers for it: the value, or a number below it.
    pub fn answer(&self) -> f64 {
        if self.below {
            f64::NEG_INFINITY
        } else {
            self.value
        }
    }

    /// `0.5`, `<0.5`.
    fn text(&self) -> String {
        let below = if self.below { "<" } else { "" };
        format!("{below}{}", self.value)
    }

    /// The measure `s` reads as, if it does and its value is `fits`.
    fn parse(s: &str, fits: impl Fn(f64) -> bool) -> Option<Measure> {
        let (below, value) = match s.strip_prefix('<') {
            Some(v) => (true, v),
            None => (false, s),
        };
        let value = value.parse::<f64>().ok().filter(|&v| fits(v))?;
        Some(Measure { value, below })
    }
}

/// A pruning's record.
#[derive(Clone, Debug, PartialEq)]
pub struct Journal {
    /// The key of the inputs it was written for.
    pub key: u64,
    pub entries: Vec<Entry>,
    /// Whether the pruning finished.
    pub done: bool,
}

/// A journal read from a file, with where each entry is in its text.
#[derive(Debug)]
pub struct Read {
    pub journal: Journal,
    pub spans: Vec<Range<usize>>,
}

impl Journal {
    /// An empty journal for inputs of `key`.
    pub fn new(key: u64) -> Journal {
        Journal {
            key,
            entries: Vec::new(),
            done: false,
        }
    }

    /// The file's text.
    pub fn text(&self) -> String {
        let mut out = format!("{MAGIC}{:016x}\n{COLUMNS}\n", self.key);
        for e in &self.entries {
            out.push_str(&format!(
                "{},{},{},{},{},{},\"{}\"\n",
                e.pass,
                e.score.text(),
                e.agreement.map_or(String::new(), |a| a.text()),
                e.kept,
                e.rules,
                e.tests,
                e.removal.replace('"', "\"\"")
            ));
        }
        if self.done {
            out.push_str(DONE);
            out.push('\n');
        }
        out
    }

    /// Reads a journal's `text`, which must be for inputs of `key`: a fault
    /// is `E711` (not a journal, or a line that does not read) or `E712`
    /// (another key), labelled where it is.
    pub fn parse(text: &str, key: u64) -> Result<Read, Diagnostic> {
        let mut lines = lines(text);
        let damaged = |span: Range<usize>, label: String| {
            Diagnostic::new(Code::JournalDamaged, "not a pruning journal".to_string())
                .primary(span, label)
        };
        let (first, at) = lines.next().unwrap_or(("", 0..0));
        if first.starts_with(MAGIC_1) {
            return Err(Diagnostic::new(
                Code::JournalForeign,
                "this pruning journal is of an earlier srmc".to_string(),
            )
            .primary(
                at,
                "format 1, before `--agreement`: its scores cannot be replayed",
            ));
        }
        let found = first
            .strip_prefix(MAGIC)
            .or_else(|| first.strip_prefix(MAGIC_2))
            .filter(|k| k.len() == 16)
            .and_then(|k| u64::from_str_radix(k, 16).ok())
            .ok_or_else(|| {
                damaged(
                    at.clone(),
                    format!("a pruning journal starts `{MAGIC}` and a 16-digit hex key"),
                )
            })?;
        if found != key {
            let span = at.start + MAGIC.len()..at.end;
            return Err(Diagnostic::new(
                Code::JournalForeign,
                "this pruning journal is of other inputs".to_string(),
            )
            .primary(
                span,
                format!("written for inputs {found:016x}; these are {key:016x}"),
            ));
        }
        match lines.next() {
            Some((COLUMNS, _)) => {}
            Some((_, at)) => return Err(damaged(at, format!("the columns are `{COLUMNS}`"))),
            None => return Err(damaged(at.end..at.end, format!("`{COLUMNS}` follows"))),
        }
        let mut read = Read {
            journal: Journal::new(key),
            spans: Vec::new(),
        };
        for (line, at) in lines {
            if read.journal.done {
                return Err(damaged(at, "nothing follows `# done`".to_string()));
            }
            if line == DONE {
                read.journal.done = true;
                continue;
            }
            let entry = entry(line).map_err(|why| {
                Diagnostic::new(Code::JournalDamaged, "a line of the journal does not read")
                    .primary(at.clone(), why)
            })?;
            read.journal.entries.push(entry);
            read.spans.push(at);
        }
        Ok(read)
    }
}

/// The lines of `text` with their spans (without the line end).
fn lines(text: &str) -> impl Iterator<Item = (&str, Range<usize>)> {
    let mut start = 0;
    text.split_inclusive('\n').map(move |raw| {
        let line = raw.trim_end_matches('\n').trim_end_matches('\r');
        let at = start..start + line.len();
        start += raw.len();
        (line, at)
    })
}

/// One record line, or what is wrong with it.
fn entry(line: &str) -> Result<Entry, String> {
    let fields: Vec<&str> = line.splitn(7, ',').collect();
    let [pass, score, agreement, kept, rules, tests, removal] = fields[..] else {
        return Err(format!("a record has 7 fields, `{COLUMNS}`"));
    };
    let count = |what: &str, s: &str| {
        s.parse::<usize>()
            .map_err(|_| format!("`{s}` is not a count of {what}"))
    };
    let score = Measure::parse(score, |s| s.is_finite())
        .ok_or_else(|| format!("`{score}` is not a score"))?;
    let agreement = match agreement {
        "" => None,
        a => Some(
            Measure::parse(a, |a| (0.0..=1.0).contains(&a))
                .ok_or_else(|| format!("`{a}` is not an agreement from 0 to 1"))?,
        ),
    };
    let kept = match kept {
        "true" => true,
        "false" => false,
        other => return Err(format!("`{other}` is neither `true` nor `false`")),
    };
    let removal = removal
        .strip_prefix('"')
        .and_then(|r| r.strip_suffix('"'))
        .filter(|r| r.split("\"\"").all(|part| !part.contains('"')))
        .ok_or_else(|| "the removal is a quoted field".to_string())?
        .replace("\"\"", "\"");
    Ok(Entry {
        pass: count("passes", pass)?,
        score,
        agreement,
        kept,
        rules: count("rules", rules)?,
        tests: count("tests", tests)?,
        removal,
    })
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn sample() -> Journal {
        Journal {
            key: 0xfeed_beef_0123_4567,
            entries: vec![
                Entry {
                    pass: 1,
                    score: Measure::exact(0.1 + 0.2),
                    agreement: None,
                    kept: true,
                    rules: 3,
                    tests: 7,
                    removal: "rule Wander".to_string(),
                },
                Entry {
                    pass: 2,
                    score: Measure::exact(0.0),
                    agreement: Some(Measure::exact(0.7 + 0.1)),
                    kept: false,
                    rules: 2,
                    tests: 7,
                    removal: "`Identity = {Robot, Target}` of \"Go\"".to_string(),
                },
                Entry {
                    pass: 2,
                    score: Measure {
                        value: 0.25,
                        below: true,
                    },
                    agreement: None,
                    kept: false,
                    rules: 2,
                    tests: 7,
                    removal: "`Stall = false` of Go".to_string(),
                },
            ],
            done: true,
        }
    }

    #[test]
    fn a_journal_reads_back_to_the_same_bits() {
        let j = sample();
        let text = j.text();
        assert!(text.starts_with("# srmc prune journal 3, key feedbeef01234567\n"));
        assert!(text.contains("\n2,<0.25,,false,2,7,\"`Stall = false` of Go\"\n"));
        let read = Journal::parse(&text, j.key).unwrap();
        assert_eq!(read.journal, j);
        assert_eq!(
            &text[read.spans[0].clone()],
            "1,0.30000000000000004,,true,3,7,\"rule Wander\""
        );
        assert!(
            text.contains("\n2,0,0.7999999999999999,false,2,7,"),
            "{text}"
        );
    }

    #[test]
    fn faults_are_coded_and_placed() {
        let text = sample().text();
        let e = Journal::parse(&text, 1).unwrap_err();
        assert_eq!(e.code, Code::JournalForeign);
        assert_eq!(&text[e.labels[0].span.clone()], "feedbeef01234567");
        let older = text.replace("journal 3,", "journal 1,");
        // Format 2 reads, its scores means.
        let two = text
            .replace("journal 3,", "journal 2,")
            .replace("<0.25", "0.25");
        let read = Journal::parse(&two, 0xfeed_beef_0123_4567).unwrap();
        assert!(read.journal.entries.iter().all(|e| !e.score.below));
        assert_eq!(read.journal.entries.len(), 3);
        let e = Journal::parse(&older, 0xfeed_beef_0123_4567).unwrap_err();
        assert_eq!(e.code, Code::JournalForeign);
        assert!(e.message.contains("earlier srmc"), "{e:?}");
        let cases = [
            (
                text.replace("# srmc prune", "# srm prune"),
                "# srm prune journal",
            ),
            (text.replace("pass,score", "pass;score"), "pass;score"),
            (text.replace("0.30000000000000004", "x"), "1,x,,true"),
            (text.replace("<0.25", "<<0.25"), "2,<<0.25"),
            (text.replace("0.7999999999999999", "1.5"), "2,0,1.5"),
            (text.replace(",true,", ",yes,"), "1,0.3"),
            (text.replace("\"rule Wander\"", "rule Wander"), "1,0.3"),
            (
                format!("{text}1,0.5,,true,1,1,\"late\"\n"),
                "1,0.5,,true,1,1,\"late\"",
            ),
        ];
        for (bad, at) in cases {
            let e = Journal::parse(&bad, 0xfeed_beef_0123_4567).unwrap_err();
            assert_eq!(e.code, Code::JournalDamaged, "{bad}");
            assert!(
                bad[e.labels[0].span.clone()].starts_with(at),
                "{bad}: {e:?}"
            );
        }
    }

    proptest! {
        /// No text makes reading panic, and what reads prints back as read.
        #[test]
        fn any_text_reads_or_is_refused(text in "(# srmc prune journal [23], key 00000000000000ff\n)?(pass,score,agreement,kept,rules,tests,removal\n)?([0-9a-z,.\"#< \n-]{0,40}\n){0,5}") {
            if let Ok(read) = Journal::parse(&text, 0xff) {
                prop_assert_eq!(Journal::parse(&read.journal.text(), 0xff).unwrap().journal, read.journal);
            }
        }

        /// Any entries round-trip, whatever their removal's text.
        #[test]
        fn any_entries_round_trip(removals in proptest::collection::vec(".*", 0..5), score in -1e3f64..1e3, below in any::<bool>(), agreement in proptest::option::of((0.0f64..=1.0, any::<bool>())), done in any::<bool>()) {
            let score = Measure { value: score, below };
            let agreement = agreement.map(|(value, below)| Measure { value, below });
            let entries = removals.into_iter().enumerate().map(|(i, removal)| Entry { pass: i, score, agreement, kept: i % 2 == 0, rules: i, tests: 2 * i, removal }).collect();
            let j = Journal { key: 7, entries, done };
            prop_assert_eq!(Journal::parse(&j.text(), 7).unwrap().journal, j);
        }
    }
}
