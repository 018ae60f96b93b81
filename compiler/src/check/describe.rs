//! Types, numbers, normal-form tests and actions as diagnostics show them.

use crate::cond::{CheckedRule, Conj, Interval, ValueSet};
use crate::vocab::{Feature, FeatureType, Vocabulary};

/// A number as a user would write it: `4`, `0.7`, `-15`, `1e300`.
pub fn num(v: f64) -> String {
    if v == 0.0 || (1e-6..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A feature's type with its range and unit: `real [0, 4] m`, `bool`.
pub fn ty(f: &Feature) -> String {
    let base = match &f.ty {
        FeatureType::Bool => "bool".to_string(),
        FeatureType::Int { lo, hi } => format!("int [{}, {}]", num(*lo), num(*hi)),
        FeatureType::Real { lo, hi } => format!("real [{}, {}]", num(*lo), num(*hi)),
        FeatureType::Enum(v) => format!("enum {{{}}}", v.join(", ")),
    };
    match &f.unit {
        Some(u) if f.ty.range().is_some() => format!("{base} {u}"),
        _ => base,
    }
}

/// A feature as declared, for labels: "declared `Range : real [0, 4] m`".
pub fn declared(f: &Feature) -> String {
    format!("declared `{} : {}`", f.name, ty(f))
}

/// The range of a number feature in words: `between 0 and 4 m`.
pub fn range(f: &Feature) -> String {
    let (lo, hi) = f.ty.range().unwrap_or((f64::NAN, f64::NAN));
    let unit = f.unit.as_ref().map_or(String::new(), |u| format!(" {u}"));
    format!("between {} and {}{unit}", num(lo), num(hi))
}

/// One normal-form test, as a predicate: `Identity = Target`, `Range < 2.5`,
/// `Bearing = [-15, 15]`.
pub fn test(f: &Feature, set: &ValueSet) -> String {
    let name = &f.name;
    match set {
        ValueSet::Members(m) => {
            let names: Vec<&str> =
                f.ty.value_names()
                    .into_iter()
                    .enumerate()
                    .filter(|(i, _)| *i < 64 && m & (1u64 << i) != 0)
                    .map(|(_, n)| n)
                    .collect();
            match names.as_slice() {
                [one] => format!("{name} = {one}"),
                many => format!("{name} = {{{}}}", many.join(", ")),
            }
        }
        ValueSet::Range(i) => interval(name, i, f.ty.range()),
    }
}

fn interval(name: &str, i: &Interval, domain: Option<(f64, f64)>) -> String {
    let (dlo, dhi) = domain.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    if i.lo_closed && i.hi_closed && i.lo == i.hi {
        return format!("{name} = {}", num(i.lo));
    }
    let lower = !(i.lo_closed && i.lo <= dlo);
    let upper = !(i.hi_closed && i.hi >= dhi);
    let lo = format!(
        "{name} {} {}",
        if i.lo_closed { ">=" } else { ">" },
        num(i.lo)
    );
    let hi = format!(
        "{name} {} {}",
        if i.hi_closed { "<=" } else { "<" },
        num(i.hi)
    );
    match (lower, upper) {
        (true, true) if i.lo_closed && i.hi_closed => {
            format!("{name} = [{}, {}]", num(i.lo), num(i.hi))
        }
        (true, true) => format!("{lo} AND {hi}"),
        (true, false) => lo,
        (false, true) => hi,
        (false, false) => format!("{name} = [{}, {}]", num(i.lo), num(i.hi)),
    }
}

/// A conjunction, its tests joined by `AND`; `features` are those its ids
/// index.
pub fn conj(c: &Conj, features: &[Feature]) -> String {
    if c.tests.is_empty() {
        return "any attributes".to_string();
    }
    c.tests
        .iter()
        .map(|t| match features.get(t.feature) {
            Some(f) => test(f, &t.set),
            None => format!("feature #{}", t.feature),
        })
        .collect::<Vec<_>>()
        .join(" AND ")
}

/// A rule's action with its arguments, as written:
/// `TurnLeft (Speed = 0, Turn_rate = 30)`.
pub fn call(r: &CheckedRule, vocab: &Vocabulary) -> String {
    let Some(a) = vocab.actions.get(r.action) else {
        return format!("action #{}", r.action);
    };
    if a.params.is_empty() {
        return a.name.clone();
    }
    let args: Vec<String> = a
        .params
        .iter()
        .zip(&r.params)
        .map(|(p, v)| format!("{} = {}", p.name, num(*v)))
        .collect();
    format!("{} ({})", a.name, args.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feature(ty: FeatureType, unit: Option<&str>) -> Feature {
        Feature {
            name: "X".into(),
            ty,
            unit: unit.map(String::from),
        }
    }

    #[test]
    fn types_read_as_declared() {
        assert_eq!(
            ty(&feature(FeatureType::Real { lo: 0.0, hi: 4.0 }, Some("m"))),
            "real [0, 4] m"
        );
        assert_eq!(
            ty(&feature(FeatureType::Int { lo: 0.0, hi: 32.0 }, None)),
            "int [0, 32]"
        );
        assert_eq!(
            ty(&feature(
                FeatureType::Enum(vec!["A".into(), "B".into()]),
                None
            )),
            "enum {A, B}"
        );
        assert_eq!(num(0.7), "0.7");
        assert_eq!(num(-15.0), "-15");
        assert_eq!(num(1e300), "1e300");
    }

    #[test]
    fn tests_read_as_predicates() {
        let real = feature(FeatureType::Real { lo: 0.0, hi: 4.0 }, Some("m"));
        let below = Interval {
            lo: 0.0,
            lo_closed: true,
            hi: 2.5,
            hi_closed: false,
        };
        assert_eq!(test(&real, &ValueSet::Range(below)), "X < 2.5");
        assert_eq!(
            test(&real, &ValueSet::Range(Interval::closed(1.0, 2.0))),
            "X = [1, 2]"
        );
        assert_eq!(
            test(&real, &ValueSet::Range(Interval::closed(1.0, 4.0))),
            "X >= 1"
        );
        let open = Interval {
            lo: 1.0,
            lo_closed: false,
            hi: 2.0,
            hi_closed: false,
        };
        assert_eq!(test(&real, &ValueSet::Range(open)), "X > 1 AND X < 2");
        let e = feature(
            FeatureType::Enum(vec!["A".into(), "B".into(), "C".into()]),
            None,
        );
        assert_eq!(test(&e, &ValueSet::Members(0b010)), "X = B");
        assert_eq!(test(&e, &ValueSet::Members(0b101)), "X = {A, C}");
    }
}
