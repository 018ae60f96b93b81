//! `srmc`: the srm command-line tool. Each subcommand lives in its own module
//! under `cmd/`; this file only parses the command line and dispatches.
//! Only this crate prints or touches the file system on behalf of the user.

use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

mod byte_view;
mod capture;
mod cmd;
mod decision_log;
mod doc_comment;
mod fsutil;
mod learning;
mod load;
mod mix_args;
mod noise_args;
mod number_arg;
mod program_file;
mod recording;
mod rule_file;
/// Random rulebases and percepts, shared with the compiler's tests.
#[cfg(test)]
#[path = "../../compiler/benches/support/rulegen.rs"]
mod rulegen;
mod spec;
mod state;
mod words;
mod world_files;

/// Simulation-based Rules Mining: check, format, compile, run and evolve robot
/// control rules.
#[derive(Parser)]
#[command(name = "srmc", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Time the rule engine deciding with a rulebase on this machine, on recorded or drawn percepts.
    Bench(cmd::bench::Args),
    /// Compile a rule file to bytecode (`.srmb`), after checking it.
    Build(cmd::build::Args),
    Check(cmd::check::Args),
    /// Print the completion script of a shell (bash, zsh, fish, elvish, powershell) for srmc.
    Completions(cmd::completions::Args),
    /// Decide on each state read from standard input (a JSON line each), as a robot's engine does, answering each at once: the rule engine behind a pipe.
    ///
    /// A line is `{"state": {"Stall": false, ..., "tracks": [{"Range": 1.2, ...}]}}`, with
    /// `"robot"` and `"step"` if you like; its answer, flushed at once, is `{"robot": 0, "step":
    /// 0, "decision": {"rule", "action", "params", "track"} or null, "state": {...}}`. A line that
    /// is no state is answered `{"line": N, "errors": [{"code", "message"}]}`. The rules come
    /// from a file: standard input carries the states.
    Decide(cmd::decide::Args),
    /// Compare two rulebases: rules alike, changed, removed and added; with --setup, how often they decide alike on the simulated robots.
    Diff(cmd::diff::Args),
    /// Print a compiled program (`.srmb`) as a table, after validating it.
    Disasm(cmd::disasm::Args),
    /// Score rulebases on a Table 1 setup: mean ± std of equation (2); several are compared with the first on the same episodes.
    Assess(cmd::assess::Args),
    /// Evolve a rulebase with the GA + RL of the paper and print the best one.
    Evolve(cmd::evolve::Args),
    /// Run the paper's experiments: learn, test on every Table 1 setup, report.
    Experiment(cmd::experiment::Args),
    /// Explain what the rules decide in one state, and why.
    Explain(cmd::explain::Args),
    Fmt(cmd::fmt::Args),
    /// Serve editors: a language server for rule files (diagnostics, formatting, hover, completion) on standard input and output.
    Lsp(cmd::lsp::Args),
    /// Remove the rules and tests a rulebase does as well without on a setup, and print what is left.
    Prune(cmd::prune::Args),
    /// Run rules on a robot's recorded percepts (`srmc sim --record`, or a real robot's): would they decide as it did?
    Replay(cmd::replay::Args),
    /// Write a setup file of scenarios generated on a layout file, to simulate, assess and learn on.
    Setup(cmd::setup::Args),
    /// Run one simulated episode with a rulebase and report the reward.
    Sim(cmd::sim::Args),
    /// List a vocabulary: sensors, track attributes and actions, with their types and units.
    Vocab(cmd::vocab::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Bench(args) => cmd::bench::run(args),
        Command::Build(args) => cmd::build::run(args),
        Command::Check(args) => cmd::check::run(args),
        Command::Completions(args) => cmd::completions::run(args, &mut Cli::command()),
        Command::Decide(args) => cmd::decide::run(args),
        Command::Diff(args) => cmd::diff::run(args),
        Command::Disasm(args) => cmd::disasm::run(args),
        Command::Assess(args) => cmd::assess::run(args),
        Command::Evolve(args) => cmd::evolve::run(args),
        Command::Experiment(args) => cmd::experiment::run(args),
        Command::Explain(args) => cmd::explain::run(args),
        Command::Fmt(args) => cmd::fmt::run(args),
        Command::Lsp(args) => cmd::lsp::run(args),
        Command::Prune(args) => cmd::prune::run(args),
        Command::Replay(args) => cmd::replay::run(args),
        Command::Setup(args) => cmd::setup::run(args),
        Command::Sim(args) => cmd::sim::run(args),
        Command::Vocab(args) => cmd::vocab::run(args),
    }
}
