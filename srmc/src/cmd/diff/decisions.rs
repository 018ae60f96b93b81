//! The simulated part of `srmc diff --setup`: with each rulebase driving,
//! how often the other would have done otherwise and, most frequent first,
//! which rule of each it was (with `--states`, the state where each first
//! happened, for `srmc explain`); then both rewards as `srmc assess` shows
//! them.

use std::path::{Path, PathBuf};

use srm_compiler::check::describe;
use srm_learn::compare::{Comparison, Driven};

use super::Side;
use crate::cmd::assess::comparison;
use crate::words::count;

/// The most pairs of rules listed per driver; the rest are summed.
pub const LISTED: usize = 8;

/// The episodes compared on, as the report names them.
pub struct Episodes {
    /// "setup 1", "setup 1 with noise".
    pub on: String,
    pub scenarios: usize,
    /// Seeds per scenario (1..=per).
    pub per: usize,
}

impl Episodes {
    /// The scenario and seed of episode `k` (scenario-major).
    pub fn scenario_seed(&self, k: usize) -> (usize, usize) {
        (k / self.per, k % self.per + 1)
    }

    /// "scenario 2, seed 3" of episode `k`.
    fn name(&self, k: usize) -> String {
        let (scenario, seed) = self.scenario_seed(k);
        format!("scenario {scenario}, seed {seed}")
    }
}

/// The state file of the `k`-th (from 0) difference listed where `driver`
/// (`old`, `new`) drives.
pub fn state_path(dir: &Path, driver: &str, k: usize) -> PathBuf {
    dir.join(format!("{driver}-drives-{}.toml", k + 1))
}

/// Whether `name` is one [`state_path`] gives: `old-drives-3.toml`.
pub fn is_state_name(name: &str) -> bool {
    crate::state::is_numbered(name, &["old-drives-", "new-drives-"])
}

/// The report's text, and the state files to write with `--states`.
pub struct Report {
    pub text: String,
    pub states: Vec<(PathBuf, String)>,
}

/// The whole simulated report; with `states`, a state file in that folder
/// for each pair of rules listed.
pub fn report(
    old: &Side,
    new: &Side,
    c: &Comparison,
    episodes: &Episodes,
    states: Option<&Path>,
) -> Report {
    let (n, per) = (episodes.scenarios, episodes.per);
    let mut report = Report {
        text: format!(
            "On {}, {} x {}, each rulebase driving in turn:\n",
            episodes.on,
            count(n, "scenario"),
            count(per, "seed"),
        ),
        states: Vec::new(),
    };
    let sides = [[("old", old), ("new", new)], [("new", new), ("old", old)]];
    for (pair, drove) in sides.into_iter().zip([&c.a_drives, &c.b_drives]) {
        driven(pair, drove, episodes, states, &mut report);
    }
    let files = [old.name.clone(), new.name.clone()];
    report.text.push('\n');
    report.text.push_str(&comparison(
        &files,
        &[c.a_drives.rewards.clone(), c.b_drives.rewards.clone()],
        per,
    ));
    report
}

