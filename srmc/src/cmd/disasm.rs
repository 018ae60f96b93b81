//! `srmc disasm RULES.srmb`: validate a compiled program and print it as a
//! table, a row per rule and a column per tested feature, read back from the
//! bytecode itself.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use srm_compiler::check::standard_vocabulary;
use srm_runtime::Program;

use crate::cmd::check::{Color, Format, report};
use crate::load::{self, LoadError};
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
    let expected = match &args.vocab {
        None => standard_vocabulary().hash(),
        Some(arg) => match load::read(arg) {
            Ok(source) => {
                let (_, checked) = source.check();
                if checked.has_errors() {
                    report(
                        &checked.diagnostics,
                        &source,
                        Format::Text,
                        args.color.enabled(),
                    );
                    eprintln!("error: the vocabulary `{}` has errors", source.name);
                    return ExitCode::from(1);
                }
                checked.vocab.hash()
            }
            Err(LoadError::NotUtf8 { source, diagnostic }) => {
                report(&[diagnostic], &source, Format::Text, args.color.enabled());
                return ExitCode::from(1);
            }
            Err(e @ LoadError::Io { .. }) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        },
    };
    let bytes = match crate::fsutil::read(&args.file) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: cannot read `{}`: {e}", args.file.display());
            return ExitCode::from(2);
        }
    };
    match Program::from_bytes(&bytes, Some(expected)) {
        Ok(program) => {
            let _ = std::io::stdout()
                .lock()
                .write_all(program.disasm().as_bytes());
            ExitCode::SUCCESS
        }
        Err(e) => program_file::report(&args.file, &bytes, &e, args.color),
    }
}
