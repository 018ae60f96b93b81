//! A compiled program file (`.srmb`) that does not load, as a diagnostic:
//! the runtime's [`LoadError`] gets its code (`E7xx`), and its labels point
//! into a view of the file, a line per header field with its bytes in hex,
//! then the payload's size, since a binary file has no lines of its own to
//! point into.

use std::io::Write;
use std::ops::Range;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use srm_compiler::ast::Span;
use srm_compiler::check::standard_vocabulary;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::program::{HEADER_LEN, MAGIC};
use srm_runtime::{LoadError, Program};

use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;

/// A rulebase to run: checked and compiled from a `.srm` file, or a
/// compiled `.srmb` (the bytes a robot runs), which must be of the standard
/// vocabulary. Diagnostics are reported here; the error is the exit code.
pub fn rulebase(file: &str, color: Color) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
    if !file.ends_with(".srmb") {
        let (_, checked) = checked_rules(file, color)?;
        return Ok((lower(&checked.rules, &checked.vocab), checked.vocab));
    }
    let bytes = std::fs::read(file).map_err(|e| {
        eprintln!("error: cannot read `{file}`: {e}");
        ExitCode::from(2)
    })?;
    let vocab = standard_vocabulary();
    Program::from_bytes(&bytes, Some(vocab.hash()))
        .map(|program| (program, vocab))
        .map_err(|e| report(Path::new(file), &bytes, &e, color))
}

/// Reports `e`, the error loading program file `path` of `bytes`, on
/// standard error; the exit code of bad input.
pub fn report(path: &Path, bytes: &[u8], e: &LoadError, color: Color) -> ExitCode {
    let view = View::new(bytes);
    let name = format!("{} as fields", path.display());
    let text = render::to_text(&[diagnostic(e, &view)], &name, &view.text, color.enabled());
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
    ExitCode::from(1)
}

/// The header's fields: name and bytes (`srm_runtime::program`).
const FIELDS: [(&str, Range<usize>); 5] = [
    ("magic", 0..4),
    ("version", 4..8),
    ("vocabulary", 8..16),
    ("length", 16..24),
    ("checksum", 24..HEADER_LEN),
];

/// The width of the parts' names in a [`View`].
const NAME: usize = 12;

/// The code of a load error.
fn code(e: &LoadError) -> Code {
    match e {
        LoadError::TooShort { .. } | LoadError::BadMagic => Code::NotProgram,
        LoadError::Version { .. } => Code::ProgramVersion,
        LoadError::Vocabulary { .. } => Code::ProgramVocabulary,
        LoadError::Truncated { .. } | LoadError::TrailingBytes { .. } => Code::ProgramLength,
        LoadError::Checksum { .. } => Code::ProgramChecksum,
        LoadError::Decode(_) | LoadError::Invalid(_) => Code::ProgramPayload,
    }
}

/// A file's bytes laid out as text, a line per part of the file.
struct View {
    /// The lines, each ending with a newline.
    text: String,
    /// Per line: the file bytes it shows and its span in `text`.
    lines: Vec<(Range<usize>, Span)>,
    /// The file's length.
    len: usize,
}

impl View {
    /// The view of `bytes`: each header field the file reaches, with the
    /// number it holds where that helps; the payload's size; and, for a file
    /// that ends inside the header, where it ends.
    fn new(bytes: &[u8]) -> View {
        let len = bytes.len();
        let mut view = View {
            text: String::new(),
            lines: Vec::new(),
            len,
        };
        for (name, at) in FIELDS {
            let at = at.start.min(len)..at.end.min(len);
            if at.is_empty() {
                continue;
            }
            let field = &bytes[at.clone()];
            let hex: Vec<String> = field.iter().map(|b| format!("{b:02x}")).collect();
            let value = match (name, field.len()) {
                ("magic", _) => format!("{:?}", String::from_utf8_lossy(field)),
                ("version", 4) => {
                    u32::from_le_bytes(field.try_into().expect("4 bytes")).to_string()
                }
                ("length", 8) => u64::from_le_bytes(field.try_into().expect("8 bytes")).to_string(),
                _ => String::new(),
            };
            view.line(at, name, format!("{:<24} {value}", hex.join(" ")));
        }
        if len < HEADER_LEN {
            view.line(len..len, "end", format!("after {len} bytes"));
        } else {
            view.line(
                HEADER_LEN..len,
                "payload",
                format!("{} bytes", len - HEADER_LEN),
            );
        }
        view
    }

    /// Adds a line: a part's name in the first `NAME` columns, then what it
    /// holds, which is what labels point at.
    fn line(&mut self, at: Range<usize>, name: &str, shown: String) {
        self.text.push_str(&format!("{name:<NAME$}"));
        let start = self.text.len();
        self.text.push_str(shown.trim_end());
        self.lines.push((at, start..self.text.len()));
        self.text.push('\n');
    }

    /// The span of the lines showing file bytes `at`; the last line if
    /// none does (bytes beyond the file's end).
    fn span(&self, at: &Range<usize>) -> Span {
        let mut shown = self
            .lines
            .iter()
            .filter(|(r, _)| r.start < at.end && at.start < r.end)
            .map(|(_, s)| s);
        match (shown.next(), shown.next_back()) {
            (Some(first), last) => first.start..last.unwrap_or(first).end,
            (None, _) => self.lines.last().map_or(0..0, |(_, s)| s.clone()),
        }
    }
}

