//! One predicate against one feature's declared type: the normalized set of
//! values it admits, or the errors that stop it. Also the checks of a single
//! number against a declared range, which action arguments share, and the
//! collection of tests into a normal-form conjunction.

use crate::ast::{Ident, Number, Op, Predicate, Span, Value};
use crate::codes::Code;
use crate::cond::{Conj, Interval, Test, ValueSet};
use crate::diag::Diagnostic;
use crate::vocab::{Feature, FeatureType};

use super::{describe, suggest};

/// The errors of the number `n` given for `f` (`what` names it in messages,
/// as in "`Range`" or "parameter `Speed`"): outside the declared range, or
/// not an integer for an int. At most one error.
pub fn literal(n: &Number, f: &Feature, what: &str) -> Option<Diagnostic> {
    let (lo, hi) = f.ty.range()?;
    let v = n.value;
    if v < lo || v > hi {
        return Some(
            Diagnostic::new(
                Code::OutOfRange,
                format!("`{}` is outside the range of {what}", describe::num(v)),
            )
            .primary(n.span.clone(), describe::declared(f))
            .help(format!("use a value {}", describe::range(f))),
        );
    }
    if matches!(f.ty, FeatureType::Int { .. }) && v.fract() != 0.0 {
        return Some(
            Diagnostic::new(
                Code::NotInteger,
                format!(
                    "{what} is an int, but `{}` is not an integer",
                    describe::num(v)
                ),
            )
            .primary(n.span.clone(), "not an integer")
            .help(format!(
                "write `{}` or `{}`",
                describe::num(v.floor()),
                describe::num(v.ceil())
            )),
        );
    }
    None
}

/// The normalized set of values `p` admits for the feature `f` it tests.
pub fn value_set(p: &Predicate, f: &Feature) -> Result<ValueSet, Vec<Diagnostic>> {
    match f.ty {
        FeatureType::Bool | FeatureType::Enum(_) => named_set(p, f),
        FeatureType::Int { .. } | FeatureType::Real { .. } => number_set(p, f),
    }
}

/// How `f`'s values are written, for help lines: "`Stall = true` or `Stall =
/// false`".
fn usage(f: &Feature) -> String {
    let n = &f.name;
    match &f.ty {
        FeatureType::Bool => format!("`{n} = true` or `{n} = false`"),
        FeatureType::Enum(v) => match v.as_slice() {
            [a, b, ..] => format!("`{n} = {a}` or `{n} = {{{a}, {b}}}`"),
            [a] => format!("`{n} = {a}`"),
            [] => String::new(),
        },
        FeatureType::Int { .. } | FeatureType::Real { .. } => {
            format!(
                "`{n} < x`, `{n} >= x`, `{n} = x` or `{n} = [lo, hi]` with numbers {}",
                describe::range(f)
            )
        }
    }
}

/// What kind of value the source wrote, for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Number(_) => "a number",
        Value::Interval { .. } => "an interval",
        Value::Ident(_) => "a name",
        Value::Set { .. } => "a set",
    }
}

fn type_kind(f: &Feature) -> &'static str {
    match f.ty {
        FeatureType::Bool => "a bool",
        FeatureType::Enum(_) => "an enum",
        FeatureType::Int { .. } => "an int",
        FeatureType::Real { .. } => "a real",
    }
}

fn bad_value(p: &Predicate, f: &Feature) -> Vec<Diagnostic> {
    vec![
        Diagnostic::new(
            Code::BadValue,
            format!(
                "`{}` is {}, and cannot be compared with {}",
                f.name,
                type_kind(f),
                kind(&p.value)
            ),
        )
        .primary(p.value.span(), describe::declared(f))
        .help(format!("write {}", usage(f))),
    ]
}

