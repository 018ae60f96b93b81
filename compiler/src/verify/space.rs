//! The state space, cut into classes that every test treats alike: a few
//! representative values per feature, and the kinds of track (one per set
//! of groups a track can satisfy).

use std::collections::HashMap;

use srm_runtime::bitset;

use crate::cond::{Conj, ValueSet};
use crate::vocab::{Feature, FeatureType};

use super::{Budget, OutOfBudget};

/// Values of a feature, one per class of its declared values that each of
/// `sets` either admits whole or not at all, in ascending order: of a class,
/// the value tried nearest the middle of the declared range, so that a
/// counterexample reads naturally (`Bearing = 0` where it does not matter).
pub(super) fn representatives(ty: &FeatureType, sets: &[ValueSet]) -> Vec<f64> {
    let candidates: Vec<f64> = match *ty {
        FeatureType::Bool | FeatureType::Enum(_) => (0..ty.cardinality().unwrap_or(0))
            .map(|v| v as f64)
            .collect(),
        FeatureType::Int { lo, hi } => {
            let p = points(sets, lo, hi);
            let mut c: Vec<f64> = p
                .windows(2)
                .map(|w| ((w[0] + w[1]) / 2.0).floor())
                .collect();
            for p in p {
                c.extend([p.floor(), p.ceil(), p.floor() + 1.0, p.ceil() - 1.0]);
            }
            c.retain(|v| (lo..=hi).contains(v));
            c
        }
        FeatureType::Real { lo, hi } => {
            let p = points(sets, lo, hi);
            let mids = p.windows(2).map(|w| round_between(w[0], w[1]));
            let mut c: Vec<f64> = p.iter().copied().chain(mids).collect();
            c.retain(|v| (lo..=hi).contains(v));
            c
        }
    };
    let middle = ty.range().map_or(0.0, |(lo, hi)| lo + (hi - lo) / 2.0);
    let mut best: HashMap<Vec<bool>, f64> = HashMap::new();
    for v in candidates {
        let class = sets.iter().map(|s| s.contains(v)).collect();
        let kept = best.entry(class).or_insert(v);
        if (v - middle).abs() < (*kept - middle).abs() {
            *kept = v;
        }
    }
    let mut values: Vec<f64> = best.into_values().collect();
    values.sort_by(f64::total_cmp);
    values
}

/// A value strictly between `a < b`, near the middle, with as few decimals
/// as will do (`2` between 0.8 and 4); the middle itself when no shorter
/// one is, or `a` when there is no value between.
fn round_between(a: f64, b: f64) -> f64 {
    let middle = a + (b - a) / 2.0;
    (0..16)
        .map(|d| {
            let scale = 10f64.powi(d);
            (middle * scale).round() / scale
        })
        .find(|&v| a < v && v < b)
        .unwrap_or(middle)
}

/// The declared bounds and every finite end point of `sets` inside them,
/// sorted and without repeats.
fn points(sets: &[ValueSet], lo: f64, hi: f64) -> Vec<f64> {
    let mut p = vec![lo, hi];
    for s in sets {
        if let ValueSet::Range(i) = s {
            p.extend([i.lo, i.hi].into_iter().filter(|v| (lo..=hi).contains(v)));
        }
    }
    p.sort_by(f64::total_cmp);
    p.dedup();
    p
}

/// The value sets that `conjs` test `feature` with.
pub(super) fn sets_of<'c>(conjs: impl Iterator<Item = &'c Conj>, feature: usize) -> Vec<ValueSet> {
    conjs
        .filter_map(|c| c.test(feature).map(|t| t.set))
        .collect()
}

/// A kind of track: the groups a track of it satisfies, and the attribute
/// values of one such track.
#[derive(Clone, Debug)]
pub(super) struct TrackKind {
    /// Bit `g` set: the track satisfies group `g`'s conjunction.
    pub sat: Vec<u64>,
    pub values: Vec<f64>,
}

/// Every kind of track over the groups `groups` (conjunctions of track
/// attribute tests), found attribute by attribute: partial tracks that
/// satisfy the same groups so far are one, since later attributes treat them
/// alike.
pub(super) fn track_kinds(
    attrs: &[Feature],
    groups: &[&Conj],
    budget: &mut Budget,
) -> Result<Vec<TrackKind>, OutOfBudget> {
    let mut kinds = vec![TrackKind {
        sat: bitset::full(groups.len()),
        values: Vec::new(),
    }];
    for (a, attr) in attrs.iter().enumerate() {
        let sets = sets_of(groups.iter().copied(), a);
        let reps: Vec<(f64, Vec<u64>)> = representatives(&attr.ty, &sets)
            .into_iter()
            .map(|v| {
                let mut sat = vec![0; bitset::words_for(groups.len())];
                for (g, conj) in groups.iter().enumerate() {
                    if conj.test(a).is_none_or(|t| t.set.contains(v)) {
                        bitset::insert(&mut sat, g);
                    }
                }
                (v, sat)
            })
            .collect();
        let mut next: HashMap<Vec<u64>, Vec<f64>> = HashMap::new();
        let mut order = Vec::new();
        let mut sat = vec![0; bitset::words_for(groups.len())];
        for kind in &kinds {
            for (v, rep_sat) in &reps {
                budget.spend(1)?;
                sat.copy_from_slice(&kind.sat);
                bitset::and_assign(&mut sat, rep_sat);
                if !next.contains_key(sat.as_slice()) {
                    order.push(sat.clone());
                    let mut values = kind.values.clone();
                    values.push(*v);
                    next.insert(sat.clone(), values);
                }
            }
        }
        kinds = order
            .into_iter()
            .map(|sat| {
                let values = next.remove(&sat).expect("every key was inserted");
                TrackKind { sat, values }
            })
            .collect();
    }
    Ok(kinds)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cond::tests::range;

    #[test]
    fn a_real_gets_a_value_per_point_and_per_gap() {
        let ty = FeatureType::Real { lo: 0.0, hi: 4.0 };
        let sets = [range(0.0, true, 2.5, false), range(1.0, true, 4.0, true)];
        // [0, 1), [1, 2.5), [2.5, 4]: the value tried nearest 2 of each
        assert_eq!(representatives(&ty, &sets), vec![0.5, 2.0, 2.5]);
        assert_eq!(round_between(0.8, 4.0), 2.0);
        assert_eq!(round_between(0.0, 0.8), 0.4);
        assert_eq!(round_between(1.0, 1.0 + f64::EPSILON), 1.0);
        let open = [range(1.0, false, 2.0, false)];
        // outside (1, 2), inside
        assert_eq!(representatives(&ty, &open), vec![1.5, 2.0]);
    }

    #[test]
    fn an_int_gets_integers_only() {
        let ty = FeatureType::Int { lo: 0.0, hi: 32.0 };
        let sets = [range(1.0, true, 32.0, true), range(0.0, true, 3.0, true)];
        // 0, [1, 3], [4, 32]
        assert_eq!(representatives(&ty, &sets), vec![0.0, 3.0, 17.0]);
    }

    #[test]
    fn enums_get_one_value_per_class() {
        let ty = FeatureType::Enum(vec!["A".into(), "B".into(), "C".into()]);
        assert_eq!(
            representatives(&ty, &[ValueSet::Members(0b011)]),
            vec![0.0, 2.0]
        );
        assert_eq!(representatives(&ty, &[]).len(), 1);
    }
}
