//! `srmc completions SHELL`: the shell's completion script for `srmc`, its
//! subcommands and flags, written by clap_complete from the one command-line
//! definition.

use std::process::ExitCode;

use clap_complete::Shell;

/// Print the completion script of a shell (bash, zsh, fish, elvish, powershell).
#[derive(clap::Args)]
pub struct Args {
    /// The shell.
    shell: Shell,
}

/// Writes `command`'s completion script for the shell of `args`.
pub fn run(args: Args, command: &mut clap::Command) -> ExitCode {
    clap_complete::generate(args.shell, command, "srmc", &mut std::io::stdout());
    ExitCode::SUCCESS
}
