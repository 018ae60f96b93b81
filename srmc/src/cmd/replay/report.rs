//! What `srmc replay` prints: as text, the share decided as recorded, the
//! pairs of decisions that differ (the first [`LISTED`], the rest summed)
//! and the rules' usage; with `--format json`, all of it as one object,
//! every pair listed:
//!
//! ```text
//! {"rules": {"file", "rules"}, "recordings": [{"file", "decisions", "robots"}],
//!  "decisions", "recorded", "same", "beyond",
//!  "differences": [{"decisions", "recorded", "replayed", "by_another_track",
//!                   "first": {"file", "line", "robot", "step"}, "state"?}],
//!  "usage": [{"rule", "strength", "fired", "matched"}],
//!  "expectations"?: {"file", "each": [{"name", "covered", "broken", "first"}]}}
//! ```
//!
//! `recorded` and `replayed` are `{"rule", "action", "params": {...}}`, or
//! `null` for no rule; `robot` and `step` `null` where the line gives none;
//! `state` only for the pairs `--states` wrote a file for; `expectations`
//! only with `--expect`, `first` as the pairs' or `null` when none broke.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use srm_runtime::Decision;

use super::expected::Expected;
use super::tally::{Difference, Tally};
use crate::cmd::assess::usage_table;
use crate::recording::Fired;
use crate::words::count;

/// The most pairs of decisions listed in the text; the rest are summed.
pub const LISTED: usize = 8;
/// The names of the state files `--states` writes: `replay-1.toml`, ...
const STATE_PREFIX: &str = "replay-";

/// Whether `name` is one of the state files `--states` writes.
pub fn is_state_name(name: &str) -> bool {
    crate::state::is_numbered(name, &[STATE_PREFIX])
}

/// What was replayed on what.
pub struct Run<'a> {
    /// The rules' file as the command line names it.
    pub rules: &'a str,
    /// Each recording's name and lines.
    pub recordings: Vec<(String, usize)>,
    /// Readings beyond their declared range, and the first (recording,
    /// line, note).
    pub beyond: usize,
    pub first_beyond: Option<(usize, usize, String)>,
    /// Where `--states` writes.
    pub states: Option<&'a Path>,
    /// The file of `--expect` and the recorded decisions against its
    /// expectations.
    pub expected: Option<(&'a str, Expected<'a>)>,
}

impl Run<'_> {
    fn decisions(&self) -> usize {
        self.recordings.iter().map(|(_, n)| n).sum()
    }

    /// "line 12 (robot 3, step 4)", with the recording's name when there
    /// are several.
    fn place(&self, file: usize, line: usize, robot: Option<u64>, step: Option<u64>) -> String {
        let mut at = match self.recordings.len() {
            1 => format!("line {line}"),
            _ => format!("{}:{line}", self.recordings[file].0),
        };
        if let (Some(robot), Some(step)) = (robot, step) {
            let _ = write!(at, " (robot {robot}, step {step})");
        }
        at
    }

    /// The state file of the `k`-th (from 0) pair listed.
    fn state_path(&self, k: usize) -> Option<PathBuf> {
        let dir = self.states?;
        (k < LISTED).then(|| dir.join(format!("{STATE_PREFIX}{}.toml", k + 1)))
    }
}

/// The state files `--states` writes: the first line of each pair listed.
pub fn states(t: &Tally, run: &Run) -> Vec<(PathBuf, String)> {
    let rows = t.differences();
    rows.iter()
        .enumerate()
        .filter_map(|(k, ((was, would), d))| {
            let path = run.state_path(k)?;
            let rules = run.rules;
            let comments = [
                format!(
                    "The state of {} of the recording (srmc replay).",
                    run.place(d.file, d.line, d.robot, d.step)
                ),
                format!("Recorded: {was}; the rules of `{rules}` would fire {would}."),
                format!(
                    "`srmc explain {rules} --state {}` shows why.",
                    path.display()
                ),
            ];
            let text = crate::state::to_toml(&d.percept, t.judge.vocab, &comments);
            Some((path, text))
        })
        .collect()
}

/// The report as text.
pub fn text(t: &Tally, run: &Run) -> String {
    let program = t.judge.program;
    let mut out = format!(
        "rules `{}` ({}), ",
        run.rules,
        count(program.n_rules(), "rule")
    );
    let who = |file: usize| -> String {
        let robots = t.robots.get(file).filter(|r| !r.is_empty());
        robots.map_or(String::new(), |r| {
            let lo = r.values().map(|s| s.0).min().unwrap_or(0);
            let hi = r.values().map(|s| s.1).max().unwrap_or(0);
            format!(" of {}, steps {lo} to {hi}", count(r.len(), "robot"))
        })
    };
    match run.recordings.as_slice() {
        [(name, n)] => {
            let _ = writeln!(
                out,
                "recording `{name}`: {}{}",
                count(*n, "decision"),
                who(0)
            );
        }
        all => {
            let _ = writeln!(
                out,
                "{}, {}:",
                count(all.len(), "recording"),
                count(run.decisions(), "decision")
            );
            for (k, (name, n)) in all.iter().enumerate() {
                let _ = writeln!(out, "  `{name}`: {}{}", count(*n, "decision"), who(k));
            }
        }
    }
    if let Some((file, line, note)) = &run.first_beyond {
        let _ = writeln!(
            out,
            "note: {} beyond {} declared range, judged as its nearest bound; the first, {}: {note}",
            count(run.beyond, "reading"),
            if run.beyond == 1 { "its" } else { "their" },
            run.place(*file, *line, None, None)
        );
    }
    differences(t, run, &mut out);
    expectations(run, &mut out);
    let over = format!("the {}", count(run.decisions(), "recorded decision"));
    out.push('\n');
    out.push_str(&usage_table(run.rules, program, &t.usage, &over));
    out
}

