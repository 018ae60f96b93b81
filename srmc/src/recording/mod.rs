//! Reading a recording for `srmc replay`: one JSON line per decision, as
//! `srm_runtime::record` writes them (its documentation gives the format),
//! each with the state the robot perceived and, optionally, what it did.
//!
//! Every line is read whatever the others hold, so all errors are found in
//! one pass; each is a diagnostic labelling its place in the whole file
//! (`E601` to `E605` in a state, as in state files, `E605` also a key given
//! twice in a line, `E606` a line that is no recorded decision, `E607` a
//! decision the vocabulary cannot make). A line is first read the quick
//! way (`fast`), in one pass; only one that reading gives up on is read
//! again into a tree of spans, to say what is wrong with it.

use std::ops::Range;

use serde_json::value::RawValue;
use srm_compiler::check::suggest::closest;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::Percept;

use crate::state::read_node;
use crate::state::tree::{Entry, Kind, Node, json_error, json_node};

mod fast;
pub mod file;

/// The keys a line may have.
const KEYS: [&str; 4] = ["robot", "step", "decision", "state"];

/// What reading a recording found besides its lines.
#[derive(Debug, Default)]
pub struct Summary {
    /// Lines read (blank ones aside).
    pub lines: usize,
    /// Readings beyond their declared range: how many, and the first (its
    /// line number and what the rules judge it as).
    pub beyond: usize,
    pub first_beyond: Option<(usize, String)>,
}

/// One recorded decision.
#[derive(Debug, PartialEq)]
pub struct Line {
    /// Its line number in the file, from 1.
    pub number: usize,
    pub robot: Option<u64>,
    pub step: Option<u64>,
    /// What the robot did; `None` when the line does not say.
    pub decision: Option<Logged>,
    pub percept: Percept,
    /// For each reading beyond its declared range, what the rules judge it
    /// as.
    pub notes: Vec<String>,
}

/// What a recorded robot did.
#[derive(Clone, Debug, PartialEq)]
pub enum Logged {
    /// No rule matched: it stood still.
    Nothing,
    Fired(Fired),
}

/// A recorded rule firing.
#[derive(Clone, Debug, PartialEq)]
pub struct Fired {
    /// The rule's name: one of the robot's rules, not necessarily of those
    /// replayed.
    pub rule: String,
    /// The action's id in the vocabulary.
    pub action: usize,
    /// Its parameters, in the vocabulary's order.
    pub params: Vec<f64>,
    /// The witness track's index in the line's tracks.
    pub track: Option<usize>,
}

/// Reads the recording `text` against `vocab`, handing each line without
/// an error to `each`, in order, as it is read, with the bytes read so far:
/// what else was found, or every error (sorted by place; the lines handed
/// over then mean nothing).
pub fn read(
    text: &str,
    vocab: &Vocabulary,
    mut each: impl FnMut(Line, usize),
) -> Result<Summary, Vec<Diagnostic>> {
    let mut summary = Summary::default();
    let mut errors = Vec::new();
    let mut start = 0;
    for (k, raw) in text.split_inclusive('\n').enumerate() {
        let span = start..start + raw.trim_end().len();
        start += raw.len();
        if raw.trim().is_empty() {
            continue;
        }
        summary.lines += 1;
        let mut found = Vec::new();
        if let Some(line) = read_line(text, span, k + 1, vocab, &mut found) {
            if let Some(first) = line.notes.first() {
                summary.beyond += line.notes.len();
                summary
                    .first_beyond
                    .get_or_insert_with(|| (line.number, first.clone()));
            }
            each(line, start);
        }
        errors.append(&mut found);
    }
    if summary.lines == 0 {
        errors.push(
            Diagnostic::new(Code::RecordingLine, "the recording holds no decision")
                .primary(0..text.len(), "no line here")
                .help("a recording holds a JSON object per line, as `srmc sim --record` writes"),
        );
    }
    if errors.is_empty() {
        Ok(summary)
    } else {
        srm_compiler::diag::sort(&mut errors);
        Err(errors)
    }
}

