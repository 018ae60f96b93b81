//! `srmc`: the srm command-line tool. Each subcommand lives in its own module
//! under `cmd/`; this file only parses the command line and dispatches.
//! Only this crate prints or touches the file system on behalf of the user.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cmd;
mod fsutil;

/// Simulation-based Rules Mining: check, format, compile, run and evolve robot
/// control rules.
#[derive(Parser)]
#[command(name = "srmc", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {}
}
