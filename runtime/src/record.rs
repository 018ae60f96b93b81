//! Recordings: what a robot perceived and decided, one JSON line per
//! decision, for `srmc replay` to run other rules on later.
//!
//! A line is one JSON object (keys in this order; `srmc replay` reads any):
//!
//! ```json
//! {"robot":3,"step":412,"decision":{"rule":"GoToTarget","action":"ApproachTarget","params":{"Speed":0.5},"track":0},"state":{"Stall":false,"tracks":[{"Range":1.2,"Identity":"Target"}]}}
//! ```
//!
//! - `robot` and `step`: the caller's numbers for the robot and the control
//!   step;
//! - `decision`: the rule that fired, its action and parameters by name, and
//!   `track`, the witness (the index in `tracks` of the track its `EXIST`
//!   found; absent when the rule has none); `null` when no rule matched;
//! - `state`: the percept as a JSON state file gives it (`srmc explain
//!   --state`): each own sensor by name, then `tracks` in percept order, a
//!   bool as `true`/`false`, an enum value by name, a number as the
//!   shortest decimal that reads back to the same `f64`.
//!
//! JSON has no infinities: an infinite reading is written as the largest
//! finite `f64` of its sign, which every test judges alike (both lie beyond
//! any declared range, so both count as its nearest bound). NaN, which no
//! test holds for, is written `null`, and `srmc replay` refuses it. Names
//! are written as they are: the vocabulary's grammar makes them
//! identifiers, which need no escaping.
//!
//! Writing goes through [`core::fmt::Write`], so a controller can record
//! into a fixed buffer; it allocates nothing.

use core::fmt::{self, Write};

use crate::engine::Decision;
use crate::percept::Percept;
use crate::program::{FeatureInfo, Program};

/// Writes the recording line of `decision` (what `program` decided on
/// `percept`; `None`: no rule matched) by `robot` at `step`, without the
/// line break.
pub fn write_line(
    out: &mut impl Write,
    program: &Program,
    robot: u64,
    step: u64,
    percept: &Percept,
    decision: Option<&Decision>,
) -> fmt::Result {
    write!(out, "{{\"robot\":{robot},\"step\":{step},\"decision\":")?;
    match decision {
        None => out.write_str("null")?,
        Some(d) => write_decision(out, program, d)?,
    }
    out.write_str(",\"state\":{")?;
    let sig = program.signature();
    for (f, &v) in sig.sensors.iter().zip(&percept.sensors) {
        write!(out, "\"{}\":", f.name)?;
        write_value(out, f, v)?;
        out.write_char(',')?;
    }
    out.write_str("\"tracks\":[")?;
    for t in 0..percept.n_tracks() {
        if t > 0 {
            out.write_char(',')?;
        }
        out.write_char('{')?;
        for (k, (f, &v)) in sig.track_attrs.iter().zip(percept.track(t)).enumerate() {
            if k > 0 {
                out.write_char(',')?;
            }
            write!(out, "\"{}\":", f.name)?;
            write_value(out, f, v)?;
        }
        out.write_char('}')?;
    }
    out.write_str("]}}")
}

fn write_decision(out: &mut impl Write, program: &Program, d: &Decision) -> fmt::Result {
    let action = &program.signature().actions[d.action];
    write!(
        out,
        "{{\"rule\":\"{}\",\"action\":\"{}\",\"params\":{{",
        program.rule_name(d.rule),
        action.name
    )?;
    for (k, (name, &v)) in action.params.iter().zip(program.params(d.rule)).enumerate() {
        if k > 0 {
            out.write_char(',')?;
        }
        write!(out, "\"{name}\":")?;
        write_number(out, v)?;
    }
    out.write_char('}')?;
    if let Some(t) = d.witness {
        write!(out, ",\"track\":{t}")?;
    }
    out.write_char('}')
}

/// A value of feature `f`: a bool or enum value by name when it is one,
/// else a number.
fn write_value(out: &mut impl Write, f: &FeatureInfo, v: f64) -> fmt::Result {
    let named = (v >= 0.0 && integral(v))
        .then(|| f.values.get(v as usize))
        .flatten();
    match named {
        Some(name) if name == "false" || name == "true" => out.write_str(name),
        Some(name) => write!(out, "\"{name}\""),
        None => write_number(out, v),
    }
}

