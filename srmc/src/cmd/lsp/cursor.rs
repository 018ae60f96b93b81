//! What name is under the cursor, found in the syntax tree: a rule, a
//! sensor (tested at top level or declared), a track attribute (tested
//! inside `EXIST` or declared), a value, an action, a parameter, a `USE`.

use srm_compiler::ast::{self, Conjunct, Ident, Item, Span, Value};

/// A name, and what it names.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Rule(ast::Rule),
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
}

/// The name at byte `offset` of `file` (a cursor just after a name is on
/// it), with its span.
pub fn at(file: &ast::File, offset: usize) -> Option<(Span, Target)> {
    let on = |id: &Ident| id.span.start <= offset && offset <= id.span.end;
    let named = |id: &Ident, t: Target| on(id).then(|| (id.span.clone(), t));
    file.items.iter().find_map(|item| match item {
        Item::Rule(r) => named(&r.name, Target::Rule(r.clone()))
            .or_else(|| in_condition(&r.condition, false, &on))
            .or_else(|| named(&r.action.name, Target::Action(r.action.name.name.clone())))
            .or_else(|| {
                r.action.args.iter().find_map(|a| {
                    let action = r.action.name.name.clone();
                    named(
                        &a.name,
                        Target::Param {
                            action,
                            param: a.name.name.clone(),
                        },
                    )
                })
            }),
        Item::Sensor(d) => named(&d.name, Target::Sensor(d.name.name.clone())),
        Item::Track(d) => named(&d.name, Target::Track(d.name.name.clone())),
        Item::Action(a) => named(&a.name, Target::Action(a.name.name.clone())).or_else(|| {
            a.params.iter().find_map(|p| {
                let action = a.name.name.clone();
                named(
                    &p.name,
                    Target::Param {
                        action,
                        param: p.name.name.clone(),
                    },
                )
            })
        }),
        Item::Use(u) => {
            (u.span.start <= offset && offset <= u.span.end).then(|| (u.span.clone(), Target::Use))
        }
        Item::Platform(_) => None,
    })
}

/// Within a condition: sensors at top level, track attributes inside
/// `EXIST`, and the values they are tested against.
fn in_condition(
    body: &[Conjunct],
    in_exist: bool,
    on: &impl Fn(&Ident) -> bool,
) -> Option<(Span, Target)> {
    body.iter().find_map(|c| match c {
        Conjunct::Exist(e) => in_condition(&e.body, true, on),
        Conjunct::Pred(p) => {
            let feature = p.feature.name.clone();
            if on(&p.feature) {
                let t = if in_exist {
                    Target::Track(feature)
                } else {
                    Target::Sensor(feature)
                };
                return Some((p.feature.span.clone(), t));
            }
            let value = match &p.value {
                Value::Ident(id) => Some(id),
                Value::Set { items, .. } => items.iter().find(|id| on(id)),
                Value::Number(_) | Value::Interval { .. } => None,
            }
            .filter(|id| on(id))?;
            let t = Target::Value {
                feature,
                in_exist,
                value: value.name.clone(),
            };
            Some((value.span.clone(), t))
        }
    })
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
        assert!(matches!(at_word("Go"), Some(("Go", Target::Rule(_)))));
        assert_eq!(at(&file, text.find("0.8").unwrap() + 1), None);
    }
}
