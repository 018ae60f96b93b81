//! `srmc assess --format json`: the rewards and their statistics as one
//! JSON object, for scripts that do statistics of their own (every
//! episode's reward is there) or plot many rulebases.
//!
//! ```text
//! {"setup", "noise" (null without), "mix" (null without: {"file", "robots"}),
//!  "scenarios", "seeds": [1, ...],
//!  "rulebases": [{"file", "rules", "mean", "std", "n", "scenario_means": [...],
//!                 "rewards": [[per seed] per scenario],
//!                 "against_first"?: {"difference", "t", "df", "p", "ci95"} or null,
//!                 "usage"?: [{"rule", "strength", "fired", "matched"}]}],
//!  "ablation"?: [{"rule", "reward", "change", "same", "p", "fired"}]}
//! ```
//!
//! With folders of runs in place of rule files (`runs.rs`):
//!
//! ```text
//! {"setup", "noise", "mix", "scenarios", "seeds",
//!  "folders": [{"folder", "mean", "std", "n" (runs),
//!               "runs": [{"seed", "file", "mean", "std", "scenario_means"}],
//!               "against_first"?: {"difference", "test" ("paired" or "welch"),
//!                                  "common_seeds", "t", "df", "p", "ci95"}}]}
//! ```
//!
//! (`mean` and `std` of a folder are over its runs' means; `t` and the
//! rest of `against_first` null with too few runs for a test.)
//!
//! `against_first` is on every rulebase but the first (null with one
//! scenario: no test); `usage` with `--usage`; `ablation` with `--ablate`,
//! most costly absence first, `p` null when the episodes went as with the
//! rule (`same`) or there is no test.

use serde_json::{Value, json};
use srm_learn::assess::{Summary, Usage};
use srm_learn::experiment::stats::{Alternative, paired};
use srm_runtime::Program;

use super::runs::{Against, Folder};
use super::{ablate, scenario_means};
use crate::mix_args::Mix;

/// What was assessed, on which episodes, and what came of it.
pub struct Assessed<'a> {
    /// The setup as named, and the noise if any.
    pub setup: &'a str,
    pub noise: Option<String>,
    pub scenarios: usize,
    pub seeds: &'a [u64],
    pub files: &'a [String],
    pub programs: &'a [Program],
    /// Per rulebase, the rewards scenario-major.
    pub rewards: &'a [Vec<f64>],
    /// Per rulebase: the robot-steps each rule fired and matched in.
    pub usages: &'a [Usage],
    /// Whether to list them (`--usage`).
    pub usage: bool,
    /// The first rulebase's rewards with each rule left out, with `--ablate`.
    pub without: Option<&'a [Vec<f64>]>,
    /// The robots of each team on other rules, with `--mix`.
    pub mix: Option<&'a Mix>,
}

/// The report as one JSON object.
pub fn report(a: &Assessed) -> Value {
    let per = a.seeds.len();
    let first = scenario_means(&a.rewards[0], per);
    let rulebases: Vec<Value> = (0..a.programs.len())
        .map(|i| {
            let (program, rewards) = (&a.programs[i], &a.rewards[i]);
            let s = Summary::of(rewards);
            let means = scenario_means(rewards, per);
            let mut out = json!({
                "file": a.files[i],
                "rules": program.n_rules(),
                "mean": s.mean,
                "std": s.std,
                "n": s.n,
                "scenario_means": means,
                "rewards": rewards.chunks(per).collect::<Vec<_>>(),
            });
            if i > 0 {
                out["against_first"] = paired(&means, &first, Alternative::TwoSided)
                    .map_or(Value::Null, |t| {
                        json!({"difference": t.estimate, "t": t.t, "df": t.df, "p": t.p, "ci95": t.ci95})
                    });
            }
            if a.usage {
                out["usage"] = usage(program, &a.usages[i]);
            }
            out
        })
        .collect();
    let mut out = json!({
        "setup": a.setup,
        "noise": a.noise,
        "mix": mix(a.mix),
        "scenarios": a.scenarios,
        "seeds": a.seeds,
        "rulebases": rulebases,
    });
    if let Some(without) = a.without {
        let fired = |r: usize| a.usages[0].fired.get(r).copied().unwrap_or(0);
        out["ablation"] = ablate::rows(&a.rewards[0], without, per)
            .iter()
            .map(|row| {
                json!({
                    "rule": a.programs[0].rule_name(row.rule),
                    "reward": row.reward,
                    "change": row.change,
                    "same": row.same,
                    "p": row.p,
                    "fired": fired(row.rule),
                })
            })
            .collect();
    }
    out
}

/// Per rule, in file order: its name, strength, and the robot-steps in
/// which it fired and matched.
fn usage(program: &Program, usage: &Usage) -> Value {
    let count = |v: &[u64], r: usize| v.get(r).copied().unwrap_or(0);
    (0..program.n_rules())
        .map(|r| {
            json!({
                "rule": program.rule_name(r),
                "strength": program.strengths()[r],
                "fired": count(&usage.fired, r),
                "matched": count(&usage.active, r),
            })
        })
        .collect()
}

/// The report of folders of runs (`srmc assess RUNS/...`) as one JSON
/// object: `rewards[folder][run]` scenario-major, `means[folder][run]`.
pub fn runs_report(
    args: &super::Args,
    folders: &[Folder],
    rewards: &[Vec<Vec<f64>>],
    means: &[Vec<f64>],
    scenarios: usize,
    seeds: &[u64],
) -> Value {
    let per = seeds.len();
    let listed: Vec<Value> = (folders.iter().enumerate())
        .map(|(k, f)| {
            let runs: Vec<Value> = (f.runs.iter().zip(&rewards[k]))
                .map(|((seed, _), r)| {
                    let s = Summary::of(r);
                    json!({
                        "seed": seed,
                        "file": f.result_file(*seed).display().to_string(),
                        "mean": s.mean,
                        "std": s.std,
                        "scenario_means": scenario_means(r, per),
                    })
                })
                .collect();
            let s = Summary::of(&means[k]);
            let mut out =
                json!({"folder": f.name, "mean": s.mean, "std": s.std, "n": s.n, "runs": runs});
            if k > 0 {
                let a = Against::of((&folders[0].seeds(), &means[0]), (&f.seeds(), &means[k]));
                let t = a.test.as_ref();
                out["against_first"] = json!({
                    "difference": s.mean - Summary::of(&means[0]).mean,
                    "test": if a.is_paired() { "paired" } else { "welch" },
                    "common_seeds": a.common,
                    "t": t.map(|t| t.t),
                    "df": t.map(|t| t.df),
                    "p": t.map(|t| t.p),
                    "ci95": t.map(|t| t.ci95),
                });
            }
            out
        })
        .collect();
    json!({
        "setup": args.setup,
        "noise": args.noise.name(),
        "mix": mix(args.mix.mix.as_ref()),
        "scenarios": scenarios,
        "seeds": seeds,
        "folders": listed,
    })
}

/// The mix, or null without one.
fn mix(mix: Option<&Mix>) -> Value {
    mix.map_or(Value::Null, |m| json!({"file": m.file, "robots": m.robots}))
}