/// What the shadow would have done otherwise while the driver drove, each
/// named (`old`, `new`) with its rules; added to `report`.
fn driven(
    [(driver, d_side), (shadow, s_side)]: [(&str, &Side); 2],
    d: &Driven,
    episodes: &Episodes,
    states: Option<&Path>,
    report: &mut Report,
) {
    let t = &d.tally;
    let share = |steps: u64| {
        if t.steps == 0 {
            0.0
        } else {
            100.0 * steps as f64 / t.steps as f64
        }
    };
    let out = &mut report.text;
    out.push_str(&format!(
        "\nwhere the {driver} rules drive, the {shadow} would do otherwise in {} of {} robot-steps ({:.1}%)",
        t.steps - t.same,
        t.steps,
        share(t.steps - t.same),
    ));
    let differences = t.differences();
    if differences.is_empty() {
        out.push_str(".\n");
        return;
    }
    out.push_str(":\n");
    let counted = |steps: u64| format!("{steps} ({:.1}%)", share(steps));
    let mut rows: Vec<[String; 4]> = Vec::new();
    for (k, x) in differences.iter().take(LISTED).enumerate() {
        let (a, mut b) = (label(d_side, x.driver), label(s_side, x.shadow));
        let call = |side: &Side, r: Option<usize>| r.map(|r| side.checked.rules[r].call_key());
        if call(d_side, x.driver) == call(s_side, x.shadow) {
            // The same action and parameters: they steer by other tracks.
            b.push_str(", by another track");
        }
        let state = match states {
            Some(dir) => {
                let path = state_path(dir, driver, k);
                let comments = [
                    format!(
                        "Robot {}'s percept at step {} of {} {}, where the {driver} rules drive (srmc diff):",
                        x.first.robot,
                        x.first.step,
                        episodes.on,
                        episodes.name(x.first.episode),
                    ),
                    format!("the {driver} rules fire {a}; the {shadow} would fire {b}."),
                    format!(
                        "`srmc explain {} --state {}` and `srmc explain {} --state {}` show why.",
                        command_name(d_side),
                        path.display(),
                        command_name(s_side),
                        path.display()
                    ),
                ];
                let text =
                    crate::state::to_toml(&x.first.percept, &d_side.checked.vocab, &comments);
                let shown = path.display().to_string();
                report.states.push((path, text));
                shown
            }
            None => String::new(),
        };
        rows.push([counted(x.steps), a, b, state]);
    }
    if differences.len() > LISTED {
        let rest: u64 = differences[LISTED..].iter().map(|x| x.steps).sum();
        let pairs = format!("({} more pairs of rules)", differences.len() - LISTED);
        rows.push([counted(rest), pairs, String::new(), String::new()]);
    }
    table(out, driver, shadow, &rows, states.is_some());
}

/// The rows under a header, the first column right-aligned, the last but
/// one padded only when a state column follows.
fn table(out: &mut String, driver: &str, shadow: &str, rows: &[[String; 4]], states: bool) {
    let head = [
        "robot-steps".to_string(),
        format!("{driver} fires"),
        format!("{shadow} would fire"),
        if states {
            "first seen in".to_string()
        } else {
            String::new()
        },
    ];
    let width = |k: usize| {
        rows.iter()
            .chain([&head])
            .map(|r| r[k].chars().count())
            .max()
            .unwrap_or(0)
    };
    let (w0, w1, w2) = (width(0), width(1), if states { width(2) } else { 0 });
    for [n, a, b, state] in [&head].into_iter().chain(rows) {
        let line = format!("  {n:>w0$}  {a:<w1$}  {b:<w2$}  {state}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
}

/// The side's file as a command names it: `-` for standard input.
fn command_name(side: &Side) -> &str {
    if side.name == crate::load::STDIN_NAME {
        "-"
    } else {
        &side.name
    }
}

/// `Name: Action (Param = v)`, or what happens when no rule fires.
fn label(side: &Side, rule: Option<usize>) -> String {
    match rule {
        Some(r) => {
            let rule = &side.checked.rules[r];
            format!(
                "{}: {}",
                rule.name,
                describe::call(rule, &side.checked.vocab)
            )
        }
        None => "no rule (stands still)".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_names_state_path_gives_are_state_names() {
        let dir = Path::new("d");
        for (driver, k) in [("old", 0), ("new", 7), ("old", 120)] {
            let path = state_path(dir, driver, k);
            assert!(is_state_name(path.file_name().unwrap().to_str().unwrap()));
        }
        for name in [
            "old-drives-.toml",
            "old-drives-1.toml~",
            "older-drives-1.toml",
            "old-drives-1a.toml",
            "new-drives-2.srm",
            "notes.txt",
        ] {
            assert!(!is_state_name(name), "{name}");
        }
    }
}
