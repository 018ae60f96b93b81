//! A program as a readable table: a row per rule (and a row per further
//! track group), a column per tested feature. Each entry is read back from
//! the decision table itself, from the cells whose bit the rule sets, so it
//! shows what the engine will do: `-` is an untested feature.

use alloc::{format, string::String, string::ToString, vec, vec::Vec};
use core::fmt::Write as _;

use crate::build::Set;
use crate::column::{Admitted, Column};
use crate::program::{FORMAT_VERSION, FeatureInfo, Program};

impl Program {
    /// The program as text: a summary line, then the table.
    pub fn disasm(&self) -> String {
        let t = &self.table;
        let sig = &t.signature;
        let mut header = vec!["rule".to_string(), "strength".to_string()];
        header.extend(
            t.own
                .iter()
                .map(|c| sig.sensors[c.feature as usize].name.clone()),
        );
        if self.groups.layers > 0 {
            header.push("group".to_string());
            header.extend(
                t.track
                    .iter()
                    .map(|c| sig.track_attrs[c.feature as usize].name.clone()),
            );
        }
        header.push("action".to_string());
        let mut rows = vec![header];

        for (r, rule) in t.rules.iter().enumerate() {
            let mut row = vec![rule.name.clone(), format!("{}", t.strengths[r])];
            row.extend(
                t.own
                    .iter()
                    .map(|c| describe(c, &sig.sensors[c.feature as usize], r)),
            );
            let mut extra = Vec::new();
            if self.groups.layers > 0 {
                if rule.groups.is_empty() {
                    row.push("-".to_string());
                    row.extend(t.track.iter().map(|_| String::new()));
                }
                for (k, &negated) in rule.groups.iter().enumerate() {
                    let mut cells = vec![match (negated, rule.witness == Some(k as u32)) {
                        (true, _) => "NOT EXIST".to_string(),
                        (false, true) => "EXIST (witness)".to_string(),
                        (false, false) => "EXIST".to_string(),
                    }];
                    let bit = self.groups.bit(r, k);
                    cells.extend(
                        t.track
                            .iter()
                            .map(|c| describe(c, &sig.track_attrs[c.feature as usize], bit)),
                    );
                    if k == 0 {
                        row.extend(cells);
                    } else {
                        let mut more = vec![String::new(); 2 + t.own.len()];
                        more.extend(cells);
                        more.push(String::new());
                        extra.push(more);
                    }
                }
            }
            row.push(action_text(self, r));
            rows.push(row);
            rows.extend(extra);
        }

        let groups: usize = t.rules.iter().map(|r| r.groups.len()).sum();
        let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        let mut out = format!(
            "; srm program, format {FORMAT_VERSION}, vocabulary {:016x}: {}, {}\n",
            t.vocab_hash,
            plural(t.rules.len(), "rule"),
            plural(groups, "track group")
        );
        let widths: Vec<usize> = (0..rows[0].len())
            .map(|i| {
                rows.iter()
                    .map(|row| row[i].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        for row in &rows {
            let mut line = String::new();
            for (i, cell) in row.iter().enumerate() {
                let pad = if i + 1 == row.len() {
                    0
                } else {
                    widths[i] - cell.chars().count()
                };
                let _ = write!(line, "{cell}{}  ", " ".repeat(pad));
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

/// `Action (P = v, ...)` of rule `r`.
fn action_text(p: &Program, r: usize) -> String {
    let a = &p.table.signature.actions[p.action(r)];
    if a.params.is_empty() {
        return a.name.clone();
    }
    let args: Vec<String> = a
        .params
        .iter()
        .zip(p.params(r))
        .map(|(n, v)| format!("{n} = {v}"))
        .collect();
    format!("{} ({})", a.name, args.join(", "))
}

/// What bit `bit` admits in column `c`: `-` when everything (untested).
fn describe(c: &Column, feature: &FeatureInfo, bit: usize) -> String {
    let parts: Vec<String> = match c.admitted(bit) {
        Admitted::All => return "-".to_string(),
        Admitted::Members(m) => {
            let names: Vec<&str> = (feature.values.iter().enumerate())
                .filter(|&(i, _)| i < 64 && m >> i & 1 == 1)
                .map(|(_, v)| v.as_str())
                .collect();
            match names.as_slice() {
                [] => Vec::new(),
                [one] => vec![one.to_string()],
                many => vec![format!("{{{}}}", many.join(", "))],
            }
        }
        Admitted::Ranges(runs) => runs.iter().map(interval_text).collect(),
    };
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join(" or ")
    }
}

/// A range as a test reads: `< 2.5`, `>= 1`, `= 0`, `[1, 2)`.
fn interval_text(set: &Set) -> String {
    let Set::Range {
        lo,
        lo_closed,
        hi,
        hi_closed,
    } = *set
    else {
        unreachable!("a number column reads back as ranges")
    };
    let op =
        |closed: bool, strict: &str, loose: &str| if closed { loose } else { strict }.to_string();
    // An infinite end reads as no bound, whether the infinity itself is
    // admitted or not.
    match (lo == f64::NEG_INFINITY, hi == f64::INFINITY) {
        (true, true) => "any number".to_string(),
        (true, false) => format!("{} {hi}", op(hi_closed, "<", "<=")),
        (false, true) => format!("{} {lo}", op(lo_closed, ">", ">=")),
        (false, false) if lo == hi => format!("= {lo}"),
        (false, false) => format!(
            "{}{lo}, {hi}{}",
            if lo_closed { "[" } else { "(" },
            if hi_closed { "]" } else { ")" }
        ),
    }
}
