//! `srmc diff --expect SPEC.srm`: whether each expectation of SPEC holds
//! for the old and the new rules, side by side (a pruning or a new run
//! that loses a requirement shows here).

use std::fmt::Write as _;

use serde_json::{Value, json};
use srm_compiler::check::Checked;
use srm_compiler::cond::CheckedExpect;
use srm_compiler::verify::{self, Verdict};

use super::Side;

/// The spec's name, its expectations, and their verdicts on each side.
pub struct Expected {
    pub spec: String,
    pub expects: Vec<CheckedExpect>,
    pub old: Vec<Verdict>,
    pub new: Vec<Verdict>,
}

impl Expected {
    /// The verdicts of `spec`'s expectations (of the sides' vocabulary) on
    /// both sides.
    pub fn of(spec: String, checked: Checked, old: &Side, new: &Side) -> Expected {
        let verdicts = |side: &Side| {
            let c = &side.checked;
            verify::verify_all(&c.rules, &checked.expects, &c.vocab, verify::DEFAULT_BUDGET)
        };
        Expected {
            old: verdicts(old),
            new: verdicts(new),
            expects: checked.expects,
            spec,
        }
    }

    /// The text: a line per expectation, what each side makes of it.
    pub fn text(&self, old: &Side, new: &Side) -> String {
        let mut out = format!("\nexpectations of `{}`:\n", self.spec);
        let width = self.expects.iter().map(|e| e.name.len()).max().unwrap_or(0);
        for (k, e) in self.expects.iter().enumerate() {
            let (o, n) = (word(&self.old[k], old), word(&self.new[k], new));
            let change = match (self.old[k] == Verdict::Holds, self.new[k] == Verdict::Holds) {
                (true, false) => "  (lost)",
                (false, true) => "  (gained)",
                _ => "",
            };
            let _ = writeln!(out, "  {:width$}  old: {o}; new: {n}{change}", e.name);
        }
        out
    }

    /// The JSON: `[{"name", "old", "new"}]`, each side `"holds"`,
    /// `"fails"` or `"undecided"`.
    pub fn json(&self) -> Value {
        let name = |v: &Verdict| match v {
            Verdict::Holds => "holds",
            Verdict::Fails(_) => "fails",
            Verdict::Undecided => "undecided",
        };
        let each: Vec<Value> = (self.expects.iter().enumerate())
            .map(|(k, e)| json!({"name": e.name, "old": name(&self.old[k]), "new": name(&self.new[k])}))
            .collect();
        json!({"file": self.spec, "each": each})
    }
}

/// A verdict in words, naming the rule of `side` that breaks it.
fn word(v: &Verdict, side: &Side) -> String {
    match v {
        Verdict::Holds => "holds".to_string(),
        Verdict::Undecided => "not proved".to_string(),
        Verdict::Fails(cx) => match cx.rule {
            Some(r) => format!("fails, `{}` may fire", side.checked.rules[r].name),
            None => "fails, no rule fires".to_string(),
        },
    }
}
