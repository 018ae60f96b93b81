//! The simulated part of `srmc diff --setup`: with each rulebase driving,
//! how often the other would have done otherwise and, most frequent first,
//! which rule of each it was; then both rewards as `srmc assess` shows them.

use srm_compiler::check::describe;
use srm_learn::compare::{Comparison, Driven};

use super::Side;
use crate::cmd::assess::comparison;

/// The most pairs of rules listed per driver; the rest are summed.
const LISTED: usize = 8;

/// The whole simulated report, on `on` (`setup 1`), `n` scenarios of `per`
/// seeds.
pub fn report(old: &Side, new: &Side, c: &Comparison, on: &str, n: usize, per: usize) -> String {
    let mut out = format!(
        "On {on}, {n} scenario{} x {per} seed{}, each rulebase driving in turn:\n",
        if n == 1 { "" } else { "s" },
        if per == 1 { "" } else { "s" },
    );
    out.push_str(&driven([("old", old), ("new", new)], &c.a_drives));
    out.push_str(&driven([("new", new), ("old", old)], &c.b_drives));
    let files = [old.name.clone(), new.name.clone()];
    out.push('\n');
    out.push_str(&comparison(
        &files,
        &[c.a_drives.rewards.clone(), c.b_drives.rewards.clone()],
        per,
    ));
    out
}

/// What the shadow would have done otherwise while the driver drove, each
/// named (`old`, `new`) with its rules.
fn driven([(driver, d_side), (shadow, s_side)]: [(&str, &Side); 2], d: &Driven) -> String {
    let t = &d.tally;
    let share = |steps: u64| {
        if t.steps == 0 {
            0.0
        } else {
            100.0 * steps as f64 / t.steps as f64
        }
    };
    let mut out = format!(
        "\nwhere the {driver} rules drive, the {shadow} would do otherwise in {} of {} robot-steps ({:.1}%)",
        t.steps - t.same,
        t.steps,
        share(t.steps - t.same),
    );
    let differences = t.differences();
    if differences.is_empty() {
        out.push_str(".\n");
        return out;
    }
    out.push_str(":\n");
    let counted = |steps: u64| format!("{steps} ({:.1}%)", share(steps));
    let mut rows: Vec<[String; 3]> = differences
        .iter()
        .take(LISTED)
        .map(|x| {
            let (a, mut b) = (label(d_side, x.driver), label(s_side, x.shadow));
            let call = |side: &Side, r: Option<usize>| r.map(|r| side.checked.rules[r].call_key());
            if call(d_side, x.driver) == call(s_side, x.shadow) {
                // The same action and parameters: they steer by other tracks.
                b.push_str(", by another track");
            }
            [counted(x.steps), a, b]
        })
        .collect();
    if differences.len() > LISTED {
        let rest: u64 = differences[LISTED..].iter().map(|x| x.steps).sum();
        let pairs = format!("({} more pairs of rules)", differences.len() - LISTED);
        rows.push([counted(rest), pairs, String::new()]);
    }
    let head = [
        "robot-steps".to_string(),
        format!("{driver} fires"),
        format!("{shadow} would fire"),
    ];
    let width = |k: usize| {
        rows.iter()
            .chain([&head])
            .map(|r| r[k].chars().count())
            .max()
            .unwrap_or(0)
    };
    let (w0, w1) = (width(0), width(1));
    for [n, a, b] in [&head].into_iter().chain(&rows) {
        let line = format!("  {n:>w0$}  {a:<w1$}  {b}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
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
