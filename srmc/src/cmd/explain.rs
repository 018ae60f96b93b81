//! `srmc explain RULES.srm --state STATE.toml`: what the rule engine makes
//! of one perceived state. Which rules match (the active set A(s)), which
//! fires and why (its strength, and the draw among ties), its witness
//! track, and for each rule that does not match the first of its tests, in
//! source order, that fails, with the value seen.
//!
//! A state file gives each own sensor by name and the tracks as a list, in
//! the order the robot sees them (nearest first):
//!
//! ```toml
//! Stall = false
//! Target_in_gripper = false
//! No_of_tracks = 1
//! tracks = [{ Range = 1.2, Bearing = 10, Orientation = 0, Identity = "Robot" }]
//! ```
//!
//! or the same as JSON. Values are checked against the vocabulary: a bool
//! is `true` or `false`, an enum value its name, an int an integer. A number
//! beyond its declared range is what a real sensor may report: the rules
//! judge it as the nearest bound, and the report says so.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use srm_compiler::cond::{CheckedRule, Group, Test, ValueSet};
use srm_compiler::lower::lower;
use srm_compiler::render::line_col;
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};
use srm_runtime::{Percept, Program, Scratch, decide};

use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;

/// Explain what the rules decide in one state, and why.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file; `-` reads standard input.
    file: String,

    /// The perceived state: a `.toml` or `.json` file.
    #[arg(long, value_name = "FILE")]
    state: PathBuf,

    /// The seed of the draw among rules of equal highest strength.
    #[arg(long, default_value_t = 0)]
    seed: u64,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let (source, checked) = match checked_rules(&args.file, args.color) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let state_name = args.state.display().to_string();
    let format = match args.state.extension().and_then(|e| e.to_str()) {
        Some("json") => StateFormat::Json,
        Some("toml") => StateFormat::Toml,
        _ => {
            eprintln!("error: `{state_name}`: a state file is `.toml` or `.json`");
            return ExitCode::from(2);
        }
    };
    let text = match std::fs::read_to_string(&args.state) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read `{state_name}`: {e}");
            return ExitCode::from(2);
        }
    };
    let (percept, notes) =
        match parse_state(&text, format).and_then(|v| percept(&v, &checked.vocab)) {
            Ok(p) => p,
            Err(errors) => {
                for e in &errors {
                    eprintln!("error: {state_name}: {e}");
                }
                return ExitCode::from(1);
            }
        };
    let program = lower(&checked.rules, &checked.vocab);
    let report = explain(
        &program,
        &checked.rules,
        &checked.vocab,
        &percept,
        &source.text,
        args.seed,
    );
    let mut header = format!(
        "rules `{}`, state `{state_name}`: {} sensors, {} tracks\n\n",
        source.name,
        percept.sensors.len(),
        percept.n_tracks()
    );
    for note in &notes {
        let _ = writeln!(header, "note: {note}");
    }
    if !notes.is_empty() {
        header.push('\n');
    }
    let _ = std::io::stdout()
        .lock()
        .write_all((header + &report).as_bytes());
    ExitCode::SUCCESS
}

/// The formats of state files, by extension.
#[derive(Clone, Copy)]
enum StateFormat {
    Json,
    Toml,
}

/// The state file as JSON values, whichever its format.
fn parse_state(text: &str, format: StateFormat) -> Result<Value, Vec<String>> {
    match format {
        StateFormat::Json => {
            serde_json::from_str(text).map_err(|e| vec![format!("not valid JSON: {e}")])
        }
        StateFormat::Toml => toml::from_str::<toml::Table>(text)
            .map_err(|e| vec![format!("not valid TOML: {e}")])
            .and_then(|t| serde_json::to_value(t).map_err(|e| vec![e.to_string()])),
    }
}

/// How `f`'s type reads: `bool`, `real [0, 4] m`, `enum {Robot, Target}`.
fn type_text(f: &Feature) -> String {
    let unit = f.unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default();
    match &f.ty {
        FeatureType::Bool => "bool".to_string(),
        FeatureType::Int { lo, hi } => format!("int [{lo}, {hi}]{unit}"),
        FeatureType::Real { lo, hi } => format!("real [{lo}, {hi}]{unit}"),
        FeatureType::Enum(v) => format!("enum {{{}}}", v.join(", ")),
    }
}

