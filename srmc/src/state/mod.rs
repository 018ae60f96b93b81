//! Reading a perceived state for `srmc explain --state`: a TOML or JSON
//! file giving each own sensor by name and `tracks`, a list of tables of
//! track attributes, in the order the robot sees them (nearest first):
//!
//! ```toml
//! Stall = false
//! Target_in_gripper = false
//! No_of_tracks = 1
//! tracks = [{ Range = 1.2, Bearing = 10, Orientation = 0, Identity = "Robot" }]
//! ```
//!
//! Values are checked against the vocabulary: a bool is `true` or `false`,
//! an enum value its name, an int an integer. A number beyond its declared
//! range is what a real sensor may report: the rules judge it as the
//! nearest bound, and a note says so. Every error is a diagnostic (`E6xx`)
//! labelling the entry it is about, and all of a file's errors are given.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use srm_compiler::check::suggest::closest;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};
use srm_runtime::Percept;

pub(crate) mod tree;

use tree::{Entry, Kind, Node, json_tree, toml_tree};

/// The formats of state files.
#[derive(Clone, Copy, Debug)]
pub enum Format {
    Json,
    Toml,
}

impl Format {
    /// The format of a state file by its extension.
    pub fn of(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()? {
            "json" => Some(Format::Json),
            "toml" => Some(Format::Toml),
            _ => None,
        }
    }
}

/// A state read from a file.
#[derive(Debug)]
pub struct State {
    pub percept: Percept,
    /// For each number beyond its declared range, what the rules judge it as.
    pub notes: Vec<String>,
}

/// Reads the state of `text` against `vocab`: the state, or every error.
pub fn read(text: &str, format: Format, vocab: &Vocabulary) -> Result<State, Vec<Diagnostic>> {
    let root = match format {
        Format::Toml => toml_tree(text),
        Format::Json => json_tree(text),
    }
    .map_err(|d| vec![d])?;
    let (state, mut errors) = read_node(&root, text, vocab);
    if errors.is_empty() {
        Ok(state)
    } else {
        srm_compiler::diag::sort(&mut errors);
        Err(errors)
    }
}

/// The state at `node` of the tree of `src` (a part of a larger file, such
/// as a line of a recording), and the errors found in it, unsorted.
pub(crate) fn read_node(node: &Node, src: &str, vocab: &Vocabulary) -> (State, Vec<Diagnostic>) {
    let mut reader = Reader {
        src,
        notes: Vec::new(),
        errors: Vec::new(),
    };
    let percept = reader.percept(node, vocab);
    let state = State {
        percept,
        notes: reader.notes,
    };
    (state, reader.errors)
}

/// The TOML state file of `percept` against `vocab`, which [`read`] reads
/// back to the same percept: `comments` first (a `# ` line each), the own
/// sensors by name, then a `[[tracks]]` table per track, in order.
pub fn to_toml(percept: &Percept, vocab: &Vocabulary, comments: &[String]) -> String {
    let line = |f: &Feature, v: f64| format!("{} = {}\n", f.name, toml_value(&f.ty, v));
    let mut out: String = comments.iter().map(|c| format!("# {c}\n")).collect();
    for (f, &v) in vocab.sensors.iter().zip(&percept.sensors) {
        out.push_str(&line(f, v));
    }
    if percept.n_tracks() == 0 {
        out.push_str("tracks = []\n");
    }
    for t in 0..percept.n_tracks() {
        out.push_str("\n[[tracks]]\n");
        for (f, &v) in vocab.tracks.iter().zip(percept.track(t)) {
            out.push_str(&line(f, v));
        }
    }
    out
}

/// Run-time value `v` of a feature of type `ty` as a TOML value: a bool or
/// an enum value by name, an integral int as an integer, else a float.
fn toml_value(ty: &FeatureType, v: f64) -> toml::Value {
    let index = (v.fract() == 0.0 && v >= 0.0).then_some(v as usize);
    match (ty, index) {
        (FeatureType::Bool, Some(i @ (0 | 1))) => toml::Value::Boolean(i == 1),
        (FeatureType::Enum(names), Some(i)) if i < names.len() => {
            toml::Value::String(names[i].clone())
        }
        (FeatureType::Int { .. }, _) if v.fract() == 0.0 && v.abs() < 2f64.powi(53) => {
            toml::Value::Integer(v as i64)
        }
        _ => toml::Value::Float(v),
    }
}

