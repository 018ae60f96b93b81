//! Layout and setup files as the commands read them: through `fsutil`, each
//! fault a coded diagnostic labelled in the file at fault (`E803`/`E804` in
//! a layout, `E806`/`E807` in a setup), and the setup names that flags and
//! configurations take: a built-in id of Table 1, or a setup file, a name
//! ending in `.toml`.

use std::io::Write;
use std::ops::Range;
use std::path::Path;
use std::process::ExitCode;

use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_sim::generate::GenerateError;
use srm_sim::layout::{Layout, LayoutPlaces};
use srm_sim::{Setup, SimError};

use crate::cmd::check::Color;
use crate::fsutil::TextError;

/// Why a layout or setup cannot be used.
pub enum Fault {
    /// A built-in setup that does not exist (exit code 2).
    Usage(String),
    /// A file that cannot be read (exit code 2).
    Unreadable {
        /// What the file is: "layout", "setup".
        what: &'static str,
        file: String,
        error: std::io::Error,
    },
    /// A fault in a file's text (exit code 1).
    Located(Located),
}

/// A fault located in the text of a file.
pub struct Located {
    pub code: Code,
    /// The file, as named.
    pub file: String,
    pub text: String,
    pub span: Range<usize>,
    /// Other places with the same fault.
    pub also: Vec<Range<usize>>,
    pub message: String,
}

impl Fault {
    /// The fault in one line: `FILE:LINE:COLUMN: message`.
    pub fn summary(&self) -> String {
        match self {
            Fault::Usage(m) => m.clone(),
            Fault::Unreadable { what, file, error } => {
                format!("cannot read the {what} {file}: {error}")
            }
            Fault::Located(l) => {
                let before = &l.text[..l.span.start.min(l.text.len())];
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
                format!("{}:{line}:{column}: {}", l.file, l.message)
            }
        }
    }

    /// Reports the fault on standard error and gives its exit code.
    pub fn report(self, color: Color) -> ExitCode {
        match self {
            Fault::Usage(_) | Fault::Unreadable { .. } => {
                eprintln!("error: {}", self.summary());
                ExitCode::from(2)
            }
            Fault::Located(l) => {
                let d = l.also.iter().fold(
                    Diagnostic::new(l.code, l.message).primary(l.span, "here"),
                    |d, also| d.secondary(also.clone(), "and here"),
                );
                let report = render::to_text(&[d], &l.file, &l.text, color.enabled());
                let _ = std::io::stderr().lock().write_all(report.as_bytes());
                ExitCode::from(1)
            }
        }
    }

    /// A loader's error `e` in the file whose text is `text`: `syntax` is the
    /// code of a file that is not TOML of its shape, `invalid` of a wrong
    /// value.
    fn of(e: SimError, text: &str, syntax: Code, invalid: Code) -> Fault {
        let clamp = |s: &Range<usize>| s.start.min(text.len())..s.end.min(text.len());
        Fault::Located(Located {
            code: if e.syntax { syntax } else { invalid },
            span: clamp(&e.span.clone().unwrap_or(0..0)),
            also: e.also.iter().map(clamp).collect(),
            file: e.file,
            text: text.to_string(),
            message: e.message,
        })
    }

    /// A fault of the layout file whose text is `text`.
    pub fn in_layout(e: SimError, text: &str) -> Fault {
        Fault::of(e, text, Code::LayoutSyntax, Code::LayoutInvalid)
    }

    /// Where scenarios cannot be generated on a layout (`places` in its
    /// `text`), saying which flag asked for the robots or targets that do
    /// not fit.
    pub fn generating(g: &GenerateError, file: &str, text: &str, places: &LayoutPlaces) -> Fault {
        let mut e = g.located(file, text, places);
        match g {
            GenerateError::StartZone { robots, .. } => {
                e.message = format!("{} (asked for by `--robots {robots}`)", e.message);
            }
            GenerateError::Targets { targets, .. } => {
                e.message = format!("{} (asked for by `--targets {targets}`)", e.message);
            }
            GenerateError::NoFloor => {}
        }
        Fault::in_layout(e, text)
    }
}

/// The text of `path` (`what` it is, for messages), or the fault: not
/// readable, or not UTF-8 (`code` at the first bad byte).
fn read(path: &Path, what: &'static str, code: Code) -> Result<String, Fault> {
    let file = path.display().to_string();
    match crate::fsutil::read_text(path) {
        Ok(text) => Ok(text),
        Err(TextError::Io(error)) => Err(Fault::Unreadable { what, file, error }),
        Err(TextError::NotUtf8 { text, at, message }) => Err(Fault::Located(Located {
            code,
            file,
            text,
            span: at,
            also: Vec::new(),
            message,
        })),
    }
}

