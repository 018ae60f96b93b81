//! One syntax-tree rule to a [`CheckedRule`]: names resolved, types checked,
//! the condition in normal form, the action's parameters and witness; and
//! one expectation to a [`CheckedExpect`] the same way.

use crate::ast::{self, ActionCall, Conjunct, Ident, Predicate};
use crate::codes::Code;
use crate::cond::{CheckedExpect, CheckedRule, Condition, Group, ParamAsk, ValueSet};
use crate::diag::Diagnostic;
use crate::vocab::Feature;

use super::typing::{self, ConjBuilder};
use super::vocab::{of, unknown_track};
use super::{Scope, describe, suggest};

/// The rule in normal form if it has no error, and all its diagnostics
/// (errors and the warnings about its own condition).
pub(super) fn check(rule: &ast::Rule, scope: &Scope) -> (Option<CheckedRule>, Vec<Diagnostic>) {
    let mut c = Checker {
        scope,
        subject: "rule",
        diags: Vec::new(),
        failed: false,
    };
    let strength = rule.strength.value;
    if !(0.0..=1.0).contains(&strength) {
        c.error(
            Diagnostic::new(
                Code::BadStrength,
                format!("strength `{}` is outside [0, 1]", describe::num(strength)),
            )
            .primary(rule.strength.span.clone(), "not between 0 and 1")
            .help("write a strength between 0 and 1"),
        );
    }
    let condition = c.condition(&rule.condition);
    let action = c.action(&rule.action, &condition);
    let rule = match action {
        Some((action, params, witness)) if !c.failed => Some(CheckedRule {
            name: rule.name.name.clone(),
            strength,
            condition,
            action,
            params,
            witness,
            name_span: rule.name.span.clone(),
        }),
        _ => None,
    };
    (rule, c.diags)
}

/// The expectation in normal form if it has no error, and all its
/// diagnostics.
pub(super) fn check_expect(
    e: &ast::Expect,
    scope: &Scope,
) -> (Option<CheckedExpect>, Vec<Diagnostic>) {
    let mut c = Checker {
        scope,
        subject: "expectation",
        diags: Vec::new(),
        failed: false,
    };
    let condition = c.condition(&e.condition);
    let mut actions = Vec::new();
    for name in &e.actions {
        if let Some(id) = c.action_id(name)
            && !actions.contains(&id)
        {
            actions.push(id);
        }
    }
    // Parameters are of the actions that may fire: those named, or all.
    let firing: Vec<usize> = match actions.is_empty() || e.negated {
        true => (0..scope.vocab.actions.len()).collect(),
        false => actions.clone(),
    };
    let mut params = Vec::new();
    for p in &e.params {
        params.extend(c.param_asks(p, &firing));
    }
    let expect = (!c.failed).then(|| CheckedExpect {
        name: e.name.name.clone(),
        condition,
        negated: e.negated,
        actions,
        params,
        name_span: e.name.span.clone(),
        then_span: e.then_span.clone(),
    });
    (expect, c.diags)
}

/// Where a predicate stands: at the top level (own sensors) or in a group.
#[derive(Clone, Copy, PartialEq)]
enum Place {
    Own,
    Track,
}

struct Checker<'a> {
    scope: &'a Scope<'a>,
    /// What is checked, as diagnostics name it: "rule" or "expectation".
    subject: &'static str,
    diags: Vec<Diagnostic>,
    /// An error was found (or a broken declaration met): no checked rule.
    failed: bool,
}

