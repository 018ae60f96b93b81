//! `srmc diff --format json`: the whole comparison as one JSON object, for
//! scripts that compare many rulebases. Rules are named; a rule that is
//! none (no rule fired) is `null`.
//!
//! ```text
//! {"old": {"file", "rules"}, "new": {...}, "decide_alike": bool,
//!  "alike": [{"old", "new", "old_strength", "new_strength"}],
//!  "changed": [{"old", "new"}], "removed": [name], "added": [name],
//!  "simulated": {"on", "scenarios", "seeds",
//!                "old_drives": {"robot_steps", "same", "rewards": [...],
//!                               "differences": [{"driver", "shadow", "robot_steps",
//!                                                "first": {"scenario", "seed", "robot", "step"},
//!                                                "state"?}]},
//!                "new_drives": {...}}}
//! ```
//!
//! `simulated` is there only with `--setup`; `state` only for the
//! differences `--states` wrote a file for.

use std::path::Path;

use serde_json::{Value, json};
use srm_compiler::diff::RuleDiff;
use srm_learn::compare::{Comparison, Driven};

use super::Side;
use super::decisions::{Episodes, LISTED, state_path};

/// The comparison of `old` and `new`; `simulated` with `--setup`.
pub fn report(
    old: &Side,
    new: &Side,
    diff: &RuleDiff,
    decide_alike: bool,
    simulated: Option<(&Comparison, &Episodes, Option<&Path>)>,
) -> Value {
    let (a, b) = (&old.checked.rules, &new.checked.rules);
    let mut out = json!({
        "old": {"file": old.name, "rules": a.len()},
        "new": {"file": new.name, "rules": b.len()},
        "decide_alike": decide_alike,
        "alike": diff.alike.iter().map(|&(i, j)| json!({
            "old": a[i].name, "new": b[j].name,
            "old_strength": a[i].strength, "new_strength": b[j].strength,
        })).collect::<Vec<_>>(),
        "changed": diff.changed.iter().map(|&(i, j)| json!({"old": a[i].name, "new": b[j].name})).collect::<Vec<_>>(),
        "removed": diff.removed.iter().map(|&i| &a[i].name).collect::<Vec<_>>(),
        "added": diff.added.iter().map(|&j| &b[j].name).collect::<Vec<_>>(),
    });
    if let Some((c, episodes, states)) = simulated {
        out["simulated"] = json!({
            "on": episodes.on,
            "scenarios": episodes.scenarios,
            "seeds": episodes.per,
            "old_drives": driven(("old", old), new, &c.a_drives, episodes, states),
            "new_drives": driven(("new", new), old, &c.b_drives, episodes, states),
        });
    }
    out
}

/// One direction: the driver named `side.0`.
fn driven(
    (driver, d_side): (&str, &Side),
    s_side: &Side,
    d: &Driven,
    episodes: &Episodes,
    states: Option<&Path>,
) -> Value {
    let name = |side: &Side, r: Option<usize>| r.map(|r| side.checked.rules[r].name.clone());
    let differences: Vec<Value> = d
        .tally
        .differences()
        .iter()
        .enumerate()
        .map(|(k, x)| {
            let (scenario, seed) = episodes.scenario_seed(x.first.episode);
            let mut v = json!({
                "driver": name(d_side, x.driver),
                "shadow": name(s_side, x.shadow),
                "robot_steps": x.steps,
                "first": {"scenario": scenario, "seed": seed, "robot": x.first.robot, "step": x.first.step},
            });
            if let Some(dir) = states.filter(|_| k < LISTED) {
                v["state"] = json!(state_path(dir, driver, k).display().to_string());
            }
            v
        })
        .collect();
    json!({
        "robot_steps": d.tally.steps,
        "same": d.tally.same,
        "rewards": d.rewards,
        "differences": differences,
    })
}
