//! The names of a syntax tree and what each names: a rule, a sensor (tested
//! at top level or declared), a track attribute (tested inside `EXIST` or
//! declared), a value, an action, a parameter, a `USE`. Hover and
//! definition ask for the one under the cursor; highlighting takes them all.

use srm_compiler::ast::{self, Conjunct, Ident, Item, Span, TypeExpr, Value};

/// What a name names.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Rule {
        name: String,
        strength: f64,
        action: String,
    },
    /// An expectation's name, and what it asks of the rule that fires
    /// (its `THEN` part as printed).
    Expect {
        name: String,
        asks: String,
    },
    Sensor(String),
    Track(String),
    /// A value of a sensor (`in_exist` false) or track attribute.
    Value {
        feature: String,
        in_exist: bool,
        value: String,
    },
    Action(String),
    Param {
        action: String,
        param: String,
    },
    Use,
    /// A number a sensor, track attribute or parameter (`of`) is tested
    /// against or given.
    Number {
        value: f64,
        of: Box<Target>,
    },
}

impl Target {
    /// A sensor, or a track attribute if `in_exist`.
    fn feature(name: &str, in_exist: bool) -> Target {
        if in_exist {
            Target::Track(name.to_string())
        } else {
            Target::Sensor(name.to_string())
        }
    }

    /// Value `value` of that feature.
    fn value(feature: &str, in_exist: bool, value: &Ident) -> Target {
        Target::Value {
            feature: feature.to_string(),
            in_exist,
            value: value.name.clone(),
        }
    }
}

/// One name: where it is, what it names, and whether this is where it is
/// declared (a rule's or a declaration's own name).
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub span: Span,
    pub target: Target,
    pub declared: bool,
}

/// The name at byte `offset` of `file` (a cursor just after a name is on
/// it), with its span.
pub fn at(file: &ast::File, offset: usize) -> Option<(Span, Target)> {
    names(file)
        .into_iter()
        .find(|n| n.span.start <= offset && offset <= n.span.end)
        .map(|n| (n.span, n.target))
}

/// Every name of `file`, in source order.
pub fn names(file: &ast::File) -> Vec<Name> {
    let mut out = Vec::new();
    let mut name = |id: &Ident, target: Target, declared: bool| {
        out.push(Name {
            span: id.span.clone(),
            target,
            declared,
        });
    };
    for item in &file.items {
        match item {
            Item::Rule(r) => {
                let action = r.action.name.name.clone();
                let rule = Target::Rule {
                    name: r.name.name.clone(),
                    strength: r.strength.value,
                    action: action.clone(),
                };
                name(&r.name, rule, true);
                condition(&r.condition, false, &mut name);
                name(&r.action.name, Target::Action(action.clone()), false);
                for a in &r.action.args {
                    let param = Target::Param {
                        action: action.clone(),
                        param: a.name.name.clone(),
                    };
                    name(&a.name, param.clone(), false);
                    number(&a.value, &param, &mut name);
                }
            }
            Item::Expect(e) => {
                let expect = Target::Expect {
                    name: e.name.name.clone(),
                    asks: srm_compiler::print::print_asks(e),
                };
                name(&e.name, expect, true);
                condition(&e.condition, false, &mut name);
                for a in &e.actions {
                    name(a, Target::Action(a.name.clone()), false);
                }
                // A tested parameter is of the first action named (hover
                // finds another that has it when that one does not).
                let of = match e.negated {
                    true => None,
                    false => e.actions.first(),
                };
                for p in &e.params {
                    let param = Target::Param {
                        action: of.map_or(String::new(), |a| a.name.clone()),
                        param: p.feature.name.clone(),
                    };
                    name(&p.feature, param.clone(), false);
                    match &p.value {
                        Value::Number(n) => number(n, &param, &mut name),
                        Value::Interval { lo, hi, .. } => {
                            number(lo, &param, &mut name);
                            number(hi, &param, &mut name);
                        }
                        Value::Ident(_) | Value::Set { .. } => {}
                    }
                }
            }
            Item::Sensor(d) | Item::Track(d) => {
                let in_exist = matches!(item, Item::Track(_));
                let feature = &d.name.name;
                name(&d.name, Target::feature(feature, in_exist), true);
                if let TypeExpr::Enum { variants, .. } = &d.ty {
                    for v in variants {
                        name(v, Target::value(feature, in_exist, v), true);
                    }
                }
            }
            Item::Action(a) => {
                let action = a.name.name.clone();
                name(&a.name, Target::Action(action.clone()), true);
                for p in &a.params {
                    let param = p.name.name.clone();
                    name(
                        &p.name,
                        Target::Param {
                            action: action.clone(),
                            param,
                        },
                        true,
                    );
                }
                if let Some(needs) = &a.needs {
                    condition(needs, true, &mut name);
                }
            }
            // The whole `USE`, so that the cursor anywhere on it finds it.
            Item::Use(u) => {
                let whole = Ident {
                    name: String::new(),
                    span: u.span.clone(),
                };
                name(&whole, Target::Use, false);
            }
            Item::Platform(_) => {}
        }
    }
    out
}