/// The run-time value of `v` for feature `f` (`what` names it in errors).
fn value(f: &Feature, v: &Value, what: &str) -> Result<f64, String> {
    let wrong = || format!("{what} is {}, so {v} is not a value of it", type_text(f));
    match &f.ty {
        FeatureType::Bool => v.as_bool().map(f64::from).ok_or_else(wrong),
        FeatureType::Enum(names) => {
            let name = v.as_str().ok_or_else(wrong)?;
            names
                .iter()
                .position(|n| n == name)
                .map(|i| i as f64)
                .ok_or_else(wrong)
        }
        FeatureType::Int { .. } | FeatureType::Real { .. } => {
            let x = v.as_f64().ok_or_else(wrong)?;
            let int = matches!(f.ty, FeatureType::Int { .. });
            if x.is_nan() || (int && x.is_finite() && x.fract() != 0.0) {
                return Err(wrong());
            }
            Ok(x)
        }
    }
}

/// What a state says, for the report.
struct Said {
    /// Each missing, unknown or ill-typed entry.
    errors: Vec<String>,
    /// Each number beyond its declared range, and what it is judged as.
    notes: Vec<String>,
}

/// The values of `object` for `features`, in id order, into `said` what is
/// wrong or beyond a range. `skip` is a key that is not a feature, `place`
/// says whose features they are.
fn values(
    object: &serde_json::Map<String, Value>,
    features: &[Feature],
    skip: Option<&str>,
    place: &str,
    said: &mut Said,
) -> Vec<f64> {
    let errors = &mut said.errors;
    for key in object.keys().filter(|k| Some(k.as_str()) != skip) {
        if !features.iter().any(|f| &f.name == key) {
            let names: Vec<&str> = features.iter().map(|f| f.name.as_str()).collect();
            errors.push(format!(
                "{place} has no `{key}` (it has {})",
                names.join(", ")
            ));
        }
    }
    features
        .iter()
        .map(|f| match object.get(&f.name) {
            None => {
                errors.push(format!(
                    "{place}: `{}` ({}) is missing",
                    f.name,
                    type_text(f)
                ));
                0.0
            }
            Some(v) => match value(f, v, &format!("`{}` of {place}", f.name)) {
                Ok(x) => {
                    let judged = f.ty.as_declared(x);
                    if judged != x {
                        said.notes.push(format!(
                            "`{}` of {place} is {x}, beyond {}: the rules judge it as {judged}",
                            f.name,
                            type_text(f)
                        ));
                    }
                    x
                }
                Err(e) => {
                    errors.push(e);
                    0.0
                }
            },
        })
        .collect()
}

/// The percept a state describes with a note for each number beyond its
/// range, or every error in it.
fn percept(state: &Value, vocab: &Vocabulary) -> Result<(Percept, Vec<String>), Vec<String>> {
    let mut said = Said {
        errors: Vec::new(),
        notes: Vec::new(),
    };
    let Some(top) = state.as_object() else {
        return Err(vec![
            "a state is a table of sensor values and `tracks`".to_string(),
        ]);
    };
    let sensors = values(top, &vocab.sensors, Some("tracks"), "the robot", &mut said);
    let tracks = match top.get("tracks") {
        None => Vec::new(),
        Some(Value::Array(list)) => list.iter().collect(),
        Some(other) => {
            said.errors
                .push(format!("`tracks` is a list of tables, not {other}"));
            Vec::new()
        }
    };
    let mut p = Percept::new(vocab.sensors.len(), vocab.tracks.len(), tracks.len());
    p.sensors = sensors;
    for (i, t) in tracks.iter().enumerate() {
        match t.as_object() {
            Some(obj) => {
                let row = values(obj, &vocab.tracks, None, &format!("track {i}"), &mut said);
                p.push_track(&row);
            }
            None => said
                .errors
                .push(format!("track {i} is a table of attribute values, not {t}")),
        }
    }
    if said.errors.is_empty() {
        Ok((p, said.notes))
    } else {
        Err(said.errors)
    }
}

/// A value as the rules write it: a bool or enum by name.
fn shown(f: &Feature, v: f64) -> String {
    match f.ty.value_names().get(v as usize) {
        Some(name) if f.ty.cardinality().is_some() => name.to_string(),
        _ => format!("{v}"),
    }
}

/// The values a test admits: `[0, 2.5)`, `{Robot, Target}`.
fn set_text(f: &Feature, set: &ValueSet) -> String {
    match set {
        ValueSet::Range(i) => format!(
            "{}{}, {}{}",
            if i.lo_closed { "[" } else { "(" },
            i.lo,
            i.hi,
            if i.hi_closed { "]" } else { ")" }
        ),
        ValueSet::Members(m) => {
            let names = f.ty.value_names();
            let admitted: Vec<&str> = (0..names.len())
                .filter(|&i| m & (1 << i) != 0)
                .map(|i| names[i])
                .collect();
            format!("{{{}}}", admitted.join(", "))
        }
    }
}

