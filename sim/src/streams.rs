//! Random streams. Every stream is a `ChaCha8Rng` keyed by (seed, episode,
//! robot, purpose), never by a clock or a global: the same seed replays the
//! same episode, whatever else runs, in whatever order or thread.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a stream is for, so that turning noise on does not change the
/// decisions' tie breaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// The rule engine's tie breaks (the controller's RNG).
    Decide = 0,
    /// The noise model.
    Noise = 1,
    /// The experience pool's sampling (robot 0).
    Experience = 2,
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The stream for `robot`'s `purpose` in episode `episode` of seed `seed`.
pub fn stream(seed: u64, episode: u64, robot: usize, purpose: Purpose) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    let words = [seed, episode, robot as u64, purpose as u64];
    let mut h = 0u64;
    for (k, w) in words.iter().enumerate() {
        h = splitmix(h ^ w);
        key[k * 8..k * 8 + 8].copy_from_slice(&h.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_differ_by_every_part_of_their_key_and_replay_exactly() {
        let first = |s: u64, e: u64, r: usize, p: Purpose| stream(s, e, r, p).random::<u64>();
        let base = first(1, 2, 3, Purpose::Decide);
        assert_eq!(base, first(1, 2, 3, Purpose::Decide));
        for other in [
            first(2, 2, 3, Purpose::Decide),
            first(1, 3, 3, Purpose::Decide),
            first(1, 2, 4, Purpose::Decide),
            first(1, 2, 3, Purpose::Noise),
            first(2, 1, 3, Purpose::Decide),
        ] {
            assert_ne!(base, other);
        }
    }
}