/// A bool or an enum: `= Value` or `= {A, B}` (enums only).
fn named_set(p: &Predicate, f: &Feature) -> Result<ValueSet, Vec<Diagnostic>> {
    if p.op != Op::Eq {
        return Err(vec![
            Diagnostic::new(
                Code::BadOperator,
                format!(
                    "`{}` does not apply to `{}`, {}",
                    p.op.as_str(),
                    f.name,
                    type_kind(f)
                ),
            )
            .primary(p.op_span.clone(), describe::declared(f))
            .help(format!("write {}", usage(f))),
        ]);
    }
    let member = |id: &Ident| -> Result<u64, Diagnostic> {
        match f.ty.value_index(&id.name) {
            Some(i) => Ok(1u64 << i),
            None => {
                let names = f.ty.value_names();
                let d = Diagnostic::new(
                    Code::UnknownValue,
                    format!("`{}` is not a value of `{}`", id.name, f.name),
                )
                .primary(id.span.clone(), describe::declared(f));
                Err(suggest::unknown(d, id, &names, "values"))
            }
        }
    };
    match &p.value {
        Value::Ident(id) => member(id).map(ValueSet::Members).map_err(|d| vec![d]),
        Value::Set { items, .. } if matches!(f.ty, FeatureType::Enum(_)) => {
            let (mut bits, mut errors) = (0u64, Vec::new());
            for id in items {
                match member(id) {
                    Ok(b) => bits |= b,
                    Err(d) => errors.push(d),
                }
            }
            if errors.is_empty() {
                Ok(ValueSet::Members(bits))
            } else {
                Err(errors)
            }
        }
        _ => Err(bad_value(p, f)),
    }
}

/// An int or a real: `<`, `<=`, `>`, `>=`, `= x`, `= [lo, hi]`.
fn number_set(p: &Predicate, f: &Feature) -> Result<ValueSet, Vec<Diagnostic>> {
    let what = format!("`{}`", f.name);
    let mut errors = Vec::new();
    let raw = match (&p.value, p.op) {
        (Value::Ident(_) | Value::Set { .. }, _) => return Err(bad_value(p, f)),
        (Value::Interval { lo, hi, .. }, Op::Eq) => {
            errors.extend([lo, hi].into_iter().filter_map(|n| literal(n, f, &what)));
            if lo.value > hi.value {
                errors.push(
                    Diagnostic::new(Code::EmptyInterval, "this interval is empty")
                        .primary(
                            p.value.span(),
                            format!(
                                "no value is at least {} and at most {}",
                                describe::num(lo.value),
                                describe::num(hi.value)
                            ),
                        )
                        .help(format!(
                            "the lower bound comes first: `[{}, {}]`",
                            describe::num(hi.value),
                            describe::num(lo.value)
                        )),
                );
            }
            Interval::closed(lo.value, hi.value)
        }
        (Value::Interval { lo, hi, .. }, op) => {
            return Err(vec![
                Diagnostic::new(
                    Code::BadOperator,
                    format!("an interval is compared with `=`, not `{}`", op.as_str()),
                )
                .primary(p.op_span.clone(), "this operator takes a number")
                .help(format!(
                    "write `{} = [{}, {}]`",
                    f.name,
                    describe::num(lo.value),
                    describe::num(hi.value)
                )),
            ]);
        }
        (Value::Number(n), op) => {
            errors.extend(literal(n, f, &what));
            let v = n.value;
            let (inf, sup) = (f64::NEG_INFINITY, f64::INFINITY);
            match op {
                Op::Eq => Interval::closed(v, v),
                Op::Lt => Interval {
                    lo: inf,
                    lo_closed: false,
                    hi: v,
                    hi_closed: false,
                },
                Op::Le => Interval {
                    lo: inf,
                    lo_closed: false,
                    hi: v,
                    hi_closed: true,
                },
                Op::Gt => Interval {
                    lo: v,
                    lo_closed: false,
                    hi: sup,
                    hi_closed: false,
                },
                Op::Ge => Interval {
                    lo: v,
                    lo_closed: true,
                    hi: sup,
                    hi_closed: false,
                },
            }
        }
    };
    if errors.is_empty() {
        Ok(f.ty.normalize(ValueSet::Range(raw)))
    } else {
        Err(errors)
    }
}

/// Two tests of one feature that no value passes together, or one test that
/// admits no declared value (`with` is `None`).
#[derive(Clone, Debug)]
pub struct Conflict {
    pub feature: usize,
    pub span: Span,
    pub with: Option<Span>,
}