/// Why `t` fails on `values`, if it does (on the value as judged: a
/// number beyond its range as the nearest bound).
fn test_failure(t: &Test, features: &[Feature], values: &[f64], src: &str) -> Option<String> {
    let (f, v) = (&features[t.feature], values[t.feature]);
    (!t.set.contains(f.ty.as_declared(v))).then(|| {
        format!(
            "`{}` fails: {} is {}, not in {}",
            &src[t.span.clone()],
            f.name,
            shown(f, v),
            set_text(f, &t.set)
        )
    })
}

/// Why `rule` does not match: its first failing test or group, in source
/// order, with the values seen.
fn why_not(rule: &CheckedRule, vocab: &Vocabulary, percept: &Percept, src: &str) -> String {
    enum Part<'a> {
        Own(&'a Test),
        Group(&'a Group),
    }
    let c = &rule.condition;
    let mut parts: Vec<(usize, Part)> = c
        .own
        .tests
        .iter()
        .map(|t| (t.span.start, Part::Own(t)))
        .collect();
    parts.extend(c.groups.iter().map(|g| (g.span.start, Part::Group(g))));
    parts.sort_by_key(|(at, _)| *at);
    let tracks = || (0..percept.n_tracks()).map(|t| (t, percept.track(t)));
    for (_, part) in parts {
        match part {
            Part::Own(t) => {
                if let Some(why) = test_failure(t, &vocab.sensors, &percept.sensors, src) {
                    return why;
                }
            }
            Part::Group(g) => {
                let text = &src[g.span.clone()];
                let judged = |row: &[f64]| -> Vec<f64> {
                    let judge = |(v, f): (&f64, &Feature)| f.ty.as_declared(*v);
                    row.iter().zip(&vocab.tracks).map(judge).collect()
                };
                let meets = tracks()
                    .find(|(_, row)| g.conj.matches(&judged(row)))
                    .map(|(t, _)| t);
                match (g.negated, meets) {
                    (true, Some(t)) => return format!("`{text}` fails: track {t} meets it"),
                    (false, None) if percept.n_tracks() == 0 => {
                        return format!("`{text}` fails: there are no tracks");
                    }
                    (false, None) => {
                        let mut out = format!("`{text}` fails: no track meets it");
                        for (t, row) in tracks() {
                            let mut tests: Vec<&Test> = g.conj.tests.iter().collect();
                            tests.sort_by_key(|t| t.span.start);
                            let why = tests
                                .iter()
                                .find_map(|x| test_failure(x, &vocab.tracks, row, src));
                            let _ = write!(out, "\n      track {t}: {}", why.unwrap_or_default());
                        }
                        return out;
                    }
                    _ => {}
                }
            }
        }
    }
    NO_REASON.to_string()
}

/// What [`why_not`] says of a rule whose every test holds.
const NO_REASON: &str = "every test holds, yet the engine found no match (please report this)";

/// The explanation, as text.
fn explain(
    program: &Program,
    rules: &[CheckedRule],
    vocab: &Vocabulary,
    percept: &Percept,
    src: &str,
    seed: u64,
) -> String {
    let mut scratch = Scratch::new(program);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let decision = decide(
        program,
        program.strengths(),
        percept,
        &mut rng,
        &mut scratch,
    );
    let line = |r: usize| line_col(src, rules[r].name_span.start).line;
    let mut out = String::new();

    let mut active: Vec<usize> = scratch.active_rules().collect();
    active.sort_by(|&a, &b| program.strengths()[b].total_cmp(&program.strengths()[a]));
    let width = rules.iter().map(|r| r.name.len()).max().unwrap_or(0);
    let _ = writeln!(
        out,
        "matching rules (the active set A(s)): {} of {}",
        active.len(),
        rules.len()
    );
    for &r in &active {
        let witness = match srm_runtime::witness(program, r, percept) {
            Some(t) => format!("  witness: track {t}"),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "  {:width$}  strength {}{witness}",
            rules[r].name, rules[r].strength
        );
    }

    out.push('\n');
    match decision {
        None => out.push_str("fires: nothing, no rule matches\n"),
        Some(d) => {
            let s = program.strengths()[d.rule];
            let tied: Vec<&str> = active
                .iter()
                .filter(|&&r| program.strengths()[r] == s)
                .map(|&r| rules[r].name.as_str())
                .collect();
            let why = if tied.len() == 1 {
                format!("the highest strength, {s}")
            } else {
                format!(
                    "drawn (seed {seed}) among the {} rules of highest strength {s}: {}",
                    tied.len(),
                    tied.join(", ")
                )
            };
            let _ = writeln!(
                out,
                "fires: {} (line {}), {why}",
                rules[d.rule].name,
                line(d.rule)
            );
            let action = &vocab.actions[d.action];
            let args: Vec<String> = action
                .params
                .iter()
                .zip(program.params(d.rule))
                .map(|(p, v)| format!("{} = {v}", p.name))
                .collect();
            let call = if args.is_empty() {
                action.name.clone()
            } else {
                format!("{} ({})", action.name, args.join(", "))
            };
            let _ = writeln!(out, "  Action = {call}");
            if let Some(t) = d.witness {
                let row = percept.track(t);
                let attrs: Vec<String> = vocab
                    .tracks
                    .iter()
                    .zip(row)
                    .map(|(f, &v)| format!("{} = {}", f.name, shown(f, v)))
                    .collect();
                let _ = writeln!(
                    out,
                    "  witness: track {t} ({}), the first track meeting its EXIST",
                    attrs.join(", ")
                );
            }
        }
    }

    let failing: Vec<usize> = (0..rules.len())
        .filter(|&r| !scratch.is_active(r))
        .collect();
    if !failing.is_empty() {
        out.push_str("\nrules that do not match:\n");
        for r in failing {
            let _ = writeln!(
                out,
                "  {} (line {}): {}",
                rules[r].name,
                line(r),
                why_not(&rules[r], vocab, percept, src)
            );
        }
    }
    out
}

/// Random rulebases and percepts, shared with the compiler's tests.
#[cfg(test)]
#[path = "../../../compiler/benches/support/rulegen.rs"]
mod rulegen;

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;
    use srm_compiler::check::{check_source, standard_vocabulary};
    use srm_compiler::print::print_rule;

    /// On random rulebases and percepts, readings beyond the declared
    /// ranges included, explain reads the tests as the engine does: a rule
    /// it finds a failing test in is exactly one the engine found inactive.
    #[test]
    fn a_reason_is_found_exactly_for_the_rules_that_do_not_match() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut reasons = 0;
        for _ in 0..30 {
            let rules = rulegen::rules(&mut rng, &vocab, 30);
            let src: String = rules.iter().map(|r| print_rule(r) + "\n").collect();
            let (_, checked) = check_source(&src, &|_| Err("no files".into()));
            assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
            let program = lower(&checked.rules, &checked.vocab);
            let mut scratch = Scratch::new(&program);
            for _ in 0..20 {
                let n_tracks = rng.random_range(0..8);
                let view = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                srm_runtime::match_rules(&program, &view, &mut scratch);
                for (r, rule) in checked.rules.iter().enumerate() {
                    let why = why_not(rule, &checked.vocab, &view, &src);
                    assert_eq!(
                        why == NO_REASON,
                        scratch.is_active(r),
                        "rule {r}: {why}\n{src}\n{view:?}"
                    );
                    reasons += usize::from(why != NO_REASON);
                }
            }
        }
        assert!(reasons > 1000, "only {reasons} rules failed a test");
    }

    /// A value given for a feature: what it is, and whether it is a value
    /// of the feature (`Some(beyond)`: it is, and beyond the declared range
    /// or not) or is wrong (`None`).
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

    /// Entries for `features`: each given (a choice of its values) or
    /// left out, and maybe a key that is no feature.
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

    /// The JSON object of `entries` (those given), and whether all are
    /// right, and how many are beyond their ranges.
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

    use proptest::prelude::*;

    proptest::proptest! {
        /// A state written as TOML or JSON gives its percept exactly when
        /// every sensor and track attribute is there with a value of its
        /// type and nothing else is, with one note per number beyond its
        /// range; otherwise errors, never a panic.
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
            top.insert("tracks".into(), Value::Array(rows));
            let state = Value::Object(top);
            let (text, format) = if json {
                (state.to_string(), StateFormat::Json)
            } else {
                (toml::to_string(&state).expect("a table"), StateFormat::Toml)
            };
            match parse_state(&text, format).and_then(|v| percept(&v, &vocab)) {
                Ok((p, notes)) => {
                    prop_assert!(right, "read although wrong:\n{text}");
                    prop_assert_eq!(p.n_tracks(), tracks.len());
                    prop_assert_eq!(notes.len(), beyond, "{:?}\n{}", notes, text);
                    for (f, feature) in vocab.sensors.iter().enumerate() {
                        let given = state[&feature.name].clone();
                        prop_assert_eq!(value(feature, &given, "x"), Ok(p.sensors[f]));
                    }
                }
                Err(errors) => {
                    prop_assert!(!right, "refused although right: {errors:?}\n{text}");
                    prop_assert!(!errors.is_empty());
                }
            }
        }

        /// Any text at all: a percept or errors, never a panic.
        #[test]
        fn any_state_text_gives_a_percept_or_errors(text in "\\PC{0,200}", json in proptest::bool::ANY) {
            let format = if json { StateFormat::Json } else { StateFormat::Toml };
            if let Err(errors) = parse_state(&text, format).and_then(|v| percept(&v, &standard_vocabulary())) {
                prop_assert!(!errors.is_empty());
            }
        }
    }
}
