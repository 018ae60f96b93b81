//! `srmc disasm RULES.srmb`: validate a compiled program and print it as a
//! table, a row per rule and a column per tested feature, read back from the
//! bytecode itself; with `--rules`, as the rule file it reads back as.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use srm_compiler::ast::{Item, UseDecl, UseTarget};
use srm_compiler::check::standard_vocabulary;
use srm_compiler::render;

use crate::cmd::check::Color;
use crate::load::{LoadError, Source};
use crate::program_file;

/// Print a compiled program (`.srmb`) as a table, after validating it.
#[derive(clap::Args)]
pub struct Args {
    /// The program file.
    file: PathBuf,

    /// The vocabulary the program must have been compiled against: a `.srm`
    /// file declaring it (or using it, but not with `--rules`). By default,
    /// the standard one.
    #[arg(long, value_name = "FILE")]
    vocab: Option<String>,

    /// Print the program's rules instead, read back from its table, as a
    /// rule file (`USE "FILE"` of `--vocab`'s, relative to the current
    /// folder): text that checks to the rules the program runs and builds
    /// to the same program.
    #[arg(long)]
    rules: bool,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let vocab = match program_file::vocabulary(args.vocab.as_deref(), args.color) {
        Ok(vocab) => vocab,
        Err(code) => return code,
    };
    if !args.rules {
        return match program_file::compiled(&args.file, vocab, args.color) {
            Ok((program, _)) => print(&program.disasm()),
            Err(code) => code,
        };
    }
    let header = (args.vocab.as_ref())
        .filter(|_| vocab.hash() != standard_vocabulary().hash())
        .map(|file| {
            Item::Use(UseDecl {
                target: UseTarget::Path {
                    path: file.clone(),
                    span: 0..0,
                },
                span: 0..0,
            })
        });
    // The `USE` path is relative to the current folder, as given.
    let here = Source {
        name: String::new(),
        dir: PathBuf::from("."),
        text: String::new(),
    };
    let file = args.file.display().to_string();
    match program_file::program_rules(&file, &vocab, header, &|path| here.resolve(path)) {
        Ok(source) => print(&source.text),
        Err(LoadError::Diagnosed { source, diagnostic }) => {
            eprint!(
                "{}",
                render::to_text(
                    &[diagnostic],
                    &source.name,
                    &source.text,
                    args.color.enabled()
                )
            );
            ExitCode::from(1)
        }
        Err(e @ LoadError::Io { .. }) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn print(text: &str) -> ExitCode {
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
    ExitCode::SUCCESS
}
