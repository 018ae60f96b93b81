//! The rule-by-rule part of `srmc diff`: a count of each kind of change,
//! then the changed rules as a line diff of their printed text, the removed
//! and added rules in full, and one line per alike rule renamed or of
//! another strength.

use srm_compiler::check::describe;
use srm_compiler::diff::RuleDiff;
use srm_compiler::print::print_rule;

use super::Side;
use crate::words::count;

/// The whole rule-by-rule report; `alike` is whether they decide alike
/// (`decide_alike`).
pub fn report(old: &Side, new: &Side, diff: &RuleDiff, alike: bool) -> String {
    let (a, b) = (&old.checked.rules, &new.checked.rules);
    let renamed: Vec<(usize, usize)> = diff
        .alike
        .iter()
        .copied()
        .filter(|&(i, j)| a[i].name != b[j].name)
        .collect();
    let restrengthened: Vec<(usize, usize)> = diff.restrengthened(a, b).collect();
    let mut out = format!(
        "--- old: {} ({})\n+++ new: {} ({})\n",
        old.name,
        count(a.len(), "rule"),
        new.name,
        count(b.len(), "rule")
    );
    let mut of_alike = Vec::new();
    if !renamed.is_empty() {
        of_alike.push(format!("{} renamed", renamed.len()));
    }
    if !restrengthened.is_empty() {
        of_alike.push(format!("{} of another strength", restrengthened.len()));
    }
    let of_alike = if of_alike.is_empty() {
        String::new()
    } else {
        format!(" ({})", of_alike.join(", "))
    };
    out.push_str(&format!(
        "{} alike{of_alike}, {} changed, {} removed, {} added\n",
        diff.alike.len(),
        diff.changed.len(),
        diff.removed.len(),
        diff.added.len()
    ));
    out.push_str(&verdict(diff, alike));
    for &(i, j) in &diff.changed {
        out.push_str(&format!("\nchanged {}:\n", b[j].name));
        out.push_str(&line_diff(
            &print_rule(&old.written[i]),
            &print_rule(&new.written[j]),
        ));
    }
    for &i in &diff.removed {
        out.push_str(&format!("\nremoved {}:\n", a[i].name));
        out.push_str(&prefixed("- ", &print_rule(&old.written[i])));
    }
    for &j in &diff.added {
        out.push_str(&format!("\nadded {}:\n", b[j].name));
        out.push_str(&prefixed("+ ", &print_rule(&new.written[j])));
    }
    if !renamed.is_empty() || !restrengthened.is_empty() {
        out.push_str("\nalike, renamed or of another strength:\n");
    }
    for &(i, j) in &diff.alike {
        let name = if a[i].name == b[j].name {
            a[i].name.clone()
        } else {
            format!("{} -> {}", a[i].name, b[j].name)
        };
        let strength = if a[i].strength == b[j].strength {
            String::new()
        } else {
            format!(
                "  strength {} -> {}",
                describe::num(a[i].strength),
                describe::num(b[j].strength)
            )
        };
        if a[i].name != b[j].name || !strength.is_empty() {
            out.push_str(&format!("  {name}{strength}\n"));
        }
    }
    out
}

/// Whether the two decide alike: a line saying so, or why not when every
/// rule found its alike counterpart.
fn verdict(diff: &RuleDiff, alike: bool) -> String {
    if alike {
        "They choose among the same actions in every state.\n".to_string()
    } else if diff.changed.is_empty() && diff.removed.is_empty() && diff.added.is_empty() {
        "Every rule has an alike counterpart, but their strengths are in another order: some states may be decided otherwise.\n"
            .to_string()
    } else {
        String::new()
    }
}

/// Each line of `text` after `prefix`.
fn prefixed(prefix: &str, text: &str) -> String {
    text.lines().map(|l| format!("{prefix}{l}\n")).collect()
}

/// The lines of `old` and `new` merged, those only in one marked `- ` or
/// `+ `, those in both indented alike.
fn line_diff(old: &str, new: &str) -> String {
    similar::TextDiff::from_lines(old, new)
        .iter_all_changes()
        .map(|c| {
            let mark = match c.tag() {
                similar::ChangeTag::Equal => "  ",
                similar::ChangeTag::Delete => "- ",
                similar::ChangeTag::Insert => "+ ",
            };
            format!("{mark}{}\n", c.value().trim_end_matches('\n'))
        })
        .collect()
}
