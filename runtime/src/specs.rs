//! A program's rules read back from its decision table: the inverse of
//! [`Program::build`], so that the rules a robot runs can be printed,
//! checked, proved and compared as rules (`srmc disasm --rules`).
//!
//! Each test is what the cells whose bit the rule (or group) sets admit, so
//! it says what the engine does, whatever the file was built from. A table
//! built from rule specs always reads back; one whose bits no single range
//! or value set can say (a range with a hole, made by another tool) does
//! not, and the error names the rule and the feature. NaN's cell is not
//! read: no test admits NaN, but one left out does (see the `column` module),
//! and a spec cannot say otherwise.

use crate::build::{GroupSpec, RuleSpec, Set, TestSpec};
use crate::column::{Admitted, Column};
use crate::program::{FeatureInfo, Program};
use alloc::{format, string::String, string::ToString, vec::Vec};

impl Program {
    /// The rules as specs, in program order, with the strengths compiled in;
    /// built again they decide as this program does. An error names the
    /// first test no spec can say.
    pub fn rule_specs(&self) -> Result<Vec<RuleSpec>, String> {
        let t = &self.table;
        let sig = &t.signature;
        (t.rules.iter().enumerate())
            .map(|(r, rule)| {
                let fail = |feature: &FeatureInfo, why: String| {
                    format!("rule `{}`: its test of `{}` {why}", rule.name, feature.name)
                };
                let own = tests(&t.own, &sig.sensors, r).map_err(|(f, why)| fail(f, why))?;
                let groups = (rule.groups.iter().enumerate())
                    .map(|(k, &negated)| {
                        let bit = self.groups.bit(r, k);
                        let tests = tests(&t.track, &sig.track_attrs, bit)
                            .map_err(|(f, why)| fail(f, why))?;
                        Ok(GroupSpec { negated, tests })
                    })
                    .collect::<Result<_, String>>()?;
                Ok(RuleSpec {
                    name: rule.name.clone(),
                    strength: t.strengths[r],
                    action: rule.action as usize,
                    params: rule.params.clone(),
                    own,
                    groups,
                    witness: rule.witness.map(|w| w as usize),
                })
            })
            .collect()
    }
}

/// The tests owner `bit` makes in `columns`, by feature id; the feature and
/// the reason for a test no spec can say.
fn tests<'f>(
    columns: &[Column],
    features: &'f [FeatureInfo],
    bit: usize,
) -> Result<Vec<TestSpec>, (&'f FeatureInfo, String)> {
    let mut out = Vec::new();
    for c in columns {
        let feature = c.feature as usize;
        let info = &features[feature];
        let set = match c.admitted(bit) {
            Admitted::All => continue,
            Admitted::Members(m) => {
                if info.values.len() > 64
                    && (64..info.values.len()).any(|i| admits_value(c, bit, i))
                {
                    return Err((info, "admits a value beyond the 64th".to_string()));
                }
                Set::Members(m)
            }
            Admitted::Ranges(runs) => match runs.as_slice() {
                [] => Set::Range {
                    lo: 1.0,
                    lo_closed: true,
                    hi: 0.0,
                    hi_closed: true,
                },
                [one] => *one,
                _ => {
                    return Err((
                        info,
                        format!("admits {} separate ranges, not one", runs.len()),
                    ));
                }
            },
        };
        out.push(TestSpec { feature, set });
    }
    Ok(out)
}

/// Whether owner `bit` admits value index `i` of column `c`.
fn admits_value(c: &Column, bit: usize, i: usize) -> bool {
    crate::bitset::contains(c.cell_bits(i), bit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program::{ActionInfo, Signature};

    fn signature() -> Signature {
        let feature = |name: &str, values: &[&str]| FeatureInfo {
            name: name.into(),
            values: values.iter().map(|v| v.to_string()).collect(),
        };
        Signature {
            sensors: vec![feature("Stall", &["false", "true"]), feature("Count", &[])],
            track_attrs: vec![feature("Range", &[]), feature("Kind", &["A", "B", "C"])],
            actions: vec![ActionInfo {
                name: "Go".into(),
                params: vec!["Speed".into()],
            }],
        }
    }

    fn range(lo: f64, lo_closed: bool, hi: f64, hi_closed: bool) -> Set {
        Set::Range {
            lo,
            lo_closed,
            hi,
            hi_closed,
        }
    }

    #[test]
    fn built_rules_read_back_as_built() {
        let rules = vec![
            RuleSpec {
                name: "Near".into(),
                strength: 0.75,
                action: 0,
                params: vec![0.3],
                own: vec![TestSpec {
                    feature: 1,
                    set: range(f64::NEG_INFINITY, true, 2.0, false),
                }],
                groups: vec![
                    GroupSpec {
                        negated: false,
                        tests: vec![
                            TestSpec {
                                feature: 0,
                                set: range(0.5, false, 1.5, true),
                            },
                            TestSpec {
                                feature: 1,
                                set: Set::Members(0b101),
                            },
                        ],
                    },
                    GroupSpec {
                        negated: true,
                        tests: vec![TestSpec {
                            feature: 0,
                            set: range(1.0, true, 1.0, true),
                        }],
                    },
                ],
                witness: Some(0),
            },
            RuleSpec {
                name: "Stalled".into(),
                strength: 0.5,
                action: 0,
                params: vec![0.0],
                own: vec![TestSpec {
                    feature: 0,
                    set: Set::Members(0b10),
                }],
                groups: vec![GroupSpec {
                    negated: false,
                    tests: vec![],
                }],
                witness: Some(0),
            },
        ];
        let p = Program::build(1, signature(), &rules).unwrap();
        assert_eq!(p.rule_specs().unwrap(), rules);
    }

    /// A rule `name` of one test of `Count`.
    fn counting(name: &str, set: Set) -> Vec<RuleSpec> {
        vec![RuleSpec {
            name: name.into(),
            strength: 0.5,
            action: 0,
            params: vec![0.0],
            own: vec![TestSpec { feature: 1, set }],
            groups: vec![],
            witness: None,
        }]
    }

    #[test]
    fn a_test_that_admits_nothing_reads_back_as_an_empty_range() {
        let rules = counting("Never", range(3.0, true, 2.0, true));
        let p = Program::build(1, signature(), &rules).unwrap();
        let back = p.rule_specs().unwrap();
        let Set::Range { lo, hi, .. } = back[0].own[0].set else {
            panic!("{back:?}")
        };
        assert!(lo > hi, "{back:?}");
    }

    #[test]
    fn a_range_with_a_hole_is_named() {
        let rules = counting("Holey", range(0.0, true, 4.0, true));
        let mut p = Program::build(1, signature(), &rules).unwrap();
        // Clear the rule's bit in the cell of the open interval (0, 4): a
        // table `Program::build` never makes.
        p.table.own[0].cell_bits_mut(2)[0] = 0;
        assert_eq!(
            p.rule_specs().unwrap_err(),
            "rule `Holey`: its test of `Count` admits 2 separate ranges, not one"
        );
    }
}
