//! `srmc disasm RULES.srmb`: validate a compiled program and print it as a
//! table, a row per rule and a column per tested feature, read back from the
//! bytecode itself.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::cmd::check::Color;
use crate::program_file;

/// Print a compiled program (`.srmb`) as a table, after validating it.
#[derive(clap::Args)]
pub struct Args {
    /// The program file.
    file: PathBuf,

    /// The vocabulary the program must have been compiled against: a `.srm`
    /// file declaring it (or using it). By default, the standard one.
    #[arg(long, value_name = "FILE")]
    vocab: Option<String>,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let printed = program_file::vocabulary(args.vocab.as_deref(), args.color)
        .and_then(|vocab| program_file::compiled(&args.file, vocab, args.color));
    match printed {
        Ok((program, _)) => {
            let _ = std::io::stdout()
                .lock()
                .write_all(program.disasm().as_bytes());
            ExitCode::SUCCESS
        }
        Err(code) => code,
    }
}
