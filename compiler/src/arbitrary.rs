//! proptest strategies for random syntax trees that the grammar accepts (not
//! necessarily ones that type check): names that are not keywords, numbers
//! of every magnitude and sign, intervals, sets, `[NOT] EXIST` groups,
//! declarations, and rules with and without `IF`. Every span is `0..0`, as
//! after [`crate::ast::VisitSpans::clear_spans`], so a generated tree can be
//! compared with the parse of its printed text. Behind the `arbitrary`
//! feature, for the tests of any crate.

use proptest::collection::vec;
use proptest::prelude::*;

use crate::ast::*;

pub use crate::lex::KEYWORDS;

/// A name: letters, digits and `_`, sometimes close to a keyword (`RULEs`,
/// `ANDx`, `If`).
pub fn ident() -> BoxedStrategy<Ident> {
    prop_oneof![
        4 => "[A-Za-z_][A-Za-z0-9_]{0,10}",
        1 => (proptest::sample::select(KEYWORDS), "[A-Za-z0-9_]{1,2}").prop_map(|(k, s)| format!("{k}{s}")),
        1 => "(If|Then|and|Not|Exist|Strength|action|Rule)",
    ]
    .prop_filter("not a keyword", |s| !KEYWORDS.contains(&s.as_str()))
    .prop_map(|name| Ident { name, span: 0..0 })
    .boxed()
}

/// A finite number: small integers, fractions, negative ones, zero and `-0`,
/// very large and very small magnitudes, and any other finite `f64`.
pub fn number() -> BoxedStrategy<Number> {
    prop_oneof![
        (-100i32..=100).prop_map(f64::from),
        (-100_000i32..=100_000).prop_map(|n| f64::from(n) / 100.0),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        1e15f64..1e300,
        -1e-5f64..1e-5,
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
    ]
    .prop_map(|value| Number { value, span: 0..0 })
    .boxed()
}

/// A unit such as `m`, `deg/s` or `%`; it does not start with a keyword
/// (`int/%` is the type word `int` followed by a stray `/`).
pub fn unit() -> BoxedStrategy<Ident> {
    vec(prop_oneof!["[a-z]{1,3}", Just("%".to_string())], 1..3)
        .prop_filter("starts with a keyword", |atoms| {
            !KEYWORDS.contains(&atoms[0].as_str())
        })
        .prop_map(|atoms| Ident {
            name: atoms.join("/"),
            span: 0..0,
        })
        .boxed()
}

/// The right-hand side of a predicate.
pub fn value() -> BoxedStrategy<Value> {
    prop_oneof![
        number().prop_map(Value::Number),
        (number(), number()).prop_map(|(lo, hi)| Value::Interval { lo, hi, span: 0..0 }),
        ident().prop_map(Value::Ident),
        vec(ident(), 1..4).prop_map(|items| Value::Set { items, span: 0..0 }),
    ]
    .boxed()
}

/// `Name op value`.
pub fn predicate() -> BoxedStrategy<Predicate> {
    let op = proptest::sample::select(vec![Op::Eq, Op::Lt, Op::Le, Op::Gt, Op::Ge]);
    (ident(), op, value())
        .prop_map(|(feature, op, value)| Predicate {
            feature,
            op,
            op_span: 0..0,
            value,
            span: 0..0,
        })
        .boxed()
}

/// A non-empty conjunction: predicates and `[NOT] EXIST` groups, nested at
/// most `depth` groups deep.
pub fn condition(depth: u32) -> BoxedStrategy<Vec<Conjunct>> {
    let pred = predicate().prop_map(Conjunct::Pred);
    if depth == 0 {
        return vec(pred, 1..4).boxed();
    }
    let exist = (any::<bool>(), condition(depth - 1)).prop_map(|(negated, body)| {
        Conjunct::Exist(Exist {
            negated,
            body,
            span: 0..0,
        })
    });
    vec(prop_oneof![3 => pred, 1 => exist], 1..6).boxed()
}

