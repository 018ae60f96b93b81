//! Compiling rules into the decision table.
//!
//! The input is the rules' tests in normal form ([`RuleSpec`]: one value set
//! per tested feature, as the compiler's checker produces them; the runtime
//! does not know the compiler, so it has its own copy of that small shape).
//! For every tested feature the end points of all its tests cut the line
//! into cells, and each cell gets the bit set of the rules (or groups) whose
//! test admits it. Building validates the result exactly as loading does.

use crate::bitset;
use crate::column::{Cell, Column, Kind};
use crate::load::LoadError;
use crate::program::{Program, RuleEntry, Signature, Table};
use alloc::{format, string::String, vec::Vec};

/// The values a test admits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Set {
    /// For a number: an interval, either end open or closed (and possibly
    /// infinite).
    Range {
        lo: f64,
        lo_closed: bool,
        hi: f64,
        hi_closed: bool,
    },
    /// For a bool or enum: bit `i` admits value index `i`.
    Members(u64),
}

/// A test of one feature.
#[derive(Clone, Debug, PartialEq)]
pub struct TestSpec {
    /// A sensor id in a rule's own tests, a track attribute id in a group.
    pub feature: usize,
    pub set: Set,
}

/// `EXIST (tests)` or `NOT EXIST (tests)`.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSpec {
    pub negated: bool,
    pub tests: Vec<TestSpec>,
}

/// One rule to compile.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleSpec {
    pub name: String,
    pub strength: f64,
    /// The action's id in the signature.
    pub action: usize,
    /// One value per declared parameter.
    pub params: Vec<f64>,
    /// Tests of own sensors; several tests of one feature must all hold.
    pub own: Vec<TestSpec>,
    /// Track groups, in source order.
    pub groups: Vec<GroupSpec>,
    /// The index in `groups` of the `EXIST` group whose first matching
    /// track is the witness.
    pub witness: Option<usize>,
}

impl Set {
    /// Whether every value of `cell` is admitted. The cell comes from a
    /// column whose end points include this set's ends, so a cell is either
    /// wholly inside the set or wholly outside.
    fn admits(&self, cell: Cell) -> bool {
        match (*self, cell) {
            (
                Set::Range {
                    lo,
                    lo_closed,
                    hi,
                    hi_closed,
                },
                Cell::Point(p),
            ) => (p > lo || (lo_closed && p == lo)) && (p < hi || (hi_closed && p == hi)),
            (Set::Range { lo, hi, .. }, Cell::Between(a, b)) => lo <= a && b <= hi,
            (Set::Members(m), Cell::Value(i)) => i < 64 && m & (1 << i) != 0,
            _ => false,
        }
    }
}

impl Program {
    /// Compiles `rules` against a vocabulary known by its `signature` and
    /// `vocab_hash`. Fails, naming the rule, on an id out of range, a test
    /// whose kind does not fit its feature, a NaN, or a parameter count
    /// that does not match the action.
    pub fn build(
        vocab_hash: u64,
        signature: Signature,
        rules: &[RuleSpec],
    ) -> Result<Program, LoadError> {
        for r in rules {
            let bad = |what: String| LoadError::Invalid(format!("rule `{}`: {what}", r.name));
            check_tests(&r.own, &signature.sensors, "sensor").map_err(bad)?;
            for g in &r.groups {
                check_tests(&g.tests, &signature.track_attrs, "track attribute").map_err(bad)?;
            }
        }
        let rule_words = bitset::words_for(rules.len());
        let layers = rules.iter().map(|r| r.groups.len()).max().unwrap_or(0);
        let layout = crate::program::GroupLayout::new(rules.len(), layers);

        // Own columns: bit `r` is rule `r`.
        let owners: Vec<(usize, Vec<&TestSpec>)> = rules
            .iter()
            .enumerate()
            .map(|(r, rule)| (r, rule.own.iter().collect()))
            .collect();
        let own = columns(&owners, &signature.sensors, rule_words);

        // Track columns: bit `layout.bit(r, k)` is group `k` of rule `r`.
        let owners: Vec<(usize, Vec<&TestSpec>)> = rules
            .iter()
            .enumerate()
            .flat_map(|(r, rule)| {
                rule.groups
                    .iter()
                    .enumerate()
                    .map(move |(k, g)| (layout.bit(r, k), g.tests.iter().collect()))
            })
            .collect();
        let track = columns(&owners, &signature.track_attrs, layout.words);

        let table = Table {
            vocab_hash,
            signature,
            rules: rules
                .iter()
                .map(|r| RuleEntry {
                    name: r.name.clone(),
                    action: u32::try_from(r.action).unwrap_or(u32::MAX),
                    params: r.params.clone(),
                    groups: r.groups.iter().map(|g| g.negated).collect(),
                    witness: r.witness.map(|w| u32::try_from(w).unwrap_or(u32::MAX)),
                })
                .collect(),
            strengths: rules.iter().map(|r| r.strength).collect(),
            own,
            track,
        };
        Program::try_from(table)
    }
}

/// Checks that each test names a feature of `features` with a set of its kind.
fn check_tests(
    tests: &[TestSpec],
    features: &[crate::FeatureInfo],
    what: &str,
) -> Result<(), String> {
    for t in tests {
        let Some(f) = features.get(t.feature) else {
            return Err(format!(
                "{what} {} does not exist ({} declared)",
                t.feature,
                features.len()
            ));
        };
        match t.set {
            Set::Range { lo, hi, .. } if f.values.is_empty() => {
                if lo.is_nan() || hi.is_nan() {
                    return Err(format!("the test of `{}` has a NaN bound", f.name));
                }
            }
            Set::Members(m) if !f.values.is_empty() => {
                if f.values.len() < 64 && m >> f.values.len() != 0 {
                    return Err(format!(
                        "the test of `{}` admits a value index it does not have",
                        f.name
                    ));
                }
            }
            _ => return Err(format!("the test of `{}` does not fit its type", f.name)),
        }
    }
    Ok(())
}

/// One column per feature tested by some owner, by increasing feature id.
/// Each owner is a bit and its tests; an owner not testing a feature has its
/// bit set in every cell of that feature's column.
fn columns(
    owners: &[(usize, Vec<&TestSpec>)],
    features: &[crate::FeatureInfo],
    width: usize,
) -> Vec<Column> {
    let mut tested: Vec<usize> = owners
        .iter()
        .flat_map(|(_, ts)| ts.iter().map(|t| t.feature))
        .collect();
    tested.sort_unstable();
    tested.dedup();
    tested
        .into_iter()
        .map(|f| {
            let kind = if features[f].values.is_empty() {
                let mut points: Vec<f64> = owners
                    .iter()
                    .flat_map(|(_, ts)| ts.iter().filter(|t| t.feature == f))
                    .flat_map(|t| match t.set {
                        Set::Range { lo, hi, .. } => [lo, hi],
                        Set::Members(_) => unreachable!("checked: a number is tested by ranges"),
                    })
                    .collect();
                points.sort_by(f64::total_cmp);
                points.dedup_by(|a, b| a == b);
                Kind::Points(points)
            } else {
                Kind::Values(features[f].values.len() as u32)
            };
            let mut column = Column::new(f as u32, kind, width);
            for (bit, tests) in owners {
                let mine: Vec<&&TestSpec> = tests.iter().filter(|t| t.feature == f).collect();
                for i in 0..column.kind.n_cells() {
                    let cell = column.kind.cell(i);
                    if mine.iter().all(|t| t.set.admits(cell)) {
                        bitset::insert(column.cell_bits_mut(i), *bit);
                    }
                }
            }
            column
        })
        .collect()
}