/// Line `number` (from 1) of the recording `text` alone, or its errors;
/// `None` if the recording has no such line or it is blank.
pub fn read_one(
    text: &str,
    number: usize,
    vocab: &Vocabulary,
) -> Option<Result<Line, Vec<Diagnostic>>> {
    let start: usize = text
        .split_inclusive('\n')
        .take(number.checked_sub(1)?)
        .map(str::len)
        .sum();
    let raw = text[start..].split_inclusive('\n').next()?;
    if raw.trim().is_empty() {
        return None;
    }
    let span = start..start + raw.trim_end().len();
    let mut errors = Vec::new();
    let line = read_line(text, span, number, vocab, &mut errors);
    Some(line.ok_or(errors))
}

/// `text`, a line received alone as line `number` (from 1; `srmc
/// decide`'s standard input), read as [`read`] reads each; its errors are
/// labelled in `text`.
pub fn read_received(
    text: &str,
    number: usize,
    vocab: &Vocabulary,
) -> Result<Line, Vec<Diagnostic>> {
    let mut errors = Vec::new();
    read_line(text, 0..text.len(), number, vocab, &mut errors).ok_or(errors)
}

/// Line `number` of `text`, at `span`, read the quick way if it can be
/// (`fast`), else carefully; its errors go to `errors`.
fn read_line(
    text: &str,
    span: Range<usize>,
    number: usize,
    vocab: &Vocabulary,
    errors: &mut Vec<Diagnostic>,
) -> Option<Line> {
    fast::line(&text[span.clone()], number, vocab)
        .or_else(|| read_line_carefully(text, span, number, vocab, errors))
}

/// Line `number` of `text`, at `span`, read into a tree of spans, so that
/// each error can be labelled; its errors go to `errors`.
fn read_line_carefully(
    text: &str,
    span: Range<usize>,
    number: usize,
    vocab: &Vocabulary,
    errors: &mut Vec<Diagnostic>,
) -> Option<Line> {
    let raw: &RawValue = match serde_json::from_str(&text[span.clone()]) {
        Ok(raw) => raw,
        Err(e) => {
            errors.push(json_error(text, span.start, &e));
            return None;
        }
    };
    let node = json_node(raw, text, 0).map_err(|d| errors.push(d)).ok()?;
    let Kind::Table(entries) = &node.kind else {
        errors.push(
            line_error("a line of a recording is a JSON object", &node)
                .help("`{\"robot\": 0, \"step\": 0, \"decision\": ..., \"state\": {...}}`"),
        );
        return None;
    };
    let before = errors.len();
    twice(entries, &format!("line {number}"), errors);
    for e in entries.iter().filter(|e| !KEYS.contains(&e.key.as_str())) {
        let help = match closest(&e.key, KEYS) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("a line's keys are {}", KEYS.join(", ")),
        };
        errors.push(
            Diagnostic::new(
                Code::RecordingLine,
                format!("line {number} has an unknown key `{}`", e.key),
            )
            .primary(e.key_span.clone(), "no such key")
            .help(help),
        );
    }
    let get = |key: &str| entries.iter().find(|e| e.key == key);
    let count = |key: &str, errors: &mut Vec<Diagnostic>| {
        let e = get(key)?;
        match e.value.kind {
            Kind::Number(n) if n >= 0.0 && n.fract() == 0.0 && n < 2f64.powi(64) => Some(n as u64),
            _ => {
                errors.push(line_error(
                    &format!("`{key}` of line {number} is not an integer from 0"),
                    &e.value,
                ));
                None
            }
        }
    };
    let robot = count("robot", errors);
    let step = count("step", errors);
    let Some(state) = get("state") else {
        errors.push(
            Diagnostic::new(Code::RecordingLine, format!("line {number} has no `state`"))
                .primary(
                    node.span.start..node.span.start + 1,
                    "no `state` in this line",
                )
                .help("give the percept as `\"state\": {...}`, as a JSON state file holds it"),
        );
        return None;
    };
    let (read, mut state_errors) = read_node(&state.value, text, vocab);
    errors.append(&mut state_errors);
    let decision = get("decision").and_then(|e| logged(e, &read.percept, vocab, errors));
    (errors.len() == before).then_some(Line {
        number,
        robot,
        step,
        decision,
        percept: read.percept,
        notes: read.notes,
    })
}

