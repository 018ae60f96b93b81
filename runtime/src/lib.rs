//! The rule engine a robot runs: a compact decision-table bytecode and a tiny
//! interpreter for it. It depends on neither the compiler nor the simulator,
//! does no I/O, and allocates nothing per decision. It is `no_std`: it
//! needs a heap (`alloc`) and nothing of an operating system, so it runs on
//! a microcontroller too.
//!
//! - [`program`]: a compiled rulebase and its file format;
//! - [`build`]: compiling rules in normal form into the table;
//! - [`load`]: reading and validating a program file;
//! - [`engine`]: matching, firing and the witness ([`decide`]);
//! - [`disasm`]: a program as a readable table;
//! - [`specs`]: a program's rules read back from its table;
//! - `scan`: the track scan, which track groups some track satisfies;
//! - `ranking`: the rules by strength, which [`decide`] fires from;
//! - [`percept`]: what a robot perceives, laid out for the engine;
//! - [`record`]: a decision and its percept as a JSON line, for `srmc replay`;
//! - [`bitset`]: the word-slice bit sets the engine computes with.
//!
//! # On a robot
//!
//! A robot links this crate alone. It loads the rulebase that `srmc build
//! rules.srm -o rules.srmb` compiled, binds its sensors to the vocabulary's
//! ids by name (so a rulebase compiled against another vocabulary fails at
//! start, not in the field), keeps one [`Percept`] and one [`Scratch`], and
//! at each control step refills the percept, in the vocabulary's units,
//! and decides. Readings beyond a declared range count as its nearest bound.
//! The scratch fires by the strengths compiled into the program; a robot
//! that keeps learning gives it new ones with [`Scratch::set_strengths`].
//! To check other rules later against what the robot met, it can record
//! each decision with its percept as a JSON line ([`record::write_line`],
//! into any [`core::fmt::Write`], allocating nothing), which `srmc replay`
//! runs other rules on.
//!
//! A firmware without files compiles the program in, `static RULES: &[u8] =
//! include_bytes!("rules.srmb");`, and loads it from there; the crate needs
//! only a global allocator of the firmware's (it is `no_std`; `libsrm`,
//! the C interface, built without its `std` feature, brings one over C's
//! heap).
//!
//! ```
//! # use srm_runtime::*;
//! # fn compiled() -> Vec<u8> {
//! #     let feature = |name: &str, values: &[&str]| FeatureInfo {
//! #         name: name.into(),
//! #         values: values.iter().map(|v| v.to_string()).collect(),
//! #     };
//! #     let action = |name: &str| ActionInfo { name: name.into(), params: vec!["Speed".into()] };
//! #     let signature = Signature {
//! #         sensors: vec![feature("Stall", &["false", "true"])],
//! #         track_attrs: vec![feature("Range", &[]), feature("Identity", &["Robot", "Target"])],
//! #         actions: vec![action("ApproachTarget"), action("MoveStraight")],
//! #     };
//! #     let near_target = vec![
//! #         TestSpec { feature: 0, set: Set::Range { lo: 0.0, lo_closed: true, hi: 2.0, hi_closed: false } },
//! #         TestSpec { feature: 1, set: Set::Members(0b10) },
//! #     ];
//! #     let rules = [
//! #         RuleSpec { name: "GoToTarget".into(), strength: 0.8, action: 0, params: vec![0.5],
//! #             own: vec![], groups: vec![GroupSpec { negated: false, tests: near_target }],
//! #             witness: Some(0) },
//! #         RuleSpec { name: "Wander".into(), strength: 0.1, action: 1, params: vec![0.3],
//! #             own: vec![], groups: vec![], witness: None },
//! #     ];
//! #     Program::build(7, signature, &rules).unwrap().to_bytes()
//! # }
//! use rand::SeedableRng;
//!
//! let bytes = compiled(); // std::fs::read("rules.srmb")?
//! let program = Program::from_bytes(&bytes, None)?;
//! let sig = program.signature();
//! let stall = sig.sensor("Stall").ok_or("the rules know no `Stall`")?;
//! let range = sig.track_attr("Range").ok_or("the rules know no `Range`")?;
//! let identity = sig.track_attr("Identity").ok_or("the rules know no `Identity`")?;
//! let target = sig.track_attrs[identity].value("Target").ok_or("no `Target`")?;
//! let mut percept = Percept::new(sig.sensors.len(), sig.track_attrs.len(), 32);
//! let mut scratch = Scratch::new(&program);
//! let mut ties = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//!
//! // One control step: own sensors, then the tracks, nearest first.
//! percept.sensors[stall] = 0.0;
//! percept.clear_tracks();
//! let mut track = vec![0.0; sig.track_attrs.len()];
//! (track[range], track[identity]) = (1.2, target);
//! percept.push_track(&track);
//! percept.sort_tracks_by(range);
//! let d = decide(&program, &percept, &mut ties, &mut scratch)
//!     .ok_or("no rule matches: stand still")?;
//! // Drive: the action, its parameters, the track it steers to.
//! assert_eq!(program.rule_name(d.rule), "GoToTarget");
//! assert_eq!(sig.actions[d.action].name, "ApproachTarget");
//! assert_eq!((program.params(d.rule), d.witness), (&[0.5][..], Some(0)));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(test), no_std)]

extern crate alloc;

pub mod bitset;
pub mod build;
mod column;
pub mod disasm;
pub mod engine;
pub mod load;
pub mod percept;
pub mod program;
mod ranking;
pub mod record;
mod scan;
pub mod specs;

pub use build::{GroupSpec, RuleSpec, Set, TestSpec};
pub use engine::{Decision, Scratch, decide, fire, match_rules, witness};
pub use load::LoadError;
pub use percept::Percept;
pub use program::{ActionInfo, FeatureInfo, MAGIC, Program, Signature};

/// The hash used for vocabulary fingerprints and file checksums (XXH3, 64 bits).
pub fn hash(bytes: &[u8]) -> u64 {
    xxhash_rust::xxh3::xxh3_64(bytes)
}
