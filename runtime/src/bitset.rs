//! Bit sets as slices of 64-bit words: bit `i` lives in word `i / 64` at
//! position `i % 64`. The engine keeps its sets in [`crate::Scratch`] and
//! works on them in place, so nothing here allocates.

use alloc::{vec, vec::Vec};

/// The number of words that hold `bits` bits.
pub const fn words_for(bits: usize) -> usize {
    bits.div_ceil(64)
}

/// Whether bit `i` is set.
#[inline]
pub fn contains(set: &[u64], i: usize) -> bool {
    set[i / 64] & (1 << (i % 64)) != 0
}

/// Sets bit `i`.
#[inline]
pub fn insert(set: &mut [u64], i: usize) {
    set[i / 64] |= 1 << (i % 64);
}

/// The number of bits set.
pub fn count(set: &[u64]) -> usize {
    set.iter().map(|w| w.count_ones() as usize).sum()
}

/// Whether no bit is set.
#[inline]
pub fn is_empty(set: &[u64]) -> bool {
    set.iter().all(|&w| w == 0)
}

/// `set &= other`, word by word.
#[inline]
pub fn and_assign(set: &mut [u64], other: &[u64]) {
    for (a, b) in set.iter_mut().zip(other) {
        *a &= b;
    }
}

/// The indices of the bits set, ascending.
pub fn ones(set: &[u64]) -> impl Iterator<Item = usize> + '_ {
    set.iter().enumerate().flat_map(|(i, &word)| {
        let mut w = word;
        core::iter::from_fn(move || {
            (w != 0).then(|| {
                let bit = w.trailing_zeros() as usize;
                w &= w - 1;
                i * 64 + bit
            })
        })
    })
}

/// The 64 bits of `set` from bit `at` on; bits past its end read as 0.
#[inline]
pub fn word_at(set: &[u64], at: usize) -> u64 {
    let (i, shift) = (at / 64, at % 64);
    let low = set.get(i).map_or(0, |w| w >> shift);
    let high = match shift {
        0 => 0,
        _ => set.get(i + 1).map_or(0, |w| w << (64 - shift)),
    };
    low | high
}

/// ORs `word` into the 64 bits of `set` from bit `at` on; bits that would
/// fall past its end are dropped.
#[inline]
pub fn or_word_at(set: &mut [u64], at: usize, word: u64) {
    let (i, shift) = (at / 64, at % 64);
    if let Some(w) = set.get_mut(i) {
        *w |= word << shift;
    }
    if let (1.., Some(w)) = (shift, set.get_mut(i + 1)) {
        *w |= word >> (64 - shift);
    }
}

/// A set of `n` bits, all set (the padding bits of the last word clear).
pub fn full(n: usize) -> Vec<u64> {
    let mut set = vec![0; words_for(n)];
    for i in 0..n {
        insert(&mut set, i);
    }
    set
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ones_lists_bits_across_words() {
        let mut s = vec![0; 3];
        for i in [0, 5, 63, 64, 130] {
            insert(&mut s, i);
        }
        assert_eq!(ones(&s).collect::<Vec<_>>(), vec![0, 5, 63, 64, 130]);
        assert_eq!(count(&s), 5);
        assert!(contains(&s, 63) && !contains(&s, 62));
    }

    #[test]
    fn words_read_and_written_at_any_bit() {
        let mut s = vec![0; 2];
        or_word_at(&mut s, 40, 0xff);
        assert_eq!(s, vec![0xff << 40, 0]);
        or_word_at(&mut s, 60, 0xff);
        assert_eq!(s, vec![(0xff << 40) | (0xf << 60), 0xf]);
        assert_eq!(word_at(&s, 60), 0xff);
        assert_eq!(word_at(&s, 40), 0x0ff0_00ff);
        assert_eq!(word_at(&s, 64), 0xf);
        assert_eq!(word_at(&s, 128), 0);
        or_word_at(&mut s, 120, u64::MAX);
        assert_eq!(s[1], 0xff00_0000_0000_000f);
    }

    #[test]
    fn full_leaves_padding_clear() {
        let s = full(65);
        assert_eq!(s, vec![u64::MAX, 1]);
        assert_eq!(count(&full(0)), 0);
    }
}
