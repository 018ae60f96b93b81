//! Reading a recording file for a command: its text (up to
//! [`MAX_RECORDING`]), each line handed over as it is read, with a progress
//! bar on a terminal, and every error reported on standard error.

use std::io::Write as _;
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;

use super::{Line, Summary};
use crate::cmd::check::Color;
use crate::fsutil::{MAX_RECORDING, TextError};
use crate::words::count;

/// The most errors of a recording shown.
const SHOWN_ERRORS: usize = 20;

/// Reads the recording at `path` against `vocab`, handing each line to
/// `each` (`super::read`); or reports why not and gives the exit code: 2
/// for a file that cannot be read, 1 for bad input.
pub fn read(
    path: &Path,
    vocab: &Vocabulary,
    color: Color,
    mut each: impl FnMut(Line),
) -> Result<Summary, u8> {
    let name = path.display().to_string();
    let text = text(path, color)?;
    let bar = bar(text.len(), &name);
    let read = super::read(&text, vocab, |line, at| {
        each(line);
        bar.set_position(at as u64);
    });
    bar.finish_and_clear();
    read.map_err(|errors| {
        report_errors(&errors, &name, &text, color);
        1
    })
}

/// A progress bar over the `len` bytes of recording `name`, on standard
/// error when that is a terminal.
fn bar(len: usize, name: &str) -> ProgressBar {
    let bar = ProgressBar::new(len as u64);
    let template = format!(
        "{{spinner}} [{{elapsed_precise}}] {{bar:30}} {{bytes}}/{{total_bytes}} of `{name}`  ETA {{eta}}"
    );
    // Braces in the name would be read as the template's.
    let style =
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// A recording's errors on standard error, the first [`SHOWN_ERRORS`].
fn report_errors(errors: &[Diagnostic], name: &str, text: &str, color: Color) {
    let shown = &errors[..errors.len().min(SHOWN_ERRORS)];
    let report = render::to_text(shown, name, text, color.enabled());
    let _ = std::io::stderr().lock().write_all(report.as_bytes());
    let more = if errors.len() > SHOWN_ERRORS {
        format!(" (the first {SHOWN_ERRORS} shown)")
    } else {
        String::new()
    };
    eprintln!("error: `{name}` has {}{more}", count(errors.len(), "error"));
}

/// The recording's text, or the error reported and its exit code (2 for
/// a file that cannot be read, 1 for one that is not UTF-8).
fn text(path: &Path, color: Color) -> Result<String, u8> {
    let name = path.display().to_string();
    match crate::fsutil::read_text_up_to(path, MAX_RECORDING) {
        Ok(text) => Ok(text),
        Err(TextError::Io(e)) => {
            eprintln!("error: cannot read `{name}`: {e}");
            Err(2)
        }
        Err(TextError::NotUtf8 { text, at, message }) => {
            let d = Diagnostic::new(Code::StateSyntax, message).primary(at, "not UTF-8");
            let report = render::to_text(&[d], &name, &text, color.enabled());
            let _ = std::io::stderr().lock().write_all(report.as_bytes());
            Err(1)
        }
    }
}
