//! Learning rulebases: the paper's Algorithm LearnRules (section 4.3). A
//! genetic algorithm decides which rules exist, changing the syntax tree;
//! reinforcement learning (equation (1)) tunes each rule's strength.
//!
//! Nothing here prints or touches files: progress goes to an observer, and
//! checkpoints, logs and plots are returned as bytes and text for `srmc` to
//! write.

pub mod checkpoint;
pub mod config;
pub mod create;
pub mod delete;
pub mod report;
pub mod rl;
pub mod rulebase;
pub mod select;
