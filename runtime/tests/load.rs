//! Loading: every damaged file is a clear error, never a panic; whatever
//! loads runs without a panic.

mod common;

use common::*;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_runtime::program::{FORMAT_VERSION, HEADER_LEN};
use srm_runtime::{LoadError, Program, Scratch, decide, hash};

const VOCAB: u64 = 0x5eed;

fn program(seed: u64, n: usize) -> Program {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rules: Vec<_> = (0..n)
        .map(|i| random_rule(&mut rng, format!("Rule{i}")))
        .collect();
    Program::build(VOCAB, signature(), &rules).unwrap()
}

/// Rewrites the header's length and checksum to fit the payload, so that
/// the payload's own validation is what a damaged file meets.
fn reseal(bytes: &mut [u8]) {
    let payload_len = (bytes.len() - HEADER_LEN) as u64;
    let sum = hash(&bytes[HEADER_LEN..]);
    bytes[16..24].copy_from_slice(&payload_len.to_le_bytes());
    bytes[24..32].copy_from_slice(&sum.to_le_bytes());
}

/// Runs a loaded program on random percepts: it must not panic, and its
/// active sets hold only rules that exist.
fn exercise(p: &Program, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = Scratch::new(p);
    for _ in 0..10 {
        let tracks = rng.random_range(0..6);
        let view = random_percept(&mut rng, tracks);
        let d = decide(p, &view, &mut rng, &mut s);
        assert!(s.active_rules().all(|r| r < p.n_rules()));
        if let Some(d) = d {
            assert!(s.is_active(d.rule) && d.witness.is_none_or(|w| w < tracks));
        }
    }
}

#[test]
fn programs_round_trip_through_bytes_and_serde() {
    for n in [0, 1, 5, 64, 65, 200] {
        let p = program(n as u64, n);
        let bytes = p.to_bytes();
        assert_eq!(&bytes[..4], b"SRMB");
        let back = Program::from_bytes(&bytes, Some(VOCAB)).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.n_rules(), n);
        // Serde (here postcard) validates too: `Program` deserializes via its table.
        let via_serde: Program = postcard::from_bytes(&postcard::to_allocvec(&p).unwrap()).unwrap();
        assert_eq!(via_serde, p);
        exercise(&back, 1);
    }
}

#[test]
fn header_damage_has_a_clear_error() {
    let bytes = program(3, 10).to_bytes();
    let load = |b: &[u8], v| Program::from_bytes(b, v).unwrap_err();

    assert_eq!(load(b"", None), LoadError::TooShort { len: 0 });
    assert_eq!(load(b"SRM", None), LoadError::TooShort { len: 3 });
    assert_eq!(load(b"PK\x03\x04 some zip file", None), LoadError::BadMagic);
    assert_eq!(load(&bytes[..20], None), LoadError::TooShort { len: 20 });

    let mut v2 = bytes.clone();
    v2[4..8].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let e = load(&v2, None);
    assert_eq!(
        e,
        LoadError::Version {
            found: FORMAT_VERSION + 1,
            supported: FORMAT_VERSION
        }
    );
    assert!(e.to_string().contains("rebuild it with `srmc build`"));
    assert_eq!(e.bytes(v2.len()), 4..8);

    let e = load(&bytes, Some(VOCAB + 1));
    assert_eq!(
        e,
        LoadError::Vocabulary {
            found: VOCAB,
            expected: VOCAB + 1
        }
    );
    assert!(e.to_string().contains("another vocabulary"), "{e}");
    assert_eq!(e.bytes(bytes.len()), 8..16);

    let payload = (bytes.len() - HEADER_LEN) as u64;
    let e = load(&bytes[..bytes.len() - 7], None);
    assert_eq!(
        e,
        LoadError::Truncated {
            expected: payload,
            found: payload as usize - 7
        }
    );
    assert_eq!(
        e.to_string(),
        format!(
            "the program is truncated: the header announces {payload} payload bytes, the file holds {}",
            payload - 7
        )
    );
    assert_eq!(e.bytes(bytes.len() - 7), 16..24);

    let mut longer = bytes.clone();
    longer.extend_from_slice(b"xyz");
    assert_eq!(load(&longer, None), LoadError::TrailingBytes { extra: 3 });
    assert_eq!(
        load(&longer, None).bytes(longer.len()),
        bytes.len()..longer.len()
    );

    let mut flipped = bytes.clone();
    *flipped.last_mut().unwrap() ^= 0x40;
    assert!(matches!(load(&flipped, None), LoadError::Checksum { .. }));
    assert_eq!(load(&flipped, None).bytes(flipped.len()), 24..32);
    assert_eq!(load(b"PK\x03", None).bytes(3), 0..3);
    assert!(
        load(&flipped, None)
            .to_string()
            .starts_with("the program is corrupted: the payload checksum")
    );
}

#[test]
fn every_truncation_is_refused() {
    let bytes = program(4, 20).to_bytes();
    for len in 0..bytes.len() {
        assert!(
            Program::from_bytes(&bytes[..len], None).is_err(),
            "{len} bytes loaded"
        );
        // Resealed, the cut payload must still be refused or be a valid program.
        if len >= HEADER_LEN {
            let mut cut = bytes[..len].to_vec();
            reseal(&mut cut);
            if let Ok(p) = Program::from_bytes(&cut, None) {
                exercise(&p, len as u64);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random bytes: an error, never a panic.
    #[test]
    fn random_bytes_do_not_load(mut bytes in proptest::collection::vec(any::<u8>(), 0..400), magic: bool) {
        if magic && bytes.len() >= 8 {
            bytes[..4].copy_from_slice(b"SRMB");
            bytes[4..8].copy_from_slice(&FORMAT_VERSION.to_le_bytes());
        }
        if bytes.len() >= HEADER_LEN {
            reseal(&mut bytes);
        }
        match Program::from_bytes(&bytes, None) {
            Ok(p) => exercise(&p, 0),
            Err(e) => {
                // The error names bytes of the file.
                let at = e.bytes(bytes.len());
                prop_assert!(at.start <= at.end && at.end <= bytes.len(), "{at:?}");
            }
        }
    }

    /// A valid program with bytes of its payload overwritten and the
    /// checksum fixed up: the payload validation either refuses it or the
    /// result runs safely.
    #[test]
    fn corrupted_payloads_are_refused_or_safe(
        seed in 0u64..1000,
        n in 0usize..80,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
    ) {
        let mut bytes = program(seed, n).to_bytes();
        let payload = bytes.len() - HEADER_LEN;
        for (at, value) in edits {
            bytes[HEADER_LEN + at.index(payload)] = value;
        }
        reseal(&mut bytes);
        match Program::from_bytes(&bytes, None) {
            Ok(p) => exercise(&p, seed),
            Err(e) => {
                prop_assert!(!e.to_string().is_empty());
                prop_assert!(e.bytes(bytes.len()).end <= bytes.len());
            }
        }
    }
}
