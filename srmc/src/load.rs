//! Reading `.srm` sources named on the command line, for every command that
//! takes rule or vocabulary files: a path, or `-` for standard input; the
//! UTF-8 check (a diagnostic, `E004`, not a crash); and the resolution of
//! `USE "path"` relative to the using file.

use std::path::{Path, PathBuf};

use srm_compiler::ast::File;
use srm_compiler::check::{self, Checked};
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;

/// The name diagnostics give to standard input.
pub const STDIN_NAME: &str = "<stdin>";

/// A source text read for a command.
#[derive(Clone, Debug)]
pub struct Source {
    /// The name diagnostics show: the path as given, or `<stdin>`.
    pub name: String,
    /// The directory `USE "path"` is resolved from: the file's own, or the
    /// current directory for standard input.
    pub dir: PathBuf,
    pub text: String,
}

/// Why a source could not be used.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read at all: an I/O error (exit code 2).
    Io { name: String, error: std::io::Error },
    /// The file was read but cannot be used (exit code 1), with a
    /// diagnostic to render against `source`: `E004` at the first byte that
    /// is not UTF-8, `source` a lossy copy of the text (identical up to that
    /// byte); or a compiled program that does not load or read back as
    /// rules (`E7xx`), `source` its bytes shown as fields.
    Diagnosed {
        source: Source,
        diagnostic: Diagnostic,
    },
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Io { name, error } => write!(f, "cannot read `{name}`: {error}"),
            LoadError::Diagnosed { source, diagnostic } => {
                write!(f, "{}: {}", source.name, diagnostic.message)
            }
        }
    }
}

/// Reads the source named by a command-line argument: a path, or `-` for
/// standard input.
#[allow(
    clippy::result_large_err,
    reason = "one per file read, on the way to an error report"
)]
pub fn read(arg: &str) -> Result<Source, LoadError> {
    let io = |error| LoadError::Io {
        name: arg.to_string(),
        error,
    };
    if arg == "-" {
        let bytes = crate::fsutil::read_all(std::io::stdin().lock()).map_err(io)?;
        return decode(STDIN_NAME, PathBuf::from("."), bytes);
    }
    let path = Path::new(arg);
    let bytes = crate::fsutil::read(path).map_err(io)?;
    decode(arg, dir_of(path), bytes)
}

/// The folder `USE "path"` is resolved from in the file at `path`: its own.
pub fn dir_of(path: &Path) -> PathBuf {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf()
}

/// Makes a [`Source`] of `bytes`, or `E004` if they are not UTF-8.
#[allow(
    clippy::result_large_err,
    reason = "one per file read, on the way to an error report"
)]
pub fn decode(name: &str, dir: PathBuf, bytes: Vec<u8>) -> Result<Source, LoadError> {
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source {
            name: name.to_string(),
            dir,
            text: crate::fsutil::without_bom(text),
        }),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bad_len = e
                .utf8_error()
                .error_len()
                .unwrap_or(e.as_bytes().len() - at);
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let shown = format!("{:02x}", e.as_bytes()[at]);
            // The lossy copy replaces the bad bytes with U+FFFD (3 bytes).
            let bad = at..at + '\u{FFFD}'.len_utf8();
            let diagnostic = if e.as_bytes().starts_with(&srm_runtime::MAGIC) {
                Diagnostic::new(Code::NotUtf8, "the file is a compiled program, not rules")
                    .primary(
                        0..srm_runtime::MAGIC.len(),
                        "the magic of a `.srmb` program",
                    )
                    .help(
                        "this reads `.srm` rule files; `srmc disasm` prints a program, \
                         `srmc disasm --rules` its rules as a rule file",
                    )
            } else {
                Diagnostic::new(
                    Code::NotUtf8,
                    format!("the file is not UTF-8: byte 0x{shown} at offset {at}"),
                )
                .primary(bad, format!("{bad_len} byte(s) that are not UTF-8"))
                .help("re-save the file as UTF-8")
            };
            Err(LoadError::Diagnosed {
                source: Source {
                    name: name.to_string(),
                    dir,
                    text,
                },
                diagnostic,
            })
        }
    }
}

impl Source {
    /// The text of the vocabulary file `path` as written in `USE "path"`,
    /// relative to this source's directory; an error message otherwise. This
    /// is the [`check::Resolver`] for this source.
    pub fn resolve(&self, path: &str) -> Result<String, String> {
        let full = self.dir.join(path);
        let bytes = crate::fsutil::read(&full).map_err(|e| format!("{}: {e}", full.display()))?;
        String::from_utf8(bytes).map_err(|e| {
            format!(
                "{}: not UTF-8 (offset {})",
                full.display(),
                e.utf8_error().valid_up_to()
            )
        })
    }

    /// Parses and checks the source, resolving its `USE` from its directory.
    pub fn check(&self) -> (File, Checked) {
        check::check_source(&self.text, &|path| self.resolve(path))
    }

    /// The syntax tree alone, as [`Source::check`] gives it, for a source
    /// already checked: parsing again, not checking again (which proves
    /// the file's expectations).
    pub fn tree(&self) -> File {
        srm_compiler::parse(&self.text).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf8_is_decoded_and_anything_else_located() {
        let ok = decode("a.srm", PathBuf::from("."), "// 30°\n".into()).unwrap();
        assert_eq!(ok.text, "// 30°\n");
        let mut bytes = b"RULE A\n// caf".to_vec();
        bytes.extend([0xe9, b'!', b'\n']);
        let Err(LoadError::Diagnosed { source, diagnostic }) =
            decode("b.srm", PathBuf::from("."), bytes)
        else {
            panic!("not UTF-8 expected")
        };
        assert_eq!(diagnostic.code, Code::NotUtf8);
        assert_eq!(
            diagnostic.message,
            "the file is not UTF-8: byte 0xe9 at offset 13"
        );
        let span = diagnostic.labels[0].span.clone();
        assert_eq!(&source.text[span], "\u{FFFD}");
    }

    #[test]
    fn a_compiled_program_is_named_as_one() {
        let mut program = srm_runtime::MAGIC.to_vec();
        program.extend([2, 0, 0, 0, 0xff, 0xfe]);
        let Err(LoadError::Diagnosed { source, diagnostic }) =
            decode("r.srmb", PathBuf::from("."), program)
        else {
            panic!("a program is not rules")
        };
        assert_eq!(
            diagnostic.message,
            "the file is a compiled program, not rules"
        );
        let span = diagnostic.labels[0].span.clone();
        assert_eq!(&source.text[span], "SRMB");
    }

    #[test]
    fn a_missing_file_is_an_io_error() {
        let err = read("no/such/file.srm").unwrap_err();
        assert!(matches!(err, LoadError::Io { .. }));
        assert!(
            err.to_string()
                .starts_with("cannot read `no/such/file.srm`: "),
            "{err}"
        );
    }

    #[test]
    fn use_paths_resolve_from_the_files_directory() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let src = Source {
            name: "x.srm".into(),
            dir: root.join("stdlib"),
            text: String::new(),
        };
        assert!(
            src.resolve("pioneer3at.srm")
                .unwrap()
                .contains("PLATFORM Pioneer3AT")
        );
        let err = src.resolve("missing.srm").unwrap_err();
        assert!(err.contains("missing.srm"), "{err}");
    }
}