/// Collects the tests of one conjunction into normal form, noting the tests
/// that always hold (dropped) and the conflicts (kept: the conjunction is
/// then unsatisfiable), for the caller to word as fits its place.
#[derive(Default)]
pub struct ConjBuilder {
    pub conj: Conj,
    /// Predicates that admit the whole declared domain, with their feature.
    pub always: Vec<(Span, usize)>,
    pub conflicts: Vec<Conflict>,
}

impl ConjBuilder {
    /// Adds the normalized test `set` of feature number `feature` (`f`),
    /// written at `span`.
    pub fn add(&mut self, feature: usize, f: &Feature, set: ValueSet, span: Span) {
        if f.ty.admits_all(&set) {
            self.always.push((span, feature));
            return;
        }
        let before = self.conj.test(feature).map(|t| (t.set, t.span.clone()));
        self.conj.add(Test {
            feature,
            set,
            span: span.clone(),
        });
        let empty = self.conj.test(feature).is_some_and(|t| t.set.is_empty());
        match before {
            _ if !empty => {}
            None => self.conflicts.push(Conflict {
                feature,
                span,
                with: None,
            }),
            Some((b, first)) if !b.is_empty() => self.conflicts.push(Conflict {
                feature,
                span,
                with: Some(first),
            }),
            Some(_) => {}
        }
    }
}

/// W401 for a test that always holds.
pub fn always_holds(span: Span, f: &Feature) -> Diagnostic {
    Diagnostic::new(
        Code::AlwaysHolds,
        format!("this test of `{}` always holds", f.name),
    )
    .primary(
        span,
        format!("every value of `{}` ({}) passes", f.name, describe::ty(f)),
    )
    .help("delete it, or tighten it to what was meant")
}