/// The diagnostic of `e`, an error loading the file `view` shows, labelled
/// in the view.
fn diagnostic(e: &LoadError, view: &View) -> Diagnostic {
    let len = view.len;
    let here = view.span(&e.bytes(len));
    let payload = view.span(&(HEADER_LEN..len));
    let d = Diagnostic::new(code(e), e.to_string());
    match e {
        LoadError::TooShort { len } => d.primary(
            view.span(&(*len..*len)),
            format!("the file ends after {len} bytes, inside the {HEADER_LEN}-byte header"),
        ),
        LoadError::BadMagic => d.primary(
            here,
            format!(
                "a program starts with {:?}",
                String::from_utf8_lossy(&MAGIC)
            ),
        ),
        LoadError::Version { found, supported } => d.primary(
            here,
            format!("version {found}; this srm reads version {supported}"),
        ),
        LoadError::Vocabulary { found, expected } => d.primary(
            here,
            format!("vocabulary {found:016x}; the expected one is {expected:016x}"),
        ),
        LoadError::Truncated { expected, found } => d
            .primary(here, format!("announces {expected} payload bytes"))
            .secondary(payload, format!("the file holds {found}")),
        LoadError::TrailingBytes { extra } => {
            d.primary(here, format!("{extra} bytes after the end of the program"))
        }
        LoadError::Checksum { expected, found } => d
            .primary(here, format!("the header says {expected:016x}"))
            .secondary(payload, format!("these bytes hash to {found:016x}")),
        LoadError::Decode(_) => {
            d.primary(here, "does not decode (the decoder gives no closer place)")
        }
        LoadError::Invalid(_) => d.primary(here, "decodes, but does not hold together"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use srm_runtime::Program;

    /// A valid program file of the standard vocabulary.
    fn valid() -> Vec<u8> {
        let src = include_str!("../../stdlib/apriori.srm");
        let (_, checked) = srm_compiler::check::check_source(src, &|_| Err("no files".into()));
        srm_compiler::lower::lower(&checked.rules, &checked.vocab).to_bytes()
    }

    /// Every error of `bytes` is an `E7xx` diagnostic whose labels are
    /// non-empty, inside the view, and on whole lines' contents.
    /// Returns whether there was an error (the vocabulary expected is the
    /// standard one).
    fn located(bytes: &[u8]) -> Result<bool, TestCaseError> {
        let vocab = srm_compiler::check::standard_vocabulary().hash();
        let Err(e) = Program::from_bytes(bytes, Some(vocab)) else {
            return Ok(false);
        };
        let view = View::new(bytes);
        let d = diagnostic(&e, &view);
        prop_assert!(d.code.as_str().starts_with("E7"));
        prop_assert!(!d.labels.is_empty());
        for label in &d.labels {
            let span = &label.span;
            prop_assert!(
                span.start < span.end && span.end <= view.text.len(),
                "{span:?}"
            );
            prop_assert!(view.text[span.clone()].trim() == &view.text[span.clone()]);
            prop_assert!(!label.message.is_empty());
        }
        Ok(true)
    }

    #[test]
    fn a_valid_file_shows_every_field_and_the_payload() {
        let bytes = valid();
        let view = View::new(&bytes);
        let names: Vec<&str> = view.text.lines().map(|l| &l[..NAME]).collect();
        assert_eq!(
            names.iter().map(|n| n.trim()).collect::<Vec<_>>(),
            [
                "magic",
                "version",
                "vocabulary",
                "length",
                "checksum",
                "payload"
            ]
        );
        assert!(
            view.text
                .starts_with("magic       53 52 4d 42              \"SRMB\"\n")
        );
        assert_eq!(view.span(&(4..8)), view.span(&(5..6)));
        assert_eq!(&view.text[view.span(&(4..8))], "02 00 00 00              2");
        let payload = format!("{} bytes", bytes.len() - HEADER_LEN);
        assert_eq!(&view.text[view.span(&(bytes.len()..bytes.len()))], payload);
    }

    proptest! {
        /// Random bytes, some starting like a program.
        #[test]
        fn errors_of_random_bytes_are_located(
            mut bytes in prop::collection::vec(any::<u8>(), 0..80),
            magic: bool,
        ) {
            if magic && bytes.len() >= 8 {
                bytes[..4].copy_from_slice(&MAGIC);
                bytes[4..8].copy_from_slice(&srm_runtime::program::FORMAT_VERSION.to_le_bytes());
            }
            located(&bytes)?;
        }

        /// A valid file with a byte changed, cut short or lengthened.
        #[test]
        fn errors_of_damaged_programs_are_located(
            damage in 0..3u8,
            at in any::<prop::sample::Index>(),
            flip in 1..=255u8,
            extra in 1usize..4,
        ) {
            let mut bytes = valid();
            let i = at.index(bytes.len());
            match damage {
                0 => bytes[i] ^= flip,
                1 => bytes.truncate(i),
                _ => bytes.extend(std::iter::repeat_n(flip, extra)),
            }
            prop_assert!(located(&bytes)?);
        }
    }
}