/// The decision of entry `e` (`null` or an object), made on `percept`;
/// `None` (and the errors) if it is none the vocabulary can make.
fn logged(
    e: &Entry,
    percept: &Percept,
    vocab: &Vocabulary,
    errors: &mut Vec<Diagnostic>,
) -> Option<Logged> {
    let entries = match &e.value.kind {
        // In JSON, only `null` is neither a bool, number, text, list nor table.
        Kind::Other => return Some(Logged::Nothing),
        Kind::Table(entries) => entries,
        _ => {
            errors.push(
                Diagnostic::new(Code::RecordingLine, "a decision is `null` or an object")
                    .primary(e.value.span.clone(), "neither")
                    .help(
                        "`{\"rule\": \"R\", \"action\": \"A\", \"params\": {...}, \"track\": 0}`",
                    ),
            );
            return None;
        }
    };
    let before = errors.len();
    twice(entries, "the decision", errors);
    if let Some(Entry {
        value: Node {
            kind: Kind::Table(given),
            ..
        },
        ..
    }) = entries.iter().find(|x| x.key == "params")
    {
        twice(given, "the decision's `params`", errors);
    }
    let mut fail = |at: &Node, message: String, label: &str| {
        errors.push(
            Diagnostic::new(Code::RecordingDecision, message).primary(at.span.clone(), label),
        );
    };
    let field = |key: &str| entries.iter().find(|x| x.key == key).map(|x| &x.value);
    let text_of = |key: &str, fail: &mut dyn FnMut(&Node, String, &str)| match field(key) {
        Some(Node {
            kind: Kind::Text(t),
            ..
        }) => Some(t.clone()),
        Some(other) => {
            fail(
                other,
                format!("the decision's `{key}` is not a name"),
                "expected a name in quotes",
            );
            None
        }
        None => {
            fail(
                &e.value,
                format!("the decision has no `{key}`"),
                "in this decision",
            );
            None
        }
    };
    let rule = text_of("rule", &mut fail);
    let action = text_of("action", &mut fail).and_then(|name| {
        let found = vocab.actions.iter().position(|a| a.name == name);
        if found.is_none() {
            let at = field("action").expect("an action given");
            fail(
                at,
                format!("the vocabulary has no action `{name}`"),
                "no such action",
            );
        }
        found
    });
    let mut params = Vec::new();
    if let Some(a) = action {
        let declared = &vocab.actions[a].params;
        let given: &[Entry] = match field("params") {
            Some(Node {
                kind: Kind::Table(given),
                ..
            }) => given,
            Some(other) => {
                fail(
                    other,
                    "the decision's `params` is not an object".into(),
                    "expected `{...}`",
                );
                &[]
            }
            None if declared.is_empty() => &[],
            None => {
                fail(
                    &e.value,
                    "the decision has no `params`".into(),
                    "in this decision",
                );
                &[]
            }
        };
        for p in declared {
            match given
                .iter()
                .find(|g| g.key == p.name)
                .map(|g| &g.value.kind)
            {
                Some(Kind::Number(v)) => params.push(*v),
                _ => fail(
                    &e.value,
                    format!(
                        "the decision gives no number for `{}`'s `{}`",
                        vocab.actions[a].name, p.name
                    ),
                    "in this decision",
                ),
            }
        }
        for g in given
            .iter()
            .filter(|g| declared.iter().all(|p| p.name != g.key))
        {
            fail(
                &g.value,
                format!("`{}` has no parameter `{}`", vocab.actions[a].name, g.key),
                "no such parameter",
            );
        }
    }
    let track = match field("track").map(|n| (n, &n.kind)) {
        None => None,
        Some((_, Kind::Number(t)))
            if *t >= 0.0 && t.fract() == 0.0 && *t < percept.n_tracks() as f64 =>
        {
            Some(*t as usize)
        }
        Some((at, _)) => {
            fail(
                at,
                format!(
                    "the decision's `track` is no index of the line's {} tracks",
                    percept.n_tracks()
                ),
                "not a track of this line",
            );
            None
        }
    };
    (errors.len() == before).then(|| {
        Logged::Fired(Fired {
            rule: rule.expect("checked"),
            action: action.expect("checked"),
            params,
            track,
        })
    })
}

