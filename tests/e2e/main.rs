//! End-to-end tests of `srmc`: each module drives the built binary on files
//! and checks its output and exit code.

mod assess;
mod bench;
mod build;
mod check;
mod completions;
mod decide;
mod diff;
mod disasm;
mod evolve;
mod evolve_runs;
mod expect;
mod experiment;
mod explain;
mod fmt;
mod lsp;
mod prune;
mod read_back;
mod readme;
mod replay;
mod setup;
mod sim;
mod snippets;
mod util;
mod vocab;
