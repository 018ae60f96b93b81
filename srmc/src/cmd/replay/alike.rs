//! Whether rules decide as a robot recorded it did, and how the decisions
//! read in a report.

use std::fmt::Write as _;

use srm_compiler::vocab::Vocabulary;
use srm_runtime::{Decision, Percept, Program, Scratch};

use crate::recording::{Fired, Logged};

/// Rules judged against recorded decisions.
pub struct Judge<'p> {
    pub program: &'p Program,
    pub vocab: &'p Vocabulary,
}

impl Judge<'_> {
    /// Whether the rules could have decided `logged` on `percept`, where
    /// they decided `decision` with the active set `scratch` holds: some
    /// rule as strong as the one fired does the same.
    pub fn could_decide(
        &self,
        scratch: &Scratch,
        decision: Option<&Decision>,
        logged: &Logged,
        percept: &Percept,
    ) -> bool {
        let (Some(d), Logged::Fired(f)) = (decision, logged) else {
            return decision.is_none() && *logged == Logged::Nothing;
        };
        let strengths = self.program.strengths();
        let s = strengths[d.rule];
        scratch
            .active_rules()
            .filter(|&r| strengths[r].total_cmp(&s).is_eq())
            .any(|r| self.does(r, f, percept))
    }

    /// Whether rule `r` does what `f` did on `percept`.
    fn does(&self, r: usize, f: &Fired, percept: &Percept) -> bool {
        let steers = self.vocab.actions[f.action].needs.is_some();
        self.program.action(r) == f.action
            && self.program.params(r) == f.params.as_slice()
            && (!steers || srm_runtime::witness(self.program, r, percept) == f.track)
    }

    /// Whether `decision` has the action and parameters `logged` has (so
    /// that the two can differ only in the track steered by).
    pub fn same_call(&self, logged: &Logged, decision: Option<&Decision>) -> bool {
        match (logged, decision) {
            (Logged::Fired(f), Some(d)) => {
                f.action == d.action && f.params.as_slice() == self.program.params(d.rule)
            }
            _ => false,
        }
    }

    /// "GoToTarget: ApproachTarget (Speed = 0.5)", "nothing"; with
    /// `track`, the track steered by too ("... to track 0").
    pub fn logged_text(&self, logged: &Logged, track: bool) -> String {
        match logged {
            Logged::Nothing => "nothing".to_string(),
            Logged::Fired(f) => {
                let t = f.track.filter(|_| track);
                format!("{}: {}", f.rule, self.call(f.action, &f.params, t))
            }
        }
    }

    /// What the rules decided, as [`Judge::logged_text`] gives it.
    pub fn decision_text(&self, decision: Option<&Decision>, track: bool) -> String {
        match decision {
            None => "nothing".to_string(),
            Some(d) => {
                let t = d.witness.filter(|_| track);
                let call = self.call(d.action, self.program.params(d.rule), t);
                format!("{}: {call}", self.program.rule_name(d.rule))
            }
        }
    }

    /// An action with its parameters, and the track it steers by if it
    /// needs one.
    fn call(&self, action: usize, params: &[f64], track: Option<usize>) -> String {
        let a = &self.vocab.actions[action];
        let mut out = a.name.clone();
        if !a.params.is_empty() {
            let given: Vec<String> = a
                .params
                .iter()
                .zip(params)
                .map(|(p, v)| format!("{} = {v}", p.name))
                .collect();
            let _ = write!(out, " ({})", given.join(", "));
        }
        if let (Some(_), Some(t)) = (&a.needs, track) {
            let _ = write!(out, " to track {t}");
        }
        out
    }
}