/// A rule, with an `IF` part or without one.
pub fn rule() -> BoxedStrategy<Rule> {
    let arg = (ident(), number()).prop_map(|(name, value)| Arg {
        name,
        value,
        span: 0..0,
    });
    let call = (ident(), vec(arg, 0..4)).prop_map(|(name, args)| ActionCall {
        name,
        args,
        span: 0..0,
    });
    let condition = prop_oneof![1 => Just(Vec::new()), 4 => condition(2)];
    (ident(), number(), condition, call)
        .prop_map(|(name, strength, condition, action)| Rule {
            name,
            strength,
            condition,
            action,
            span: 0..0,
        })
        .boxed()
}

/// An expectation, with an `IF` part or without one, of one action or a
/// set of them, negated or not, or of none, and tests of parameters (one
/// at least without an action).
pub fn expect() -> BoxedStrategy<Expect> {
    let condition = prop_oneof![1 => Just(Vec::new()), 4 => condition(2)];
    let actions = prop_oneof![1 => Just(Vec::new()), 3 => vec(ident(), 1..4)];
    (
        ident(),
        condition,
        any::<bool>(),
        actions,
        vec(predicate(), 0..3),
    )
        .prop_filter("something asked", |(.., actions, params)| {
            !actions.is_empty() || !params.is_empty()
        })
        .prop_map(|(name, condition, negated, actions, params)| Expect {
            name,
            condition,
            negated: negated && !actions.is_empty(),
            actions,
            params,
            then_span: 0..0,
            span: 0..0,
        })
        .boxed()
}

/// A declared type.
pub fn type_expr() -> BoxedStrategy<TypeExpr> {
    prop_oneof![
        Just(TypeExpr::Bool { span: 0..0 }),
        (number(), number()).prop_map(|(lo, hi)| TypeExpr::Int { lo, hi, span: 0..0 }),
        (number(), number()).prop_map(|(lo, hi)| TypeExpr::Real { lo, hi, span: 0..0 }),
        vec(ident(), 1..5).prop_map(|variants| TypeExpr::Enum {
            variants,
            span: 0..0
        }),
    ]
    .boxed()
}

/// The declaration of a sensor or a track attribute.
pub fn feature_decl() -> BoxedStrategy<FeatureDecl> {
    (ident(), type_expr(), proptest::option::of(unit()))
        .prop_map(|(name, ty, unit)| FeatureDecl {
            name,
            ty,
            unit,
            span: 0..0,
        })
        .boxed()
}

/// A declaration: `PLATFORM`, `USE`, `SENSOR`, `TRACK` or `ACTION`.
pub fn declaration() -> BoxedStrategy<Item> {
    let param =
        (ident(), type_expr(), proptest::option::of(unit())).prop_map(|(name, ty, unit)| {
            ParamDecl {
                name,
                ty,
                unit,
                span: 0..0,
            }
        });
    let action = (
        ident(),
        vec(param, 0..3),
        proptest::option::of(condition(1)),
    )
        .prop_map(|(name, params, needs)| ActionDecl {
            name,
            params,
            needs,
            span: 0..0,
        });
    let target = prop_oneof![
        ident().prop_map(UseTarget::Builtin),
        "[a-z0-9_ ./-]{0,12}".prop_map(|path| UseTarget::Path { path, span: 0..0 }),
    ];
    prop_oneof![
        ident().prop_map(Item::Platform),
        target.prop_map(|target| Item::Use(UseDecl { target, span: 0..0 })),
        feature_decl().prop_map(Item::Sensor),
        feature_decl().prop_map(Item::Track),
        action.prop_map(Item::Action),
    ]
    .boxed()
}

/// A whole file of declarations, rules and expectations in any order.
pub fn file() -> BoxedStrategy<File> {
    vec(
        prop_oneof![
            2 => declaration(),
            4 => rule().prop_map(Item::Rule),
            1 => expect().prop_map(Item::Expect),
        ],
        0..8,
    )
    .prop_map(|items| File { items })
    .boxed()
}