/// Writes each state file of `states` into `dir` (made if need be), after
/// removing the files whose names `earlier` accepts (those an earlier run
/// of the same command left), so that every such file in it is of this
/// run; other files are left alone. An error is reported (exit code 2).
pub fn write_files(
    dir: &Path,
    states: &[(PathBuf, String)],
    earlier: impl Fn(&str) -> bool,
) -> Result<(), ExitCode> {
    let failed = |what: &Path, e: std::io::Error| crate::fsutil::cannot_write(what, &e);
    std::fs::create_dir_all(dir).map_err(|e| failed(dir, e))?;
    for entry in std::fs::read_dir(dir).map_err(|e| failed(dir, e))? {
        let path = entry.map_err(|e| failed(dir, e))?.path();
        if path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(&earlier)
        {
            std::fs::remove_file(&path).map_err(|e| failed(&path, e))?;
        }
    }
    for (path, text) in states {
        crate::fsutil::write_atomic(path, text.as_bytes()).map_err(|e| failed(path, e))?;
    }
    Ok(())
}

/// Whether `name` is one of the numbered state files' names: a prefix of
/// `prefixes`, a number, `.toml` (`replay-3.toml`).
pub fn is_numbered(name: &str, prefixes: &[&str]) -> bool {
    prefixes.iter().any(|prefix| {
        name.strip_prefix(prefix)
            .and_then(|rest| rest.strip_suffix(".toml"))
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// The note for value `x` of feature `f` of `place` ("the robot", "track
/// 2") if it lies beyond the declared range: what the rules judge it as.
pub fn beyond(f: &Feature, place: &str, x: f64) -> Option<String> {
    let judged = f.ty.as_declared(x);
    (judged != x).then(|| {
        format!(
            "`{}` of {place} is {x}, beyond {}: the rules judge it as {judged}",
            f.name,
            type_text(f)
        )
    })
}

/// How `f`'s type reads: `bool`, `real [0, 4] m`, `enum {Robot, Target}`.
pub fn type_text(f: &Feature) -> String {
    let unit = f.unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default();
    match &f.ty {
        FeatureType::Bool => "bool".to_string(),
        FeatureType::Int { lo, hi } => format!("int [{lo}, {hi}]{unit}"),
        FeatureType::Real { lo, hi } => format!("real [{lo}, {hi}]{unit}"),
        FeatureType::Enum(v) => format!("enum {{{}}}", v.join(", ")),
    }
}

/// What reading a state finds besides the percept.
struct Reader<'s> {
    src: &'s str,
    notes: Vec<String>,
    errors: Vec<Diagnostic>,
}

impl Reader<'_> {
    fn percept(&mut self, root: &Node, vocab: &Vocabulary) -> Percept {
        let Kind::Table(top) = &root.kind else {
            self.errors.push(
                Diagnostic::new(Code::StateValue, "a state is a table").primary(
                    root.span.clone(),
                    "expected a table of sensor values and `tracks`",
                ),
            );
            return Percept::new(vocab.sensors.len(), vocab.tracks.len(), 0);
        };
        let sensors = self.values(top, &root.span, &vocab.sensors, "the robot", true);
        let tracks: Vec<&Node> = match top.iter().find(|e| e.key == "tracks") {
            None => Vec::new(),
            Some(e) => match &e.value.kind {
                Kind::List(list) => list.iter().collect(),
                _ => {
                    self.errors.push(
                        Diagnostic::new(Code::StateValue, "`tracks` is a list of tables")
                            .primary(e.value.span.clone(), "expected a list `[{ ... }, ...]`"),
                    );
                    Vec::new()
                }
            },
        };
        let mut p = Percept::new(vocab.sensors.len(), vocab.tracks.len(), tracks.len());
        p.sensors = sensors;
        for (i, t) in tracks.iter().enumerate() {
            match &t.kind {
                Kind::Table(entries) => {
                    let place = format!("track {i}");
                    let row = self.values(entries, &t.span, &vocab.tracks, &place, false);
                    p.push_track(&row);
                }
                _ => self.errors.push(
                    Diagnostic::new(Code::StateValue, format!("track {i} is not a table"))
                        .primary(t.span.clone(), "expected a table of attribute values"),
                ),
            }
        }
        p
    }

    /// The values of `entries` (of the table at `span`) for `features`, in
    /// id order. `place` names the table; `top` says it is the robot's,
    /// where `tracks` is no feature.
    fn values(
        &mut self,
        entries: &[Entry],
        span: &Range<usize>,
        features: &[Feature],
        place: &str,
        top: bool,
    ) -> Vec<f64> {
        let kind = if top { "sensor" } else { "track attribute" };
        // Features a misspelt key stands for: the key's error says so, and
        // they are not reported missing as well.
        let mut meant = Vec::new();
        for e in entries {
            if (top && e.key == "tracks") || features.iter().any(|f| f.name == e.key) {
                continue;
            }
            let names = features.iter().map(|f| f.name.as_str());
            let help = match closest(&e.key, names.clone()) {
                Some(c) => {
                    meant.push(c);
                    format!("did you mean `{c}`?")
                }
                None => format!("the {kind}s are {}", names.collect::<Vec<_>>().join(", ")),
            };
            self.errors.push(
                Diagnostic::new(
                    Code::StateUnknown,
                    format!("{place} has no {kind} `{}`", e.key),
                )
                .primary(e.key_span.clone(), format!("no {kind} of this name"))
                .help(help),
            );
        }
        // A missing entry is labelled at the table: its first line.
        let table_start = span.start..span.start;
        features
            .iter()
            .map(|f| {
                let mut found = entries.iter().filter(|e| e.key == f.name);
                let first = found.next();
                for again in found {
                    let first = first.expect("a first entry");
                    self.errors.push(
                        Diagnostic::new(
                            Code::StateDuplicate,
                            format!("{place}: `{}` is given twice", f.name),
                        )
                        .primary(again.key_span.clone(), "given again here")
                        .secondary(first.key_span.clone(), "first given here"),
                    );
                }
                let Some(e) = first else {
                    if meant.contains(&f.name.as_str()) {
                        return 0.0;
                    }
                    self.errors.push(
                        Diagnostic::new(
                            Code::StateMissing,
                            format!("{place}: `{}` is missing", f.name),
                        )
                        .primary(table_start.clone(), format!("no `{}` here", f.name))
                        .help(format!(
                            "give `{}`, a value of {}",
                            f.name,
                            type_text(f)
                        )),
                    );
                    return 0.0;
                };
                match value(f, &e.value) {
                    Some(x) => {
                        self.notes.extend(beyond(f, place, x));
                        x
                    }
                    None => {
                        self.errors.push(self.not_a_value(f, &e.value, place));
                        0.0
                    }
                }
            })
            .collect()
    }

    /// The error for `node`, given for feature `f` of `place`, which is no
    /// value of it; a misspelt enum value gets the closest one as help.
    fn not_a_value(&self, f: &Feature, node: &Node, place: &str) -> Diagnostic {
        let ty = type_text(f);
        let d = Diagnostic::new(
            Code::StateValue,
            format!(
                "`{}` of {place} is {ty}, so {} is not a value of it",
                f.name,
                node.text(self.src)
            ),
        )
        .primary(node.span.clone(), format!("not a value of {ty}"));
        let suggestion = match (&f.ty, &node.kind) {
            (FeatureType::Enum(names), Kind::Text(name)) => {
                closest(name, names.iter().map(String::as_str))
            }
            _ => None,
        };
        match suggestion {
            Some(c) => d.help(format!("did you mean \"{c}\"?")),
            None => d,
        }
    }
}

/// The run-time value of `node` for feature `f`, if it is a value of it.
fn value(f: &Feature, node: &Node) -> Option<f64> {
    match (&f.ty, &node.kind) {
        (FeatureType::Bool, Kind::Bool(b)) => Some(f64::from(*b)),
        (FeatureType::Enum(names), Kind::Text(name)) => {
            names.iter().position(|n| n == name).map(|i| i as f64)
        }
        (FeatureType::Int { .. }, Kind::Number(x)) if x.is_infinite() || x.fract() == 0.0 => {
            Some(*x)
        }
        (FeatureType::Real { .. }, Kind::Number(x)) if !x.is_nan() => Some(*x),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use serde_json::Value;
    use srm_compiler::check::standard_vocabulary;

    /// A value given for a feature, and whether it is a value of it
    /// (`Some(beyond)`: it is, beyond the declared range or not) or not
    /// (`None`).
    type Given = (Value, Option<bool>);

    /// Values for each feature of the standard vocabulary, by name: right
    /// ones, ones beyond the range, wrong ones.
    fn givens(feature: &str) -> Vec<Given> {
        let v = |x: Value, ok: Option<bool>| (x, ok);
        let (ok, beyond, wrong) = (Some(false), Some(true), None);
        match feature {
            "Stall" | "Target_in_gripper" => vec![
                v(false.into(), ok),
                v(true.into(), ok),
                v(1.into(), wrong),
                v("yes".into(), wrong),
            ],
            "No_of_tracks" => vec![
                v(0.into(), ok),
                v(32.into(), ok),
                v(40.into(), beyond),
                v((-5).into(), beyond),
                v(2.5.into(), wrong),
                v("3".into(), wrong),
            ],
            "Range" => vec![
                v(1.2.into(), ok),
                v(9.into(), beyond),
                v((-1.0).into(), beyond),
                v("far".into(), wrong),
            ],
            "Bearing" | "Orientation" => vec![
                v(10.into(), ok),
                v((-1e9).into(), beyond),
                v(true.into(), wrong),
                v(Value::Null, wrong),
            ],
            "Identity" => vec![
                v("Robot".into(), ok),
                v("Opening".into(), ok),
                v("Nobody".into(), wrong),
                v(2.into(), wrong),
            ],
            other => panic!("no values for {other}"),
        }
    }

    /// Entries for `features`, each mostly given a right value, sometimes
    /// a wrong one or none; now and then a key that is no feature.
    fn entries(features: &[&'static str]) -> impl Strategy<Value = Vec<(String, Option<Given>)>> {
        let each: Vec<_> = features
            .iter()
            .map(|&f| {
                let (right, wrong): (Vec<_>, Vec<_>) =
                    givens(f).into_iter().partition(|g| g.1.is_some());
                let present = prop_oneof![
                    14 => proptest::sample::select(right),
                    1 => proptest::sample::select(wrong),
                ];
                // Mostly right, so that about a third of the states are.
                let entry = prop_oneof![19 => present.prop_map(Some), 1 => Just(None)];
                entry.prop_map(move |g| (f.to_string(), g))
            })
            .collect();
        (each, proptest::bool::weighted(0.1)).prop_map(|(mut list, unknown)| {
            if unknown {
                list.push(("Stal".to_string(), Some((false.into(), None))));
            }
            list
        })
    }

    /// The JSON object of `entries` (those given), whether all are right,
    /// and how many are beyond their ranges.
    fn object(
        entries: &[(String, Option<Given>)],
    ) -> (serde_json::Map<String, Value>, bool, usize) {
        let mut map = serde_json::Map::new();
        let (mut right, mut beyond) = (true, 0);
        for (name, given) in entries {
            match given {
                Some((value, ok)) => {
                    map.insert(name.clone(), value.clone());
                    right &= ok.is_some();
                    beyond += usize::from(*ok == Some(true));
                }
                None => right = false,
            }
        }
        (map, right, beyond)
    }

    /// The run-time value of a right `given` for feature `f`.
    fn expected(f: &Feature, given: &Value) -> f64 {
        match given {
            Value::Bool(b) => f64::from(*b),
            Value::String(s) => f.ty.value_names().iter().position(|n| n == s).unwrap() as f64,
            v => v.as_f64().unwrap(),
        }
    }

    /// Every error has an `E6xx` code and a primary label inside `text`.
    fn located(errors: &[Diagnostic], text: &str) -> bool {
        !errors.is_empty()
            && errors.iter().all(|d| {
                d.code.as_str().starts_with("E6")
                    && d.labels
                        .iter()
                        .any(|l| l.primary && l.span.end <= text.len())
            })
    }

    /// Deep nesting is an error at the place it gets too deep, not a stack
    /// overflow; so is a number beyond `f64`.
    #[test]
    fn deep_nesting_and_huge_numbers_are_located_errors() {
        let vocab = standard_vocabulary();
        let deep = "[".repeat(100_000) + &"]".repeat(100_000);
        for (text, format) in [
            (format!("tracks = {deep}"), Format::Toml),
            (format!("{{\"tracks\": {deep}}}"), Format::Json),
            ("{\"Stall\": 1e400}".to_string(), Format::Json),
        ] {
            let errors = read(&text, format, &vocab).unwrap_err();
            assert_eq!(errors.len(), 1, "{errors:?}");
            assert_eq!(errors[0].code, Code::StateSyntax);
            assert!(located(&errors, &text), "{errors:?}");
        }
    }

    proptest! {
        /// A state written as TOML or JSON gives its percept exactly when
        /// every sensor and track attribute is there with a value of its
        /// type and nothing else is, with one note per number beyond its
        /// range; otherwise located errors.
        #[test]
        fn a_state_is_read_exactly_when_it_is_right(
            sensors in entries(&["Stall", "Target_in_gripper", "No_of_tracks"]),
            tracks in proptest::collection::vec(
                entries(&["Range", "Bearing", "Orientation", "Identity"]), 0..4),
            json in proptest::bool::ANY,
        ) {
            let vocab = standard_vocabulary();
            let (mut top, mut right, mut beyond) = object(&sensors);
            let mut rows = Vec::new();
            for t in &tracks {
                let (row, r, b) = object(t);
                rows.push(Value::Object(row));
                right &= r;
                beyond += b;
            }
            top.insert("tracks".into(), Value::Array(rows.clone()));
            let state = Value::Object(top);
            // TOML has no null: such a state is written as JSON.
            let toml = (!json).then(|| toml::to_string(&state).ok()).flatten();
            let (text, format) = match toml {
                Some(t) => (t, Format::Toml),
                None => (state.to_string(), Format::Json),
            };
            match read(&text, format, &vocab) {
                Ok(s) => {
                    prop_assert!(right, "read although wrong:\n{text}");
                    prop_assert_eq!(s.notes.len(), beyond, "{:?}\n{}", s.notes, text);
                    for (i, f) in vocab.sensors.iter().enumerate() {
                        prop_assert_eq!(s.percept.sensors[i], expected(f, &state[&f.name]));
                    }
                    prop_assert_eq!(s.percept.n_tracks(), rows.len());
                    for (t, row) in rows.iter().enumerate() {
                        for (i, f) in vocab.tracks.iter().enumerate() {
                            prop_assert_eq!(s.percept.track(t)[i], expected(f, &row[&f.name]));
                        }
                    }
                }
                Err(errors) => {
                    prop_assert!(!right, "refused although right: {errors:?}\n{text}");
                    prop_assert!(located(&errors, &text), "{errors:?}\n{text}");
                }
            }
        }

        /// A percept of the simulator's values (any numbers, within their
        /// ranges or beyond) written by `to_toml` reads back to the same
        /// bits.
        #[test]
        fn a_written_state_reads_back_to_the_same_percept(
            flags in proptest::collection::vec(proptest::bool::ANY, 2),
            count in -5i64..100,
            tracks in proptest::collection::vec(
                (-1e3f64..1e3, -720f64..720.0, proptest::num::f64::NORMAL | proptest::num::f64::ZERO, 0usize..4), 0..5),
        ) {
            let vocab = standard_vocabulary();
            let mut percept = Percept::new(3, 4, tracks.len());
            percept.sensors = vec![f64::from(flags[0]), f64::from(flags[1]), count as f64];
            for &(range, bearing, orientation, identity) in &tracks {
                percept.push_track(&[range, bearing, orientation, identity as f64]);
            }
            let comments = ["a \"state\"".to_string(), String::new()];
            let text = to_toml(&percept, &vocab, &comments);
            prop_assert!(text.starts_with("# a \"state\"\n#"));
            let back = read(&text, Format::Toml, &vocab).map_err(|e| TestCaseError::fail(format!("{e:?}\n{text}")))?;
            let bits = |p: &Percept| {
                let mut all: Vec<u64> = p.sensors.iter().map(|v| v.to_bits()).collect();
                all.extend((0..p.n_tracks()).flat_map(|t| p.track(t).iter().map(|v| v.to_bits()).collect::<Vec<_>>()));
                all
            };
            prop_assert_eq!(back.percept.n_tracks(), percept.n_tracks());
            prop_assert_eq!(bits(&back.percept), bits(&percept), "{}", text);
        }

        /// Any text at all: a state or located errors, never a panic.
        #[test]
        fn any_text_gives_a_state_or_located_errors(text in "\\PC{0,200}", json in proptest::bool::ANY) {
            let format = if json { Format::Json } else { Format::Toml };
            if let Err(errors) = read(&text, format, &standard_vocabulary()) {
                prop_assert!(located(&errors, &text), "{errors:?}\n{text}");
            }
        }
    }
}