/// `v` as JSON: an integral value as an integer, another as the shortest
/// decimal that reads back to it, infinities as the largest finite value of
/// their sign, NaN as `null`.
fn write_number(out: &mut impl Write, v: f64) -> fmt::Result {
    if v.is_nan() {
        out.write_str("null")
    } else if v.is_infinite() {
        write!(out, "{:?}", f64::MAX.copysign(v))
    } else if integral(v) {
        // As an integer: the same digits, written without float formatting.
        write!(out, "{}", v as i64)
    } else {
        write!(out, "{v:?}")
    }
}

/// Whether `v` is an integer of at most 15 digits (written as one).
fn integral(v: f64) -> bool {
    v.abs() < 1e15 && v == (v as i64) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::{GroupSpec, RuleSpec, Set, TestSpec};
    use crate::program::{ActionInfo, Signature};

    fn program() -> Program {
        let feature = |name: &str, values: &[&str]| FeatureInfo {
            name: name.into(),
            values: values.iter().map(|v| v.to_string()).collect(),
        };
        let signature = Signature {
            sensors: vec![feature("Stall", &["false", "true"]), feature("Count", &[])],
            track_attrs: vec![
                feature("Range", &[]),
                feature("Identity", &["Robot", "Target"]),
            ],
            actions: vec![ActionInfo {
                name: "ApproachTarget".into(),
                params: vec!["Speed".into()],
            }],
        };
        let target = TestSpec {
            feature: 1,
            set: Set::Members(0b10),
        };
        let rules = [RuleSpec {
            name: "GoToTarget".into(),
            strength: 0.8,
            action: 0,
            params: vec![0.5],
            own: vec![],
            groups: vec![GroupSpec {
                negated: false,
                tests: vec![target],
            }],
            witness: Some(0),
        }];
        Program::build(7, signature, &rules).unwrap()
    }

    fn line(program: &Program, percept: &Percept, decision: Option<&Decision>) -> String {
        let mut out = String::new();
        write_line(&mut out, program, 3, 412, percept, decision).unwrap();
        out
    }

    #[test]
    fn a_line_gives_the_decision_and_the_state_by_name() {
        let program = program();
        let mut p = Percept::new(2, 2, 2);
        p.sensors = vec![0.0, 2.0];
        p.push_track(&[4.5, 0.0]);
        p.push_track(&[1.25, 1.0]);
        let d = Decision {
            rule: 0,
            action: 0,
            witness: Some(1),
        };
        assert_eq!(
            line(&program, &p, Some(&d)),
            r#"{"robot":3,"step":412,"decision":{"rule":"GoToTarget","action":"ApproachTarget","params":{"Speed":0.5},"track":1},"state":{"Stall":false,"Count":2,"tracks":[{"Range":4.5,"Identity":"Robot"},{"Range":1.25,"Identity":"Target"}]}}"#
        );
        p.clear_tracks();
        assert_eq!(
            line(&program, &p, None),
            r#"{"robot":3,"step":412,"decision":null,"state":{"Stall":false,"Count":2,"tracks":[]}}"#
        );
    }

    #[test]
    fn numbers_read_back_to_the_same_value_and_json_has_no_infinities() {
        let mut out = String::new();
        let cases = [
            (0.1, "0.1"),
            (-3.0, "-3"),
            (1e300, "1e300"),
            (1e-7, "1e-7"),
            (f64::INFINITY, "1.7976931348623157e308"),
            (f64::NEG_INFINITY, "-1.7976931348623157e308"),
            (f64::NAN, "null"),
        ];
        for (v, want) in cases {
            out.clear();
            write_number(&mut out, v).unwrap();
            assert_eq!(out, want, "{v}");
            if v.is_finite() {
                assert_eq!(out.parse::<f64>(), Ok(v));
            }
        }
    }

    #[test]
    fn a_value_that_names_nothing_is_written_as_a_number() {
        let program = program();
        let mut p = Percept::new(2, 2, 1);
        p.sensors = vec![0.5, 1.0];
        p.push_track(&[1.0, 7.0]);
        assert_eq!(
            line(&program, &p, None),
            r#"{"robot":3,"step":412,"decision":null,"state":{"Stall":0.5,"Count":1,"tracks":[{"Range":1,"Identity":7}]}}"#
        );
    }
}