/// An error for each key of `entries` (of `place`) given again.
fn twice(entries: &[Entry], place: &str, errors: &mut Vec<Diagnostic>) {
    for (k, e) in entries.iter().enumerate() {
        if let Some(first) = entries[..k].iter().find(|f| f.key == e.key) {
            errors.push(
                Diagnostic::new(
                    Code::StateDuplicate,
                    format!("{place}: `{}` is given twice", e.key),
                )
                .primary(e.key_span.clone(), "given again here")
                .secondary(first.key_span.clone(), "first given here"),
            );
        }
    }
}

fn line_error(message: &str, at: &Node) -> Diagnostic {
    Diagnostic::new(Code::RecordingLine, message).primary(at.span.clone(), "here")
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use srm_compiler::check::standard_vocabulary;
    use srm_compiler::vocab::FeatureType;
    use srm_runtime::record::write_line;
    use srm_runtime::{Scratch, decide};

    use super::*;
    use crate::rulegen;

    /// All lines of `text`, or the codes of its errors with the line each
    /// is on.
    fn lines(text: &str) -> Result<Vec<Line>, Vec<(Code, usize)>> {
        let mut out = Vec::new();
        recording_of(text, &mut out).map(|_| out)
    }

    fn recording_of(text: &str, out: &mut Vec<Line>) -> Result<Summary, Vec<(Code, usize)>> {
        read(text, &standard_vocabulary(), |l, _| out.push(l)).map_err(|errors| {
            errors
                .iter()
                .map(|d| {
                    let at = d.labels[0].span.start;
                    (d.code, text[..at].matches('\n').count() + 1)
                })
                .collect()
        })
    }

    /// On random rulebases and percepts, readings beyond the declared
    /// ranges and infinities included, what the runtime records reads back
    /// to the same decision, and to a percept the rules judge alike: the
    /// same numbers, an infinity as the largest float of its sign.
    #[test]
    fn what_the_runtime_records_reads_back() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut fired = 0;
        for _ in 0..20 {
            let n = rng.random_range(1..40);
            let program = rulegen::program(&mut rng, &vocab, n);
            let mut scratch = Scratch::new(&program);
            let mut text = String::new();
            let mut made = Vec::new();
            for step in 0..30 {
                let n_tracks = rng.random_range(0..8);
                let mut percept = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                // An int reading that is no integer is undefined (state
                // files refuse it); the generator makes some beyond range.
                for (v, f) in percept.sensors.iter_mut().zip(&vocab.sensors) {
                    if matches!(f.ty, FeatureType::Int { .. }) {
                        *v = v.floor();
                    }
                }
                assert!(
                    vocab
                        .tracks
                        .iter()
                        .all(|f| !matches!(f.ty, FeatureType::Int { .. }))
                );
                let d = decide(&program, &percept, &mut rng, &mut scratch);
                write_line(&mut text, &program, 7, step, &percept, d.as_ref()).unwrap();
                text.push('\n');
                made.push((percept, d));
            }
            let read = match lines(&text) {
                Ok(read) => read,
                Err(e) => panic!("{e:?}: {}", text.lines().nth(e[0].1 - 1).unwrap()),
            };
            assert_eq!(read.len(), made.len());
            for (k, (line, (percept, d))) in read.iter().zip(&made).enumerate() {
                assert_eq!(
                    (line.number, line.robot, line.step),
                    (k + 1, Some(7), Some(k as u64))
                );
                let finite = |v: &f64| {
                    if v.is_infinite() {
                        f64::MAX.copysign(*v)
                    } else {
                        *v
                    }
                };
                let want: Vec<f64> = percept.sensors.iter().map(finite).collect();
                assert_eq!(line.percept.sensors, want);
                let want: Vec<f64> = percept.track_values().iter().map(finite).collect();
                assert_eq!(line.percept.track_values(), want.as_slice());
                let logged = match d {
                    None => Logged::Nothing,
                    Some(d) => {
                        fired += 1;
                        Logged::Fired(Fired {
                            rule: program.rule_name(d.rule).to_string(),
                            action: d.action,
                            params: program.params(d.rule).to_vec(),
                            track: d.witness,
                        })
                    }
                };
                assert_eq!(line.decision.as_ref(), Some(&logged));
            }
        }
        assert!(fired > 100, "only {fired} decisions fired a rule");
    }

    const STATE: &str = r#"{"Stall":false,"Target_in_gripper":false,"No_of_tracks":1,"tracks":[{"Range":1.5,"Bearing":0,"Orientation":0,"Identity":"Target"}]}"#;

    #[test]
    fn a_line_needs_only_a_state_and_blank_lines_are_skipped() {
        let text =
            format!("\n{{\"state\":{STATE}}}\n\n  \n{{\"decision\":null,\"state\":{STATE}}}\r\n");
        let mut read = Vec::new();
        let summary = recording_of(&text, &mut read).unwrap();
        assert_eq!(summary.lines, 2);
        assert_eq!((read[0].number, read[1].number), (2, 5));
        assert_eq!(
            (read[0].robot, read[0].step, &read[0].decision),
            (None, None, &None)
        );
        assert_eq!(read[1].decision, Some(Logged::Nothing));
        assert_eq!(read[1].percept.n_tracks(), 1);
    }

    #[test]
    fn every_bad_line_is_reported_at_once_on_its_line() {
        let fired = |d: &str| format!("{{\"decision\":{d},\"state\":{STATE}}}");
        let text = [
            format!("{{\"robot\":-1,\"state\":{STATE}}}"),
            "{\"robot\":1}".to_string(),
            format!("{{\"stat\":{STATE}}}"),
            "[1, 2]".to_string(),
            "{\"state\":".to_string(),
            fired(r#"{"rule":"R","action":"Fly","params":{}}"#),
            fired(r#"{"rule":"R","action":"MoveStraight","params":{"Speed":0.5,"Turn":3}}"#),
            fired(r#"{"rule":"R","action":"MoveStraight","params":{}}"#),
            fired(r#"{"rule":"R","action":"ApproachTarget","params":{"Speed":0.5},"track":1}"#),
            fired(r#"{"action":"ConsumeTarget"}"#),
            fired("3"),
            r#"{"state":{"Stall":false,"Target_in_gripper":false,"No_of_tracks":"many","tracks":[]}}"#
                .to_string(),
            // A good line among them: a witness track with an action that needs none.
            fired(r#"{"rule":"R","action":"ConsumeTarget","track":0}"#),
            format!("{{\"state\":{STATE},\"state\":{STATE}}}"),
            fired(r#"{"rule":"R","action":"MoveStraight","params":{"Speed":0.5,"Speed":0.6}}"#),
        ]
        .join("\n");
        let errors = lines(&text).unwrap_err();
        use Code::*;
        assert_eq!(
            errors,
            vec![
                (RecordingLine, 1),
                (RecordingLine, 2),
                (RecordingLine, 3),
                (RecordingLine, 3),
                (RecordingLine, 4),
                (StateSyntax, 5),
                (RecordingDecision, 6),
                (RecordingDecision, 7),
                (RecordingDecision, 8),
                (RecordingDecision, 9),
                (RecordingDecision, 10),
                (RecordingLine, 11),
                (StateValue, 12),
                (StateDuplicate, 14),
                (StateDuplicate, 15),
            ]
        );
    }

    #[test]
    fn an_empty_recording_is_refused() {
        for text in ["", "\n \n"] {
            assert_eq!(lines(text).err(), Some(vec![(Code::RecordingLine, 1)]));
        }
    }

    /// Both readers of `text` (one line): the quick one's line, and the
    /// careful one's.
    fn both(text: &str) -> (Option<Line>, Result<Line, usize>) {
        let vocab = standard_vocabulary();
        let mut errors = Vec::new();
        let careful = read_line_carefully(text, 0..text.len(), 1, &vocab, &mut errors);
        (fast::line(text, 1, &vocab), careful.ok_or(errors.len()))
    }

    /// The quick reader reads a line only to what the careful one reads it
    /// to: on recorded lines, written otherwise (keys reordered, escapes,
    /// numbers written as floats), and damaged; and it does read the lines
    /// the runtime records.
    #[test]
    fn the_quick_reader_reads_a_line_as_the_careful_one_or_not_at_all() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let (mut quick, mut lines) = (0, 0);
        let bytes = b"{}[]\",:0-9.etn \\ARx";
        for _ in 0..40 {
            let n = rng.random_range(1..30);
            let program = rulegen::program(&mut rng, &vocab, n);
            let mut scratch = Scratch::new(&program);
            for step in 0..20 {
                let n_tracks = rng.random_range(0..6);
                let percept = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                let d = decide(&program, &percept, &mut rng, &mut scratch);
                let mut line = String::new();
                write_line(&mut line, &program, 1, step, &percept, d.as_ref()).unwrap();
                let mut variants = vec![
                    line.clone(),
                    line.replace("\"Stall\"", "\"St\\u0061ll\""),
                    line.replace("\"Target\"", "\"T\\u0061rget\""),
                    line.replace(":0,", ":0.0,"),
                    line.replace("\"robot\":1,\"step\"", "\"step\""),
                    line.replacen("\"decision\":", "\"decision\":null,\"x\":", 1),
                    line.replacen("\"rule\":", "\"action\":\"Fly\",\"rule\":", 1),
                    line.replacen(",\"track\":", ",\"track\":9", 1),
                    line.replacen("\"tracks\":[", "\"tracks\":[],\"tracks\":[", 1),
                    line.replacen("{\"Range\"", "{\"Range\":1,\"Range\"", 1),
                ];
                for _ in 0..4 {
                    let mut damaged = line.clone().into_bytes();
                    let at = rng.random_range(0..damaged.len());
                    damaged[at] = bytes[rng.random_range(0..bytes.len())];
                    variants.extend(String::from_utf8(damaged).ok());
                }
                for (k, v) in variants.iter().enumerate() {
                    let (fast, careful) = both(v);
                    if let Some(fast) = &fast {
                        assert_eq!(Ok(fast), careful.as_ref(), "{v}");
                    }
                    if k == 0 && careful.is_ok() {
                        lines += 1;
                        quick += usize::from(fast.is_some());
                    }
                }
            }
        }
        assert!(lines > 700, "{lines} lines read");
        assert_eq!(quick, lines, "the quick reader skipped recorded lines");
    }

    proptest! {
        /// Any text is read or refused with labelled errors, never a panic;
        /// so is a recorded line cut short or with a byte changed.
        #[test]
        fn any_text_is_read_or_refused(
            text in "\\PC{0,200}",
            cut in 0usize..400,
            at in 0usize..400,
            byte in proptest::sample::select(b"{}[]\",:0-9.etn \n".to_vec()),
        ) {
            let vocab = standard_vocabulary();
            let line = format!("{{\"robot\":1,\"step\":2,\"decision\":{{\"rule\":\"R\",\"action\":\"ApproachTarget\",\"params\":{{\"Speed\":0.5}},\"track\":0}},\"state\":{STATE}}}");
            let mut changed = line.clone().into_bytes();
            let at = at % changed.len();
            changed[at] = byte;
            let texts = [text, line[..cut.min(line.len())].to_string(), String::from_utf8(changed).unwrap()];
            for t in &texts {
                if let Err(errors) = read(t, &vocab, |_, _| {}) {
                    prop_assert!(!errors.is_empty());
                    for d in &errors {
                        prop_assert!(!d.labels.is_empty(), "{:?}", d);
                        prop_assert!(d.labels.iter().all(|l| l.span.end <= t.len()), "{:?}", d);
                    }
                }
            }
        }
    }
}
