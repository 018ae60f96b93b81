//! One module per subcommand. Each has an `Args` (clap) and a `run(Args) -> ExitCode`.
//!
//! Exit codes, for every command: 0 success, 1 the input has errors (or, with
//! `--check`, is not formatted), 2 usage or I/O errors.

pub mod assess;
pub mod bench;
pub mod build;
pub mod check;
pub mod completions;
pub mod decide;
pub mod diff;
pub mod disasm;
pub mod evolve;
pub mod experiment;
pub mod explain;
pub mod fmt;
pub mod lsp;
pub mod prune;
pub mod replay;
pub mod setup;
pub mod sim;
pub mod vocab;
