//! The paper's experiments (sections 5 and 6, Table 1, Figures 6–10) as a
//! protocol: learn once on setup 1, then test the best rulebase, and the
//! hand-written a priori rules beside it, on every setup with several seeds.
//!
//! The protocol is split into *jobs* (one rulebase on one setup, noise on or
//! off), each of which yields a [`protocol::JobResult`] that serializes to a
//! small file, so that a run resumes job by job and shards of the jobs run on
//! different machines. The report — Table 1 with the results
//! ([`table`]), the statistics behind each claim ([`stats`], [`claims`]) and
//! the figures ([`figures`]) — is computed from the job results alone, so a
//! sharded run and an unsharded one give the same bytes.
//!
//! Like the rest of the crate, nothing here touches files: `srmc experiment`
//! reads and writes them.

pub mod claims;
pub mod figures;
pub mod protocol;
pub mod stats;
pub mod table;

pub use protocol::{Job, JobError, JobResult, Protocol, Rules, Shard, Test};
pub use table::Report;
