//! The rule engine a robot runs: a compact decision-table bytecode and a tiny
//! interpreter for it. It depends on neither the compiler nor the simulator,
//! does no I/O, and allocates nothing per decision.
//!
//! - [`program`]: a compiled rulebase and its file format;
//! - [`build`]: compiling rules in normal form into the table;
//! - [`load`]: reading and validating a program file;
//! - [`engine`]: matching, firing and the witness ([`decide`]);
//! - [`disasm`]: a program as a readable table;
//! - `scan`: the track scan, which track groups some track satisfies;
//! - `ranking`: the rules by strength, which [`decide`] fires from;
//! - [`percept`]: what a robot perceives, laid out for the engine;
//! - [`bitset`]: the word-slice bit sets the engine computes with.

pub mod bitset;
pub mod build;
mod column;
pub mod disasm;
pub mod engine;
pub mod load;
pub mod percept;
pub mod program;
mod ranking;
mod scan;

pub use build::{GroupSpec, RuleSpec, Set, TestSpec};
pub use engine::{Decision, Scratch, decide, fire, match_rules, witness};
pub use load::LoadError;
pub use percept::Percept;
pub use program::{ActionInfo, FeatureInfo, Program, Signature};

/// The hash used for vocabulary fingerprints and file checksums (XXH3, 64 bits).
pub fn hash(bytes: &[u8]) -> u64 {
    xxhash_rust::xxh3::xxh3_64(bytes)
}