/// Reads the layout file at `path`: the layout, where its parts are, and
/// its text.
pub fn read_layout(path: &Path) -> Result<(Layout, LayoutPlaces, String), Fault> {
    let text = read(path, "layout", Code::LayoutSyntax)?;
    let name = path.display().to_string();
    match srm_sim::layout::parse_layout_places(&name, &text) {
        Ok((layout, places)) => Ok((layout, places, text)),
        Err(e) => Err(Fault::in_layout(e, &text)),
    }
}

/// Whether a setup name names a file rather than a built-in setup.
pub fn is_file(name: &str) -> bool {
    name.ends_with(".toml")
}

/// The setup `name` names: a built-in one, or the setup file it names
/// relative to `base` (the folder of the configuration naming it, or the
/// current folder for a flag).
pub fn setup(name: &str, base: &Path) -> Result<Setup, Fault> {
    if is_file(name) {
        return read_setup(&base.join(name));
    }
    srm_sim::builtin_setup(name).map_err(|_| {
        let ids: Vec<&str> = srm_sim::scenario::builtin_setup_ids().collect();
        Fault::Usage(format!(
            "no setup `{name}`; choose one of {}, or a setup file (a name ending in .toml)",
            ids.join(", ")
        ))
    })
}

/// Reads the setup file at `path` and the layout it names (relative to it).
pub fn read_setup(path: &Path) -> Result<Setup, Fault> {
    let text = read(path, "setup", Code::SetupSyntax)?;
    let name = path.display().to_string();
    let dir = path.parent().unwrap_or(Path::new(""));
    // A fault in the layout's text is shown there; one that keeps it from
    // being read, on the setup's `layout` value.
    let layout_fault = std::cell::RefCell::new(None);
    let load = |layout: &str| {
        let path = dir.join(layout);
        let error = |message: String, location| SimError {
            file: path.display().to_string(),
            location,
            span: None,
            also: Box::default(),
            syntax: false,
            message,
        };
        read_layout(&path)
            .map(|(l, _, _)| l)
            .map_err(|fault| match fault {
                Fault::Unreadable { error: e, .. } => error(format!("cannot be read: {e}"), None),
                fault => {
                    let message = fault.summary();
                    *layout_fault.borrow_mut() = Some(fault);
                    // Located, so that the setup's loader passes it on as it is.
                    error(message, Some((1, 1)))
                }
            })
    };
    let parsed = srm_sim::parse_setup(&name, &text, &load);
    parsed.map_err(|e| match layout_fault.into_inner() {
        Some(fault) => fault,
        None => Fault::of(e, &text, Code::SetupSyntax, Code::SetupInvalid),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const PIECES: &[&str] = &[
        "id = \"x\"\n",
        "layout = \"l.toml\"\n",
        "layout = \"gone.toml\"\n",
        "max_steps = 10\n",
        "[[scenario]]\n",
        "robots = [[1.0, 1.2, 0]]\n",
        "robots = [[0.1, 0.1, 0]]\n",
        "targets = [[1.6, 1.2]]\n",
        "targets = [[99, 1]]\n",
        "name = \"l\"\ncell = 0.5\nplan = '''\n######\n#S...#\n######\n'''\n",
        "plan = '''\n#?#\n'''\n",
        "é",
        "\n",
    ];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// A setup file and its layout, whatever their text, give a setup
        /// or a fault located inside the file it names.
        #[test]
        fn setup_files_read_or_fail_located(
            setup in prop::collection::vec(prop::sample::select(PIECES), 0..12),
            layout in prop::collection::vec(prop::sample::select(PIECES), 0..8),
            k in any::<u32>(),
        ) {
            let dir = std::env::temp_dir().join(format!("srmc-world-files-{}-{k}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join("s.toml"), setup.concat()).unwrap();
            std::fs::write(dir.join("l.toml"), layout.concat()).unwrap();
            let result = read_setup(&dir.join("s.toml"));
            std::fs::remove_dir_all(&dir).unwrap();
            match result {
                Ok(s) => prop_assert!(!s.scenarios.is_empty()),
                Err(Fault::Located(l)) => {
                    prop_assert!(l.span.start <= l.span.end && l.span.end <= l.text.len());
                    prop_assert!(l.text.is_char_boundary(l.span.start) && l.text.is_char_boundary(l.span.end));
                    let summary = Fault::Located(l).summary();
                    prop_assert!(summary.contains(".toml:"), "{summary}");
                }
                Err(f) => prop_assert!(false, "{}", f.summary()),
            }
        }
    }
}
