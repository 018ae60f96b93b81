//! The rules grouped by strength, strongest first: what [`crate::decide`]
//! fires from, so that firing costs a few word ANDs instead of a pass over
//! every active rule.
//!
//! A ranking is made for one strength vector and kept in the robot's
//! [`crate::Scratch`], which is given new strengths when the learner changes
//! them (between episodes, not between steps); it ranks again only when they
//! differ from the ones held, bit for bit. Ranking allocates nothing: every
//! buffer has room for all rules.

use alloc::vec::Vec;
use rand::Rng;

/// The strength a rule is ranked by: a NaN counts as -∞.
#[inline]
pub(crate) fn key(strength: f64) -> f64 {
    if strength.is_nan() {
        f64::NEG_INFINITY
    } else {
        strength
    }
}

/// Whether `a` and `b` hold the same numbers, bit for bit (so a NaN equals
/// itself and -0 differs from +0).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits())
}

/// Rules of equal strength as bit sets, strongest level first.
#[derive(Clone, Debug)]
pub(crate) struct Ranking {
    /// Words per set of rules: as many as the strengths ranked need.
    words: usize,
    /// The strengths ranked (none before the first ranking).
    strengths: Vec<f64>,
    /// Level after level, `words` words each.
    levels: Vec<u64>,
    /// The number of levels.
    n_levels: usize,
    /// The rules by decreasing strength, while ranking.
    order: Vec<u32>,
    /// The number of rules there is room for.
    capacity: usize,
}

impl Ranking {
    /// An empty ranking with room for `rules` rules.
    pub fn new(rules: usize) -> Ranking {
        let words = crate::bitset::words_for(rules);
        Ranking {
            words,
            strengths: Vec::with_capacity(rules),
            levels: Vec::with_capacity(rules * words),
            n_levels: 0,
            order: Vec::with_capacity(rules),
            capacity: rules,
        }
    }

    /// The number of rules the ranking has room for.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The strengths ranked.
    pub fn strengths(&self) -> &[f64] {
        &self.strengths
    }

    /// Makes the ranking fit `strengths` (one per rule), ranking again only
    /// if they differ from the last ones.
    pub fn refresh(&mut self, strengths: &[f64]) {
        if !same_bits(&self.strengths, strengths) {
            self.rank(strengths);
        }
    }

    fn rank(&mut self, strengths: &[f64]) {
        self.words = crate::bitset::words_for(strengths.len());
        self.strengths.clear();
        self.strengths.extend_from_slice(strengths);
        self.order.clear();
        self.order.extend(0..strengths.len() as u32);
        // Keys are never NaN, so `total_cmp` orders them as `<` does, except
        // that it separates -0 from +0, which the level walk below joins.
        self.order.sort_unstable_by(|&a, &b| {
            key(strengths[b as usize]).total_cmp(&key(strengths[a as usize]))
        });
        self.levels.clear();
        self.n_levels = 0;
        let mut last = None;
        for &r in &self.order {
            let k = key(strengths[r as usize]);
            if last != Some(k) {
                self.levels.resize(self.levels.len() + self.words, 0);
                self.n_levels += 1;
                last = Some(k);
            }
            let at = self.levels.len() - self.words;
            crate::bitset::insert(&mut self.levels[at..], r as usize);
        }
    }

