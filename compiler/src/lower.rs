//! Checked rules to the runtime's decision-table program.
//!
//! The normal form maps one to one onto the runtime's rule specs: each
//! rule's own tests, its track groups in order, and its witness group. The
//! runtime builds the table (per feature, the cells between the end points
//! of all tests, and a bit set per cell) and validates it; the vocabulary's
//! names go into the program for disassembly and traces.

use srm_runtime::{
    ActionInfo, FeatureInfo, GroupSpec, Program, RuleSpec, Set, Signature, TestSpec,
};

use crate::cond::{CheckedRule, Conj, ValueSet};
use crate::vocab::{Feature, Vocabulary};

/// Compiles checked rules (in order: rule `i` of the program is `rules[i]`).
///
/// # Panics
/// If a rule was not checked against `vocab` (an id out of range, or a test
/// of the wrong kind): the checker never produces such a rule.
pub fn lower(rules: &[CheckedRule], vocab: &Vocabulary) -> Program {
    let specs: Vec<RuleSpec> = rules.iter().map(|r| spec(r, vocab)).collect();
    Program::build(vocab.hash(), signature(vocab), &specs)
        .unwrap_or_else(|e| panic!("checked rules always lower: {e}"))
}

/// The names of `vocab` that a program keeps.
pub fn signature(vocab: &Vocabulary) -> Signature {
    let feature = |f: &Feature| FeatureInfo {
        name: f.name.clone(),
        values: f.ty.value_names().into_iter().map(String::from).collect(),
    };
    Signature {
        sensors: vocab.sensors.iter().map(feature).collect(),
        track_attrs: vocab.tracks.iter().map(feature).collect(),
        actions: vocab
            .actions
            .iter()
            .map(|a| ActionInfo {
                name: a.name.clone(),
                params: a.params.iter().map(|p| p.name.clone()).collect(),
            })
            .collect(),
    }
}

fn spec(rule: &CheckedRule, vocab: &Vocabulary) -> RuleSpec {
    RuleSpec {
        name: rule.name.clone(),
        strength: rule.strength,
        action: rule.action,
        params: rule.params.clone(),
        own: tests(&rule.condition.own, &vocab.sensors),
        groups: rule
            .condition
            .groups
            .iter()
            .map(|g| GroupSpec {
                negated: g.negated,
                tests: tests(&g.conj, &vocab.tracks),
            })
            .collect(),
        witness: rule.witness,
    }
}

/// The tests of `conj` on `features`, number tests widened to readings
/// beyond the declared range ([`crate::vocab::FeatureType::widen_to_readings`]).
fn tests(conj: &Conj, features: &[Feature]) -> Vec<TestSpec> {
    conj.tests
        .iter()
        .map(|t| TestSpec {
            feature: t.feature,
            set: match t.set {
                ValueSet::Range(i) => {
                    let i = features[t.feature].ty.widen_to_readings(i);
                    Set::Range {
                        lo: i.lo,
                        lo_closed: i.lo_closed,
                        hi: i.hi,
                        hi_closed: i.hi_closed,
                    }
                }
                ValueSet::Members(m) => Set::Members(m),
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{check_source, standard_vocabulary};

    /// A reading beyond the declared range is judged as the nearest bound:
    /// more than 32 tracks still make `No_of_tracks > 0` hold, a 4.2 m track
    /// counts as 4 m, a -1 m one as 0 m.
    #[test]
    fn readings_beyond_the_declared_range_count_as_its_bound() {
        let src = "RULE Many (strength = 0.5) IF No_of_tracks > 0 THEN Action = ConsumeTarget\n\
                   RULE Far (strength = 0.5) IF EXIST (Range = [3, 4]) THEN Action = ConsumeTarget\n\
                   RULE Near (strength = 0.5) IF EXIST (Range < 4) THEN Action = ConsumeTarget\n\
                   RULE Past (strength = 0.5) IF EXIST (Range > 4) THEN Action = ConsumeTarget\n";
        let (_, checked) = check_source(src, &|_| Err("no files".into()));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let p = lower(&checked.rules, &standard_vocabulary());
        let mut scratch = srm_runtime::Scratch::new(&p);
        let active = |tracks: f64, range: f64, scratch: &mut srm_runtime::Scratch| {
            let mut view = srm_runtime::Percept::new(3, 4, 1);
            view.sensors = vec![0.0, 0.0, tracks];
            view.push_track(&[range, 0.0, 0.0, 1.0]);
            srm_runtime::match_rules(&p, &view, scratch);
            let names: Vec<&str> = scratch.active_rules().map(|r| p.rule_name(r)).collect();
            names.join(" ")
        };
        assert_eq!(active(40.0, 4.2, &mut scratch), "Many Far");
        assert_eq!(
            active(f64::INFINITY, f64::INFINITY, &mut scratch),
            "Many Far"
        );
        assert_eq!(active(0.0, -1.0, &mut scratch), "Near");
        assert_eq!(active(-3.0, 3.5, &mut scratch), "Far Near");
    }

    #[test]
    fn the_paper_rule_lowers_and_reads_back() {
        let src = include_str!("../../examples/paper_rule.srm");
        let (_, checked) = check_source(src, &|_| Err("no files".into()));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let vocab = standard_vocabulary();
        let p = lower(&checked.rules, &vocab);
        assert_eq!(p.n_rules(), 1);
        assert_eq!(p.rule_name(0), "AvdFrontRobot");
        assert_eq!(p.action(0), vocab.action("TurnLeft").unwrap());
        assert_eq!(p.params(0), &[0.0, 30.0]);
        assert_eq!(p.strengths(), &[0.85]);
        assert_eq!(p.vocab_hash(), vocab.hash());
        assert_eq!((p.n_sensors(), p.n_track_attrs()), (3, 4));
        assert_eq!(p.witness_group(0), Some(0));
        let back = Program::from_bytes(&p.to_bytes(), Some(vocab.hash())).unwrap();
        assert_eq!(back, p);
    }
}
