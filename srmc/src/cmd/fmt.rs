//! `srmc fmt [--check] FILE...`: lay rule and vocabulary files out in the
//! canonical layout (see `srm_compiler::print`), keeping their comments.
//!
//! Files are rewritten in place, atomically, and only when their text
//! changes; `-` formats standard input to standard output. `--check` writes
//! nothing and shows a unified diff for each file that is not formatted. A
//! file that does not parse, or whose formatted text would not mean the same
//! or not carry the same comments, is reported and left untouched.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use srm_compiler::{format_source, render};

use crate::cmd::check::Color;
use crate::fsutil::write_atomic;
use crate::load::{self, LoadError};

/// Lay rule and vocabulary files out canonically, keeping their comments.
#[derive(clap::Args)]
pub struct Args {
    /// Write nothing: show a diff for each file that is not formatted, and
    /// exit with 1 if any is not.
    #[arg(long)]
    check: bool,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,

    /// The files to format, in place; `-` formats standard input to standard
    /// output.
    #[arg(required = true)]
    files: Vec<String>,
}

/// What became of one file, worst last: the exit code is the worst over all
/// files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    /// Already formatted, or formatted now.
    Done = 0,
    /// Not formatted (`--check`), or does not parse: left as it is.
    Rejected = 1,
    /// Could not be read or written.
    Io = 2,
}

/// Runs `srmc fmt`.
pub fn run(args: Args) -> ExitCode {
    let color = args.color.enabled();
    let worst = args
        .files
        .iter()
        .map(|arg| format_one(arg, args.check, color))
        .max()
        .unwrap_or(Outcome::Done);
    ExitCode::from(worst as u8)
}

/// Formats (or, with `check`, checks) the file named by `arg`.
fn format_one(arg: &str, check: bool, color: bool) -> Outcome {
    let source = match load::read(arg) {
        Ok(source) => source,
        Err(e @ LoadError::Io { .. }) => {
            super::check::report_unreadable(&e, super::check::Format::Text);
            return Outcome::Io;
        }
        Err(LoadError::Diagnosed { source, diagnostic }) => {
            eprint!(
                "{}",
                render::to_text(&[diagnostic], &source.name, &source.text, color)
            );
            return Outcome::Rejected;
        }
    };
    let formatted = match format_source(&source.text) {
        Ok(text) => text,
        Err(e) => {
            eprint!(
                "{}",
                render::to_text(e.diagnostics(), &source.name, &source.text, color)
            );
            if source.name == load::STDIN_NAME {
                eprintln!("error: `{}` has errors: nothing was written", source.name);
            } else {
                eprintln!("error: `{}` was left unchanged", source.name);
            }
            return Outcome::Rejected;
        }
    };
    if check {
        if formatted == source.text {
            return Outcome::Done;
        }
        let diff = similar::TextDiff::from_lines(&source.text, &formatted)
            .unified_diff()
            .header(&source.name, &format!("{} (formatted)", source.name))
            .to_string();
        return match write_stdout(&diff) {
            Ok(()) => Outcome::Rejected,
            Err(e) => io_error("write the diff to standard output", e),
        };
    }
    if arg == "-" {
        return match write_stdout(&formatted) {
            Ok(()) => Outcome::Done,
            Err(e) => io_error("write to standard output", e),
        };
    }
    if formatted == source.text {
        return Outcome::Done;
    }
    match write_in_place(Path::new(arg), &formatted) {
        Ok(()) => Outcome::Done,
        Err(e) => io_error(&format!("write `{arg}`"), e),
    }
}

/// Replaces the file at `path` (through a symbolic link, if it is one) with
/// `text`, atomically, keeping its permissions. A read-only file is refused.
fn write_in_place(path: &Path, text: &str) -> std::io::Result<()> {
    let path = std::fs::canonicalize(path)?;
    let permissions = std::fs::metadata(&path)?.permissions();
    if permissions.readonly() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "the file is read-only",
        ));
    }
    write_atomic(&path, text.as_bytes())?;
    std::fs::set_permissions(&path, permissions)
}

fn write_stdout(text: &str) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

fn io_error(what: &str, e: std::io::Error) -> Outcome {
    eprintln!("error: cannot {what}: {e}");
    Outcome::Io
}
