//! `srmc explain --format json`: the explanation as one JSON object, for
//! scripts and tools. Rules are named, with the line of their name; tests
//! are quoted as written.
//!
//! ```text
//! {"rules", "state", "sensors", "tracks", "notes": [...],
//!  "recorded"?: {"line", "robot", "step", "fired", "could_decide"},
//!  "active": [{"rule", "line", "strength", "witness"}],
//!  "fires": {"rule", "line", "strength", "tied": [names], "action",
//!            "params": {name: value}, "witness"} or null,
//!  "not_matching": [{"rule", "line", "reason", "tracks": [{"track", "reason"}]}],
//!  "expectations": {"total", "covering": [{"name", "met", "verdict"}]}}
//! ```
//!
//! `recorded` only for a line of a recording (`fired` null when no rule of
//! the robot's matched; `fired` and `could_decide` null when the line does
//! not record what it did); `witness` a track index or null; a rule that
//! does not match but whose every test holds (which would be the engine's
//! fault) has `reason` null.

use serde_json::{Map, Value, json};

use super::RecordedAt;
use super::matching::{Case, Covering, Explanation, line};

/// What one explanation is of, and what it found, beside its [`Case`].
pub struct Report<'a> {
    pub rules_file: &'a str,
    pub state: &'a str,
    pub notes: &'a [String],
    pub recorded: Option<&'a RecordedAt>,
    pub explained: &'a Explanation,
    pub covering: &'a [Covering<'a>],
    /// How many expectations the file has.
    pub expectations: usize,
}

/// The report of `case` as one JSON object.
pub fn report(r: &Report, case: &Case) -> Value {
    let (program, rules, vocab, src) = (case.program, case.rules, case.vocab, case.src);
    let e = r.explained;
    let strength = |k: usize| program.strengths()[k];
    let mut out = json!({
        "rules": r.rules_file,
        "state": r.state,
        "sensors": case.percept.sensors.len(),
        "tracks": case.percept.n_tracks(),
        "notes": r.notes,
        "active": e.active.iter().map(|&(k, witness)| json!({
            "rule": rules[k].name, "line": line(rules, k, src),
            "strength": strength(k), "witness": witness,
        })).collect::<Vec<_>>(),
        "fires": e.fired.as_ref().map(|f| {
            let action = &vocab.actions[f.action];
            let params: Map<String, Value> = (action.params.iter())
                .zip(program.params(f.rule))
                .map(|(p, &v)| (p.name.clone(), json!(v)))
                .collect();
            json!({
                "rule": rules[f.rule].name, "line": line(rules, f.rule, src),
                "strength": strength(f.rule),
                "tied": f.tied.iter().map(|&k| &rules[k].name).collect::<Vec<_>>(),
                "action": action.name, "params": params, "witness": f.witness,
            })
        }),
        "not_matching": e.failing.iter().map(|(k, reason)| json!({
            "rule": rules[*k].name, "line": line(rules, *k, src),
            "reason": reason.as_ref().map(|x| &x.text),
            "tracks": reason.as_ref().map_or(Vec::new(), |x| {
                x.tracks.iter().map(|(t, why)| json!({"track": t, "reason": why})).collect()
            }),
        })).collect::<Vec<_>>(),
        "expectations": {
            "total": r.expectations,
            "covering": r.covering.iter().map(|c| json!({
                "name": c.name, "met": c.met, "verdict": c.verdict,
            })).collect::<Vec<_>>(),
        },
    });
    if let Some(at) = r.recorded {
        out["recorded"] = json!({
            "line": at.number,
            "robot": at.robot,
            "step": at.step,
            "fired": at.did.as_ref().and_then(|d| d.fired.as_ref()),
            "could_decide": at.did.as_ref().map(|d| d.could),
        });
    }
    out
}
