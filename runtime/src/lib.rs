//! The rule engine a robot runs: a compact decision-table bytecode and a tiny
//! interpreter for it. It depends on neither the compiler nor the simulator,
//! does no I/O, and allocates nothing per decision.

pub mod percept;

pub use percept::Percept;

/// The hash used for vocabulary fingerprints and file checksums (XXH3, 64 bits).
pub fn hash(bytes: &[u8]) -> u64 {
    xxhash_rust::xxh3::xxh3_64(bytes)
}