    /// The rule to fire among `active`: one of the strongest, drawn with
    /// `rng` when several share that strength (one `random_range` call, only
    /// then); ties are numbered in rule order. `None` when `active` is empty.
    #[inline(always)]
    pub fn fire<R: Rng + ?Sized>(&self, active: &[u64], rng: &mut R) -> Option<usize> {
        if let ([a], 1) = (active, self.words) {
            // Up to 64 rules: a level is one word.
            let level = self.levels[..self.n_levels].iter().find(|&&l| l & a != 0)?;
            let mut w = level & a;
            if w.count_ones() > 1 {
                for _ in 0..rng.random_range(0..w.count_ones() as usize) {
                    w &= w - 1;
                }
            }
            return Some(w.trailing_zeros() as usize);
        }
        let w = self.words;
        let hit = (0..self.n_levels).find(|&l| {
            let level = &self.levels[l * w..(l + 1) * w];
            level.iter().zip(active).any(|(l, a)| l & a != 0)
        })?;
        let level = &self.levels[hit * w..(hit + 1) * w];
        let ties: u32 = level
            .iter()
            .zip(active)
            .map(|(l, a)| (l & a).count_ones())
            .sum();
        let mut pick = if ties == 1 {
            0
        } else {
            rng.random_range(0..ties as usize) as u32
        };
        for (i, (l, a)) in level.iter().zip(active).enumerate() {
            let mut w = l & a;
            if pick >= w.count_ones() {
                pick -= w.count_ones();
                continue;
            }
            for _ in 0..pick {
                w &= w - 1;
            }
            return Some(i * 64 + w.trailing_zeros() as usize);
        }
        unreachable!("the level holds `ties` active rules")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Strengths with many ties, both zeros, infinities and NaNs.
    fn strength() -> impl Strategy<Value = f64> {
        prop_oneof![
            (0..8u8).prop_map(|i| f64::from(i) / 8.0),
            Just(0.0),
            Just(-0.0),
            Just(f64::NAN),
            Just(f64::NEG_INFINITY),
            Just(f64::INFINITY),
            any::<f64>(),
        ]
    }

    /// A strength vector, and active sets of its rules.
    fn case() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<u64>>)> {
        prop::collection::vec(strength(), 0..150).prop_flat_map(|strengths| {
            let n = strengths.len();
            // Dense, sparse or empty words.
            let word = prop_oneof![
                any::<u64>(),
                (any::<u64>(), any::<u64>(), any::<u64>()).prop_map(|(a, b, c)| a & b & c),
                Just(0),
            ];
            let set = prop::collection::vec(word, crate::bitset::words_for(n)).prop_map(
                move |mut set| {
                    if n % 64 != 0 {
                        set[n / 64] &= (1 << (n % 64)) - 1;
                    }
                    set
                },
            );
            (Just(strengths), prop::collection::vec(set, 1..4))
        })
    }

    proptest! {
        /// The same rule as the plain pass over the active set, and the RNG
        /// left in the same state, for strengths ranked again or kept.
        #[test]
        fn fires_as_the_plain_pass_does(
            cases in prop::collection::vec(case(), 1..5),
            seed in any::<u64>(),
        ) {
            let mut ranking = Ranking::new(150);
            for (strengths, actives) in &cases {
                for active in actives {
                    ranking.refresh(strengths);
                    let mut r1 = ChaCha8Rng::seed_from_u64(seed);
                    let mut r2 = r1.clone();
                    prop_assert_eq!(
                        ranking.fire(active, &mut r1),
                        crate::engine::fire(strengths, active, &mut r2)
                    );
                    prop_assert_eq!(r1, r2);
                }
            }
        }
    }

    /// A difference anywhere, even of the sign of a zero or between NaNs,
    /// is seen; equal bits are equal.
    #[test]
    fn same_bits_sees_every_position() {
        for n in [0u32, 3, 8, 13, 64, 67] {
            let a: Vec<f64> = (0..n).map(|i| f64::from(i) / 8.0).collect();
            assert!(same_bits(&a, &a.clone()));
            if let Some((_, shorter)) = a.split_last() {
                assert!(!same_bits(&a, shorter));
            }
            for i in 0..a.len() {
                for other in [0.3, -a[i], f64::NAN] {
                    let mut b = a.clone();
                    b[i] = other;
                    assert!(!same_bits(&a, &b), "n {n}, position {i}, {other}");
                }
            }
        }
        let nan = f64::from_bits(f64::NAN.to_bits() | 1);
        assert!(!same_bits(&[f64::NAN], &[nan]));
        assert!(same_bits(&[f64::NAN], &[f64::NAN]));
    }

    #[test]
    fn levels_join_equal_strengths_strongest_first() {
        let mut ranking = Ranking::new(5);
        ranking.refresh(&[0.5, -0.0, f64::NAN, 0.0, 0.5]);
        assert_eq!(ranking.levels, vec![0b10001, 0b01010, 0b00100]);
        ranking.refresh(&[0.5, -0.0, f64::NAN, 0.0, 0.75]);
        assert_eq!(ranking.levels, vec![0b10000, 0b00001, 0b01010, 0b00100]);
    }
}