/// A number written for `of`.
fn number(n: &ast::Number, of: &Target, name: &mut impl FnMut(&Ident, Target, bool)) {
    let at = Ident {
        name: String::new(),
        span: n.span.clone(),
    };
    let of = Box::new(of.clone());
    name(&at, Target::Number { value: n.value, of }, false);
}

/// Within a condition: sensors at top level, track attributes inside
/// `EXIST`, and the values they are tested against.
fn condition(body: &[Conjunct], in_exist: bool, name: &mut impl FnMut(&Ident, Target, bool)) {
    for c in body {
        match c {
            Conjunct::Exist(e) => condition(&e.body, true, name),
            Conjunct::Pred(p) => {
                let feature = &p.feature.name;
                let target = Target::feature(feature, in_exist);
                name(&p.feature, target.clone(), false);
                let values = match &p.value {
                    Value::Ident(id) => std::slice::from_ref(id),
                    Value::Set { items, .. } => items.as_slice(),
                    Value::Number(n) => {
                        number(n, &target, name);
                        &[]
                    }
                    Value::Interval { lo, hi, .. } => {
                        number(lo, &target, name);
                        number(hi, &target, name);
                        &[]
                    }
                };
                for v in values {
                    name(v, Target::value(feature, in_exist, v), false);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_of_name_is_found() {
        let text = "RULE Go (strength = 0.8)\n\
            IF    Stall = false AND\n\
            EXIST ( Identity = {Target, Robot} AND Range < 2 )\n\
            THEN  Action = ApproachTarget (Speed = 0.5)\n";
        let (file, _) = srm_compiler::parse(text);
        let at_word = |w: &str| at(&file, text.find(w).unwrap() + 1).map(|(s, t)| (&text[s], t));
        assert_eq!(
            at_word("Stall"),
            Some(("Stall", Target::Sensor("Stall".into())))
        );
        assert_eq!(
            at_word("Range"),
            Some(("Range", Target::Track("Range".into())))
        );
        let robot = Target::Value {
            feature: "Identity".into(),
            in_exist: true,
            value: "Robot".into(),
        };
        assert_eq!(at_word("Robot"), Some(("Robot", robot)));
        let speed = Target::Param {
            action: "ApproachTarget".into(),
            param: "Speed".into(),
        };
        assert_eq!(at_word("Speed"), Some(("Speed", speed)));
        let go = Target::Rule {
            name: "Go".into(),
            strength: 0.8,
            action: "ApproachTarget".into(),
        };
        assert_eq!(at_word("Go"), Some(("Go", go)));
        assert_eq!(at(&file, text.find("0.8").unwrap() + 1), None, "a strength");
        let two = Target::Number {
            value: 2.0,
            of: Box::new(Target::Track("Range".into())),
        };
        assert_eq!(at_word("2 )"), Some(("2", two)));
        assert_eq!(names(&file).len(), 11, "{:?}", names(&file));
    }

    #[test]
    fn declarations_are_names_too() {
        let text = "SENSOR Mode : enum { Idle, Busy }\nACTION Go (Speed : real [0, 1] m/s)\n";
        let (file, _) = srm_compiler::parse(text);
        let declared: Vec<_> = names(&file)
            .into_iter()
            .filter(|n| n.declared)
            .map(|n| &text[n.span])
            .collect();
        assert_eq!(declared, ["Mode", "Idle", "Busy", "Go", "Speed"]);
    }
}