/// The recorded decisions against the expectations of `--expect`, added
/// to `out`.
fn expectations(run: &Run, out: &mut String) {
    let Some((spec, expected)) = &run.expected else {
        return;
    };
    let _ = writeln!(
        out,
        "\nthe recorded decisions against the expectations of `{spec}`:"
    );
    let width = expected
        .expects
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(0);
    for (e, c) in expected.expects.iter().zip(&expected.counts) {
        let broken = match c.first {
            None => "none broken".to_string(),
            Some((file, line, robot, step)) => format!(
                "{} broken, the first at {}",
                c.broken,
                run.place(file, line, robot, step)
            ),
        };
        let _ = writeln!(
            out,
            "  {:width$}  {} covered, {broken}",
            e.name,
            count(c.covered as usize, "decision")
        );
    }
}

/// The share decided as recorded and the table of the pairs that differ,
/// added to `out`.
fn differences(t: &Tally, run: &Run, out: &mut String) {
    if t.recorded == 0 {
        out.push_str("\nthe recording does not say what the robot decided: nothing to compare\n");
        return;
    }
    let share = |n: u64| 100.0 * n as f64 / t.recorded as f64;
    let _ = write!(
        out,
        "\nthe rules decide as recorded in {} of {} decisions ({:.1}%)",
        t.same,
        t.recorded,
        share(t.same)
    );
    let rows = t.differences();
    if rows.is_empty() {
        out.push_str(".\n");
        return;
    }
    out.push_str(":\n");
    let mut table: Vec<[String; 4]> = vec![[
        "decisions".into(),
        "recorded".into(),
        "the rules would fire".into(),
        "first at".into(),
    ]];
    for (k, ((was, would), d)) in rows.iter().take(LISTED).enumerate() {
        let mut at = run.place(d.file, d.line, d.robot, d.step);
        if let Some(path) = run.state_path(k) {
            let _ = write!(at, ", {}", path.display());
        }
        let n = format!("{} ({:.1}%)", d.lines, share(d.lines));
        table.push([n, was.clone(), would.clone(), at]);
    }
    if rows.len() > LISTED {
        let rest: u64 = rows[LISTED..].iter().map(|(_, d)| d.lines).sum();
        let pairs = format!("({} more pairs)", rows.len() - LISTED);
        let n = format!("{rest} ({:.1}%)", share(rest));
        table.push([n, pairs, String::new(), String::new()]);
    }
    let width = |k: usize| {
        table
            .iter()
            .map(|r| r[k].chars().count())
            .max()
            .unwrap_or(0)
    };
    let (w0, w1, w2) = (width(0), width(1), width(2));
    for [n, a, b, at] in &table {
        let line = format!("  {n:>w0$}  {a:<w1$}  {b:<w2$}  {at}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
}

/// The report as one JSON object.
pub fn json(t: &Tally, run: &Run) -> Value {
    let program = t.judge.program;
    let call = |action: usize, params: &[f64]| {
        let a = &program.signature().actions[action];
        let params: serde_json::Map<String, Value> = a
            .params
            .iter()
            .cloned()
            .zip(params.iter().map(|&v| json!(v)))
            .collect();
        (a.name.clone(), params)
    };
    let recorded = |f: &Option<Fired>| match f {
        None => Value::Null,
        Some(f) => {
            let (action, params) = call(f.action, &f.params);
            json!({"rule": f.rule, "action": action, "params": params})
        }
    };
    let replayed = |d: &Option<Decision>| match d {
        None => Value::Null,
        Some(d) => {
            let (action, params) = call(d.action, program.params(d.rule));
            json!({"rule": program.rule_name(d.rule), "action": action, "params": params})
        }
    };
    let difference = |k: usize, d: &Difference| {
        let mut out = json!({
            "decisions": d.lines,
            "recorded": recorded(&d.recorded),
            "replayed": replayed(&d.replayed),
            "by_another_track": d.by_track,
            "first": {
                "file": run.recordings[d.file].0,
                "line": d.line,
                "robot": d.robot,
                "step": d.step,
            },
        });
        if let Some(path) = run.state_path(k) {
            out["state"] = json!(path.display().to_string());
        }
        out
    };
    let mut out = json!({
        "rules": {"file": run.rules, "rules": program.n_rules()},
        "recordings": run.recordings.iter().enumerate().map(|(k, (name, n))| json!({
            "file": name,
            "decisions": n,
            "robots": t.robots.get(k).map_or(0, |r| r.len()),
        })).collect::<Vec<_>>(),
        "decisions": run.decisions(),
        "recorded": t.recorded,
        "same": t.same,
        "beyond": run.beyond,
        "differences": t.differences().iter().enumerate()
            .map(|(k, (_, d))| difference(k, d)).collect::<Vec<_>>(),
        "usage": (0..program.n_rules()).map(|r| json!({
            "rule": program.rule_name(r),
            "strength": program.strengths()[r],
            "fired": t.usage.fired[r],
            "matched": t.usage.active[r],
        })).collect::<Vec<_>>(),
    });
    if let Some((spec, expected)) = &run.expected {
        let each = expected.expects.iter().zip(&expected.counts).map(|(e, c)| {
            let first = c.first.map(|(file, line, robot, step)| {
                json!({"file": run.recordings[file].0, "line": line, "robot": robot, "step": step})
            });
            json!({"name": e.name, "covered": c.covered, "broken": c.broken, "first": first})
        });
        out["expectations"] = json!({"file": spec, "each": each.collect::<Vec<_>>()});
    }
    out
}