impl Checker<'_> {
    fn error(&mut self, d: Diagnostic) {
        self.failed = true;
        self.diags.push(d);
    }

    /// The help of a condition that never holds: what that means for the
    /// subject, and `fix`.
    fn never_help(&self, fix: &str) -> String {
        match self.subject {
            "rule" => format!("the rule never fires: {fix}, or delete the rule"),
            s => format!("the {s} asks nothing: {fix}, or delete the {s}"),
        }
    }

    fn features(&self, place: Place) -> &[Feature] {
        match place {
            Place::Own => &self.scope.vocab.sensors,
            Place::Track => &self.scope.vocab.tracks,
        }
    }

    fn condition(&mut self, conjuncts: &[Conjunct]) -> Condition {
        let mut own = ConjBuilder::default();
        let mut groups = Vec::new();
        for c in conjuncts {
            match c {
                Conjunct::Pred(p) => {
                    if let Some((id, set)) = self.predicate(p, Place::Own) {
                        own.add(id, &self.scope.vocab.sensors[id], set, p.span.clone());
                    }
                }
                Conjunct::Exist(e) => {
                    if let Some(g) = self.group(e) {
                        groups.push(g);
                    }
                }
            }
        }
        self.warn_always(&own, Place::Own);
        for conflict in &own.conflicts {
            let f = &self.scope.vocab.sensors[conflict.feature];
            self.diags.push(typing::conflict(
                Code::NeverHolds,
                "this condition can never hold",
                conflict,
                f,
                &self.never_help("fix the bounds"),
            ));
        }
        let condition = Condition {
            own: own.conj,
            groups,
        };
        if !self.failed {
            self.exist_against_not_exist(&condition);
        }
        condition
    }

    /// An `EXIST` group in normal form; `None` when it has errors, or when it
    /// is a `NOT EXIST` that always holds (it is then dropped).
    fn group(&mut self, e: &ast::Exist) -> Option<Group> {
        let mut conj = ConjBuilder::default();
        for c in &e.body {
            match c {
                Conjunct::Pred(p) => {
                    if let Some((id, set)) = self.predicate(p, Place::Track) {
                        conj.add(id, &self.scope.vocab.tracks[id], set, p.span.clone());
                    }
                }
                Conjunct::Exist(inner) => self.error(
                    Diagnostic::new(Code::NestedExist, "EXIST inside EXIST")
                        .primary(inner.span.clone(), "this EXIST is inside another")
                        .help("write the groups side by side: `EXIST (Identity = Robot) AND EXIST (Identity = Target)`"),
                ),
            }
        }
        self.warn_always(&conj, Place::Track);
        for conflict in &conj.conflicts {
            let f = &self.scope.vocab.tracks[conflict.feature];
            self.diags.push(if e.negated {
                typing::conflict(
                    Code::AlwaysHolds,
                    "this NOT EXIST always holds: no track can meet its condition",
                    conflict,
                    f,
                    "fix the bounds, or delete the NOT EXIST",
                )
            } else {
                typing::conflict(
                    Code::NeverHolds,
                    "this condition can never hold: no track can meet it",
                    conflict,
                    f,
                    &self.never_help("fix the bounds"),
                )
            });
        }
        if e.negated && !conj.conflicts.is_empty() {
            return None;
        }
        Some(Group {
            negated: e.negated,
            conj: conj.conj,
            span: e.span.clone(),
        })
    }

    fn warn_always(&mut self, conj: &ConjBuilder, place: Place) {
        for (span, id) in &conj.always {
            let d = typing::always_holds(span.clone(), &self.features(place)[*id]);
            self.diags.push(d);
        }
    }

    /// W402 for `EXIST (g) AND NOT EXIST (h)` where every track meeting `g`
    /// meets `h`.
    fn exist_against_not_exist(&mut self, c: &Condition) {
        let satisfiable = |g: &&Group| !g.conj.is_unsatisfiable();
        for h in c.groups.iter().filter(|g| g.negated).filter(satisfiable) {
            let clash = c
                .groups
                .iter()
                .filter(|g| !g.negated)
                .filter(satisfiable)
                .find(|g| g.conj.implies(&h.conj));
            if let Some(g) = clash {
                self.diags.push(
                    Diagnostic::new(Code::NeverHolds, "this condition can never hold")
                        .primary(
                            h.span.clone(),
                            "no track may meet this, yet any track meeting the EXIST does",
                        )
                        .secondary(g.span.clone(), "some track must meet this")
                        .help(self.never_help("narrow the NOT EXIST")),
                );
            }
        }
    }

    /// The feature id and normalized value set of a predicate, or `None`
    /// after reporting its errors.
    fn predicate(&mut self, p: &Predicate, place: Place) -> Option<(usize, ValueSet)> {
        let scope = self.scope;
        let (v, broken) = (scope.vocab, scope.broken);
        let name = &p.feature.name;
        let (is_sensor, is_track) = (
            v.sensor(name).is_some() || broken.sensors.contains(name),
            v.track(name).is_some() || broken.tracks.contains(name),
        );
        let found = match place {
            Place::Own => v.sensor(name),
            Place::Track => v.track(name),
        };
        if let Some(id) = found {
            return match typing::value_set(p, &self.features(place)[id]) {
                Ok(set) => Some((id, set)),
                Err(ds) => {
                    ds.into_iter().for_each(|d| self.error(d));
                    None
                }
            };
        }
        let d = match place {
            Place::Own if broken.sensors.contains(name) => None,
            Place::Track if broken.tracks.contains(name) => None,
            Place::Own if is_track => Some(
                Diagnostic::new(
                    Code::WrongPlace,
                    format!("`{name}` is a track attribute, tested outside EXIST"),
                )
                .primary(p.feature.span.clone(), "the attribute of which track?")
                .help("move this test into an `EXIST ( ... )` group"),
            ),
            Place::Track if is_sensor => Some(
                Diagnostic::new(
                    Code::WrongPlace,
                    format!("`{name}` is one of the robot's own sensors, tested inside EXIST"),
                )
                .primary(
                    p.feature.span.clone(),
                    "EXIST tests the attributes of a track",
                )
                .help(
                    "move this test out of the `EXIST ( ... )`, to the top level of the condition",
                ),
            ),
            Place::Own => {
                let names: Vec<&str> = v.sensors.iter().map(|f| f.name.as_str()).collect();
                let d = Diagnostic::new(Code::UnknownFeature, format!("unknown sensor `{name}`"))
                    .primary(p.feature.span.clone(), format!("not a sensor{}", of(v)));
                Some(suggest::unknown(d, &p.feature, &names, "sensors"))
            }
            Place::Track => Some(unknown_track(&p.feature, v)),
        };
        match d {
            Some(d) => self.error(d),
            None => self.failed = true,
        }
        None
    }

    /// The test `p` of a parameter, for each of the actions `firing` that
    /// has it; none after reporting errors (no such action, or a value that
    /// does not fit).
    fn param_asks(&mut self, p: &Predicate, firing: &[usize]) -> Vec<ParamAsk> {
        let v = self.scope.vocab;
        let name = &p.feature.name;
        let having: Vec<(usize, usize)> = (firing.iter())
            .filter_map(|&a| {
                let i = v.actions[a].params.iter().position(|q| q.name == *name)?;
                Some((a, i))
            })
            .collect();
        if having.is_empty() {
            let mut names: Vec<&str> = (firing.iter())
                .flat_map(|&a| v.actions[a].params.iter().map(|q| q.name.as_str()))
                .collect();
            names.sort_unstable();
            names.dedup();
            let d = Diagnostic::new(
                Code::UnknownParam,
                format!("no action the rule may fire has a parameter `{name}`"),
            )
            .primary(p.feature.span.clone(), "not a parameter of those actions");
            self.error(match names.is_empty() {
                true => d.help("the actions it allows take no parameters: delete this test"),
                false => suggest::unknown(d, &p.feature, &names, "parameters"),
            });
            return Vec::new();
        }
        let mut asks = Vec::new();
        for (action, param) in having {
            let f = &v.actions[action].params[param];
            match typing::value_set(p, f) {
                Ok(set) => asks.push(ParamAsk {
                    action,
                    param,
                    set: f.ty.normalize(set),
                }),
                Err(ds) => {
                    ds.into_iter().for_each(|d| self.error(d));
                    return Vec::new();
                }
            }
        }
        asks
    }

    /// The id of the action `name`, or `None` after reporting an unknown one.
    fn action_id(&mut self, name: &Ident) -> Option<usize> {
        let v = self.scope.vocab;
        if let Some(id) = v.action(&name.name) {
            return Some(id);
        }
        if self.scope.broken.actions.contains(&name.name) {
            self.failed = true;
            return None;
        }
        let names: Vec<&str> = v.actions.iter().map(|a| a.name.as_str()).collect();
        let d = Diagnostic::new(
            Code::UnknownAction,
            format!("unknown action `{}`", name.name),
        )
        .primary(name.span.clone(), format!("not an action{}", of(v)));
        self.error(suggest::unknown(d, name, &names, "actions"));
        None
    }

    /// The action's id, its parameter values in declaration order and the
    /// witness group, or `None` after errors.
    fn action(
        &mut self,
        call: &ActionCall,
        condition: &Condition,
    ) -> Option<(usize, Vec<f64>, Option<usize>)> {
        let v = self.scope.vocab;
        let name = &call.name.name;
        let id = self.action_id(&call.name)?;
        let decl = &v.actions[id];
        let mut given: Vec<Option<(f64, ast::Span)>> = vec![None; decl.params.len()];
        // Parameters an unknown argument is probably a misspelling of: not
        // reported missing as well.
        let mut misspelt = Vec::new();
        for arg in &call.args {
            let Some(i) = decl.params.iter().position(|p| p.name == arg.name.name) else {
                let names: Vec<&str> = decl.params.iter().map(|p| p.name.as_str()).collect();
                let d = Diagnostic::new(
                    Code::UnknownParam,
                    format!("`{name}` has no parameter `{}`", arg.name.name),
                )
                .primary(arg.name.span.clone(), "unknown parameter");
                let close = suggest::closest(&arg.name.name, names.iter().copied());
                let d = match close {
                    Some(c) => d.fix(arg.name.span.clone(), c),
                    None => d,
                };
                let help = match close {
                    Some(c) => {
                        misspelt.push(c);
                        format!("did you mean `{c}`?")
                    }
                    None if names.is_empty() => {
                        format!("`{name}` takes no parameters: delete this one")
                    }
                    None => format!(
                        "the parameters of `{name}` are {}",
                        names
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                };
                self.error(d.help(help));
                continue;
            };
            if let Some((_, first)) = &given[i] {
                let d = Diagnostic::new(
                    Code::RepeatedParam,
                    format!("parameter `{}` is given twice", arg.name.name),
                )
                .primary(arg.name.span.clone(), "given again here")
                .secondary(first.clone(), "first given here")
                .help("delete one of the two");
                self.error(d);
                continue;
            }
            let p = &decl.params[i];
            if let Some(d) = typing::literal(&arg.value, p, &format!("parameter `{}`", p.name)) {
                self.error(d);
            }
            given[i] = Some((arg.value.value, arg.name.span.clone()));
        }
        let mut params = Vec::with_capacity(given.len());
        for (p, g) in decl.params.iter().zip(&given) {
            match g {
                Some((value, _)) => params.push(*value),
                None if misspelt.contains(&p.name.as_str()) => {}
                None => self.error(
                    Diagnostic::new(
                        Code::MissingParam,
                        format!("`{name}` needs parameter `{}`", p.name),
                    )
                    .primary(call.span.clone(), format!("`{}` is missing", p.name))
                    .help(format!(
                        "add `{} = x`, with x {}",
                        p.name,
                        describe::range(p)
                    )),
                ),
            }
        }
        let positive = || {
            condition
                .groups
                .iter()
                .enumerate()
                .filter(|(_, g)| !g.negated)
        };
        let witness = match &decl.needs {
            None => positive().map(|(i, _)| i).next(),
            // A condition with errors is incomplete: judging it would cascade.
            Some(_) if self.failed => None,
            Some(needs) => {
                match positive().find(|(_, g)| g.conj.implies(needs)) {
                    Some((i, _)) => Some(i),
                    None => {
                        let what = describe::conj(needs, &v.tracks);
                        let d = Diagnostic::new(
                            Code::NeedsUnmet,
                            format!("`{name}` needs an EXIST group of {what}"),
                        )
                        .primary(
                            call.name.span.clone(),
                            format!("this action steers to a track with {what}"),
                        );
                        let d = match positive().next() {
                            Some((_, g)) => d.secondary(
                                g.span.clone(),
                                format!("this group does not ensure {what}"),
                            ),
                            None => d,
                        };
                        self.error(d.help(format!("add `EXIST ({what})` to the condition, or add `{what}` to an EXIST group")));
                        None
                    }
                }
            }
        };
        Some((id, params, witness))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{check_rule, standard_vocabulary};
    use crate::ast::Item;
    use crate::codes::Code;
    use crate::cond::{Interval, ValueSet};
    use crate::parse;

    fn rule(src: &str) -> crate::ast::Rule {
        let (file, diags) = parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        match file.items.into_iter().next() {
            Some(Item::Rule(r)) => r,
            _ => panic!("a rule"),
        }
    }

    /// The codes of all diagnostics (errors and warnings) of one rule.
    fn codes(src: &str) -> Vec<Code> {
        let vocab = standard_vocabulary();
        let scope = super::Scope {
            vocab: &vocab,
            broken: &Default::default(),
        };
        let mut codes: Vec<Code> = super::check(&rule(src), &scope)
            .1
            .iter()
            .map(|d| d.code)
            .collect();
        codes.sort_by_key(|c| c.as_str());
        codes
    }

    fn with(cond: &str, action: &str) -> String {
        format!("RULE R (strength = 0.5) IF {cond} THEN Action = {action}")
    }

    const CONSUME: &str = "ConsumeTarget";

    #[test]
    fn the_papers_rule_checks_into_normal_form() {
        let src = include_str!("../../../examples/paper_rule.srm");
        let vocab = standard_vocabulary();
        let r = check_rule(&rule(src), &vocab).expect("the paper's rule checks");
        assert_eq!(r.name, "AvdFrontRobot");
        assert_eq!(r.strength, 0.85);
        assert_eq!(r.action, vocab.action("TurnLeft").unwrap());
        assert_eq!(r.params, [0.0, 30.0]);
        let stall = r
            .condition
            .own
            .test(vocab.sensor("Stall").unwrap())
            .unwrap();
        assert_eq!(stall.set, ValueSet::Members(0b01));
        let tracks = r
            .condition
            .own
            .test(vocab.sensor("No_of_tracks").unwrap())
            .unwrap();
        assert_eq!(tracks.set, ValueSet::Range(Interval::closed(1.0, 32.0)));
        assert_eq!(r.condition.groups.len(), 1);
        let g = &r.condition.groups[0].conj;
        let range = g.test(vocab.track("Range").unwrap()).unwrap();
        assert_eq!(
            range.set,
            ValueSet::Range(Interval {
                lo: 0.0,
                lo_closed: true,
                hi: 2.5,
                hi_closed: false
            })
        );
        assert_eq!(
            g.test(vocab.track("Bearing").unwrap()).unwrap().set,
            ValueSet::Range(Interval::closed(-15.0, 15.0))
        );
        assert_eq!(
            g.test(vocab.track("Identity").unwrap()).unwrap().set,
            ValueSet::Members(0b0001)
        );
        assert_eq!(r.witness, Some(0));
        assert_eq!(&src[r.name_span.clone()], "AvdFrontRobot");
    }

    #[test]
    fn names_resolve_with_their_place() {
        assert_eq!(
            codes(&with("Stal = false", CONSUME)),
            [Code::UnknownFeature]
        );
        assert_eq!(
            codes(&with("EXIST (Rnage < 1)", CONSUME)),
            [Code::UnknownFeature]
        );
        assert_eq!(codes(&with("Range < 1", CONSUME)), [Code::WrongPlace]);
        assert_eq!(
            codes(&with("EXIST (Stall = false)", CONSUME)),
            [Code::WrongPlace]
        );
        assert_eq!(
            codes(&with("EXIST (EXIST (Range < 1))", CONSUME)),
            [Code::NestedExist]
        );
        assert_eq!(
            codes(&with("Stall = false", "Consume")),
            [Code::UnknownAction]
        );
    }

    #[test]
    fn unknown_names_suggest_the_closest_valid_one() {
        let vocab = standard_vocabulary();
        let errs = check_rule(
            &rule(&with(
                "Stal = false AND EXIST (Bering < 3)",
                "TurnLft (Speed = 0, Turn_rate = 3)",
            )),
            &vocab,
        )
        .unwrap_err();
        let helps: Vec<&str> = errs.iter().filter_map(|d| d.help.as_deref()).collect();
        assert_eq!(
            helps,
            [
                "did you mean `Stall`?",
                "did you mean `Bearing`?",
                "did you mean `TurnLeft`?"
            ]
        );
    }

    #[test]
    fn one_error_per_mistake() {
        // Three independent mistakes, three errors; the unknown action hides no others
        // and causes none.
        let src = with("Stall < true AND EXIST (Range < 9)", "Jump (High = 1)");
        assert_eq!(
            codes(&src),
            [Code::UnknownAction, Code::BadOperator, Code::OutOfRange]
        );
    }

    #[test]
    fn strength_lies_in_the_unit_interval() {
        assert_eq!(
            codes("RULE R (strength = 1.5) THEN Action = ConsumeTarget"),
            [Code::BadStrength]
        );
        assert_eq!(
            codes("RULE R (strength = 1) THEN Action = ConsumeTarget"),
            []
        );
        assert_eq!(
            codes("RULE R (strength = 0) THEN Action = ConsumeTarget"),
            []
        );
    }

    #[test]
    fn parameters_are_given_once_each_and_in_range() {
        let turn = |args: &str| codes(&with("Stall = true", &format!("TurnLeft ({args})")));
        assert_eq!(turn("Speed = 0, Turn_rate = 30"), []);
        assert_eq!(turn("Speed = 0"), [Code::MissingParam]);
        assert_eq!(turn(""), [Code::MissingParam, Code::MissingParam]);
        assert_eq!(
            turn("Speed = 0, Turn_rate = 30, Sped = 1"),
            [Code::UnknownParam]
        );
        assert_eq!(
            turn("Speed = 0, Speed = 0, Turn_rate = 30"),
            [Code::RepeatedParam]
        );
        assert_eq!(
            turn("Speed = 0, Trun_rate = 30"),
            [Code::UnknownParam],
            "not missing as well"
        );
        assert_eq!(turn("Speed = 0.8, Turn_rate = 30"), [Code::OutOfRange]);
        assert_eq!(
            codes(&with("Stall = true", "ConsumeTarget (Speed = 1)")),
            [Code::UnknownParam]
        );
    }

    #[test]
    fn params_come_in_declaration_order() {
        let vocab = standard_vocabulary();
        let r = check_rule(
            &rule(&with(
                "Stall = true",
                "TurnLeft (Turn_rate = 10, Speed = 0.5)",
            )),
            &vocab,
        )
        .unwrap();
        assert_eq!(r.params, [0.5, 10.0]);
    }

    #[test]
    fn approach_needs_a_group_of_its_kind() {
        let approach = "ApproachTarget (Speed = 0.5)";
        assert_eq!(codes(&with("Stall = false", approach)), [Code::NeedsUnmet]);
        assert_eq!(
            codes(&with("EXIST (Identity = Robot)", approach)),
            [Code::NeedsUnmet]
        );
        assert_eq!(
            codes(&with("EXIST (Identity = {Robot, Target})", approach)),
            [Code::NeedsUnmet]
        );
        assert_eq!(
            codes(&with("NOT EXIST (Identity = Target)", approach)),
            [Code::NeedsUnmet]
        );
        let vocab = standard_vocabulary();
        let r = check_rule(
            &rule(&with(
                "EXIST (Identity = Robot) AND EXIST (Identity = Target AND Range < 2)",
                approach,
            )),
            &vocab,
        )
        .unwrap();
        assert_eq!(r.witness, Some(1), "the first group implying the NEEDS");
        let errs = check_rule(&rule(&with("Stall = false", approach)), &vocab).unwrap_err();
        assert_eq!(
            errs[0].message,
            "`ApproachTarget` needs an EXIST group of Identity = Target"
        );
    }

    #[test]
    fn without_needs_the_witness_is_the_first_positive_group() {
        let vocab = standard_vocabulary();
        let w = |cond: &str| {
            check_rule(&rule(&with(cond, CONSUME)), &vocab)
                .unwrap()
                .witness
        };
        assert_eq!(
            w("NOT EXIST (Range < 1) AND EXIST (Identity = Robot)"),
            Some(1)
        );
        assert_eq!(w("NOT EXIST (Range < 1)"), None);
        assert_eq!(w("Stall = true"), None);
    }

    #[test]
    fn tests_that_always_hold_are_warned_about_and_dropped() {
        assert_eq!(
            codes(&with("No_of_tracks >= 0 AND EXIST (Range <= 4)", CONSUME)),
            [Code::AlwaysHolds, Code::AlwaysHolds]
        );
        let vocab = standard_vocabulary();
        let r = check_rule(
            &rule(&with(
                "No_of_tracks >= 0 AND EXIST (Range <= 4 AND Identity = Robot)",
                CONSUME,
            )),
            &vocab,
        )
        .unwrap();
        assert!(r.condition.own.tests.is_empty());
        assert_eq!(r.condition.groups[0].conj.tests.len(), 1);
    }

    #[test]
    fn conditions_that_never_hold_are_warned_about() {
        assert_eq!(
            codes(&with("EXIST (Range < 1 AND Range > 2)", CONSUME)),
            [Code::NeverHolds]
        );
        assert_eq!(
            codes(&with("No_of_tracks < 0", CONSUME)),
            [Code::NeverHolds]
        );
        assert_eq!(
            codes(&with("No_of_tracks > 3 AND No_of_tracks < 4", CONSUME)),
            [Code::NeverHolds]
        );
        assert_eq!(
            codes(&with(
                "EXIST (Range < 1) AND NOT EXIST (Range < 2)",
                CONSUME
            )),
            [Code::NeverHolds]
        );
        assert_eq!(
            codes(&with(
                "EXIST (Range < 2) AND NOT EXIST (Range < 1)",
                CONSUME
            )),
            []
        );
        let vocab = standard_vocabulary();
        let r = check_rule(
            &rule(&with("EXIST (Range < 1 AND Range > 2)", CONSUME)),
            &vocab,
        )
        .unwrap();
        assert!(r.condition.never_holds());
    }

    #[test]
    fn an_impossible_not_exist_always_holds_and_is_dropped() {
        assert_eq!(
            codes(&with("NOT EXIST (Range < 1 AND Range > 2)", CONSUME)),
            [Code::AlwaysHolds]
        );
        let vocab = standard_vocabulary();
        let r = check_rule(
            &rule(&with("NOT EXIST (Range < 1 AND Range > 2)", CONSUME)),
            &vocab,
        )
        .unwrap();
        assert!(r.condition.groups.is_empty());
    }
}