/// A diagnostic about a conflict: `code` and `message` say what it means
/// where it stands.
pub fn conflict(code: Code, message: &str, c: &Conflict, f: &Feature, help: &str) -> Diagnostic {
    let d = Diagnostic::new(code, message);
    match &c.with {
        Some(first) => d
            .primary(c.span.clone(), "and this one admit no common value")
            .secondary(first.clone(), format!("this test of `{}`", f.name)),
        None => d.primary(
            c.span.clone(),
            format!(
                "no value of `{}` ({}) passes this test",
                f.name,
                describe::ty(f)
            ),
        ),
    }
    .help(help)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    /// The first predicate of `RULE R (strength = 0.5) IF <cond> THEN ...`.
    fn predicate(cond: &str) -> Predicate {
        let src = format!("RULE R (strength = 0.5) IF {cond} THEN Action = ConsumeTarget");
        let (file, diags) = parse(&src);
        assert!(diags.is_empty(), "{diags:?}");
        let crate::ast::Item::Rule(r) = &file.items[0] else {
            panic!("a rule")
        };
        match &r.condition[0] {
            crate::ast::Conjunct::Pred(p) => p.clone(),
            crate::ast::Conjunct::Exist(_) => panic!("a predicate"),
        }
    }

    fn f(ty: FeatureType) -> Feature {
        Feature {
            name: "X".into(),
            ty,
            unit: Some("m".into()),
        }
    }

    fn int() -> Feature {
        f(FeatureType::Int { lo: 0.0, hi: 32.0 })
    }

    fn real() -> Feature {
        f(FeatureType::Real { lo: 0.0, hi: 4.0 })
    }

    fn range(p: &str, feat: &Feature) -> Interval {
        match value_set(&predicate(p), feat) {
            Ok(ValueSet::Range(i)) => i,
            other => panic!("{p}: {other:?}"),
        }
    }

    fn codes(p: &str, feat: &Feature) -> Vec<Code> {
        value_set(&predicate(p), feat)
            .expect_err(p)
            .iter()
            .map(|d| d.code)
            .collect()
    }

    #[test]
    fn int_tests_get_closed_integer_bounds() {
        assert_eq!(range("X > 0", &int()), Interval::closed(1.0, 32.0));
        assert_eq!(range("X < 5", &int()), Interval::closed(0.0, 4.0));
        assert_eq!(range("X >= 3", &int()), Interval::closed(3.0, 32.0));
        assert_eq!(range("X = 7", &int()), Interval::closed(7.0, 7.0));
        assert!(range("X < 0", &int()).is_empty());
    }

    #[test]
    fn real_tests_are_clamped_to_the_domain() {
        let below = range("X < 2.5", &real());
        assert_eq!(
            below,
            Interval {
                lo: 0.0,
                lo_closed: true,
                hi: 2.5,
                hi_closed: false
            }
        );
        assert_eq!(
            range("X > 1", &real()),
            Interval {
                lo: 1.0,
                lo_closed: false,
                hi: 4.0,
                hi_closed: true
            }
        );
        assert_eq!(range("X = [1, 2]", &real()), Interval::closed(1.0, 2.0));
        assert!(
            real()
                .ty
                .admits_all(&ValueSet::Range(range("X <= 4", &real())))
        );
        assert!(
            real()
                .ty
                .admits_all(&ValueSet::Range(range("X >= 0", &real())))
        );
        assert!(
            !real()
                .ty
                .admits_all(&ValueSet::Range(range("X > 0", &real())))
        );
    }

    #[test]
    fn enums_and_bools_become_bit_sets() {
        let e = f(FeatureType::Enum(vec!["A".into(), "B".into(), "C".into()]));
        assert_eq!(
            value_set(&predicate("X = B"), &e),
            Ok(ValueSet::Members(0b010))
        );
        assert_eq!(
            value_set(&predicate("X = {A, C}"), &e),
            Ok(ValueSet::Members(0b101))
        );
        let b = f(FeatureType::Bool);
        assert_eq!(
            value_set(&predicate("X = false"), &b),
            Ok(ValueSet::Members(0b01))
        );
        assert_eq!(
            value_set(&predicate("X = true"), &b),
            Ok(ValueSet::Members(0b10))
        );
    }

    #[test]
    fn operators_must_fit_the_type() {
        let b = f(FeatureType::Bool);
        assert_eq!(codes("X < true", &b), [Code::BadOperator]);
        assert_eq!(codes("X = 1", &b), [Code::BadValue]);
        assert_eq!(codes("X = {true}", &b), [Code::BadValue]);
        assert_eq!(codes("X = ture", &b), [Code::UnknownValue]);
        let e = f(FeatureType::Enum(vec!["Robot".into(), "Target".into()]));
        assert_eq!(codes("X >= Robot", &e), [Code::BadOperator]);
        assert_eq!(codes("X = [1, 2]", &e), [Code::BadValue]);
        assert_eq!(
            codes("X = {Robot, Tagret, Robt}", &e),
            [Code::UnknownValue, Code::UnknownValue]
        );
        assert_eq!(codes("X = Robot", &real()), [Code::BadValue]);
        assert_eq!(codes("X < [1, 2]", &real()), [Code::BadOperator]);
    }

    #[test]
    fn literals_must_fit_the_declared_range() {
        assert_eq!(codes("X < 5", &real()), [Code::OutOfRange]);
        assert_eq!(
            codes("X = [-1, 5]", &real()),
            [Code::OutOfRange, Code::OutOfRange]
        );
        assert_eq!(codes("X > 0.5", &int()), [Code::NotInteger]);
        assert_eq!(codes("X = [3, 1]", &real()), [Code::EmptyInterval]);
        let d = &value_set(&predicate("X < 5"), &real()).unwrap_err()[0];
        assert_eq!(d.labels[0].message, "declared `X : real [0, 4] m`");
        assert_eq!(d.help.as_deref(), Some("use a value between 0 and 4 m"));
    }

    #[test]
    fn the_builder_finds_conflicts_and_drops_whole_domain_tests() {
        let r = real();
        let mut b = ConjBuilder::default();
        b.add(0, &r, ValueSet::Range(range("X <= 4", &r)), 0..1);
        assert!(b.conj.tests.is_empty());
        assert_eq!(b.always.len(), 1);
        b.add(0, &r, ValueSet::Range(range("X < 1", &r)), 1..2);
        b.add(0, &r, ValueSet::Range(range("X > 2", &r)), 2..3);
        b.add(0, &r, ValueSet::Range(range("X > 3", &r)), 3..4);
        assert!(b.conj.is_unsatisfiable());
        assert_eq!(b.conflicts.len(), 1, "the conflict is reported once");
        assert_eq!(b.conflicts[0].span, 2..3);
        assert_eq!(b.conflicts[0].with, Some(1..2));
    }
}
