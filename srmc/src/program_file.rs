//! Compiled program files (`.srmb`) as `srmc` reads them: a rulebase to run
//! from rules or from a program, in the simulator (`rulebase`) or on
//! percepts (`PerceptRules`: of any vocabulary, a `.srmb`'s named by
//! `--vocab`), a program's rules read back as a source for the commands
//! that read rules (`read_rules`, `program_rules`), and a program that does
//! not load as a
//! diagnostic, the runtime's [`LoadError`] with its code (`E701` to `E706`)
//! and labels in a [`View`] of the file.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use srm_compiler::ast::Item;
use srm_compiler::check::{check_source, standard_vocabulary};
use srm_compiler::codes::Code;
use srm_compiler::decompile::{confirm, decompile, to_file};
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::print::print_file;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::program::{HEADER_LEN, MAGIC};
use srm_runtime::{LoadError, Program};

use crate::byte_view::{Field, Shown, View};
use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;
use crate::load::{self, Source};
use srm_compiler::check::Checked;

/// A rulebase to run on the simulated robots: checked and compiled from a
/// `.srm` file, whose vocabulary must be one the simulator fills (`E805`
/// otherwise), or a compiled `.srmb` (the bytes a robot runs), which must be
/// of the standard vocabulary. Diagnostics are reported here; the error is
/// the exit code.
pub fn rulebase(file: &str, color: Color) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
    if !file.ends_with(".srmb") {
        let (source, checked) = checked_rules(file, color)?;
        let program = simulated(&source, &checked, color)?;
        return Ok((program, checked.vocab));
    }
    compiled(Path::new(file), standard_vocabulary(), color)
}

/// The compiled program in the `.srmb` file `file`, which must be of
/// `vocab`; diagnostics are reported here.
pub fn compiled(
    file: &Path,
    vocab: Arc<Vocabulary>,
    color: Color,
) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
    let bytes = crate::fsutil::read(file).map_err(|e| {
        eprintln!("error: cannot read `{}`: {e}", file.display());
        ExitCode::from(2)
    })?;
    Program::from_bytes(&bytes, Some(vocab.hash()))
        .map(|program| (program, vocab))
        .map_err(|e| report(file, &bytes, &e, color))
}

/// The vocabulary a `.srm` file names with `--vocab` (one it declares or
/// uses), checked, its diagnostics reported; without one, the standard
/// vocabulary.
pub fn vocabulary(file: Option<&str>, color: Color) -> Result<Arc<Vocabulary>, ExitCode> {
    match file {
        None => Ok(standard_vocabulary()),
        Some(file) => checked_rules(file, color).map(|(_, checked)| checked.vocab),
    }
}

/// The rules a command runs on percepts (`srmc replay`, `srmc bench`):
/// the file, and the vocabulary of a `.srmb`.
#[derive(clap::Args)]
pub struct PerceptRules {
    /// The rules: a rule file (`-` reads standard input) or a compiled
    /// `.srmb` (of the standard vocabulary, or of `--vocab`'s).
    pub rules: String,
    /// With a `.srmb`: the vocabulary it was compiled against, a `.srm` file
    /// declaring it (or using it). By default, the standard one.
    #[arg(long, value_name = "FILE")]
    pub vocab: Option<String>,
}

impl PerceptRules {
    /// The program and its vocabulary ([`any_rules`]).
    pub fn load(&self, color: Color) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
        any_rules(&self.rules, self.vocab.as_deref(), color)
    }

    /// The rule file as reports name it: `<stdin>` for `-`.
    pub fn name(&self) -> &str {
        if self.rules == "-" {
            "<stdin>"
        } else {
            &self.rules
        }
    }
}

/// Rules to run on percepts rather than in the simulator: of any
/// vocabulary from a rule file; from a `.srmb`, of `vocab`'s (the standard
/// one without it). Diagnostics are reported here.
fn any_rules(
    file: &str,
    vocab: Option<&str>,
    color: Color,
) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
    if file.ends_with(".srmb") {
        let vocab = vocabulary(vocab, color)?;
        return compiled(Path::new(file), vocab, color);
    }
    if vocab.is_some() {
        eprintln!("error: `--vocab` is for a compiled `.srmb`; a rule file names its own");
        return Err(ExitCode::from(2));
    }
    let (_, checked) = checked_rules(file, color)?;
    Ok((lower(&checked.rules, &checked.vocab), checked.vocab))
}

/// The program of rules `checked` from `source`, if the simulator fills
/// their vocabulary; else `E805`, reported (exit code 1).
pub fn simulated(source: &Source, checked: &Checked, color: Color) -> Result<Program, ExitCode> {
    let program = lower(&checked.rules, &checked.vocab);
    let Err(why) = srm_sim::rules::check_signature(program.signature()) else {
        return Ok(program);
    };
    let ast = source.tree();
    // The vocabulary is where the file names or declares it.
    let span = ast
        .items
        .iter()
        .find(|i| !matches!(i, Item::Rule(_)))
        .map_or(0..0, Item::span);
    let d = Diagnostic::new(
        Code::NotSimulated,
        format!("these rules are not for the simulated robots: {why}"),
    )
    .primary(span, "the rules' vocabulary")
    .help("the simulator fills the standard vocabulary's sensors (`USE Pioneer3AT`)");
    eprint!(
        "{}",
        render::to_text(&[d], &source.name, &source.text, color.enabled())
    );
    Err(ExitCode::from(1))
}

/// The rules named on the command line: a rule file, as [`load::read`]
/// reads it; or a compiled `.srmb` of the standard vocabulary, its rules
/// read back ([`program_rules`]), so that every command that reads rules
/// reads what a robot runs.
#[allow(
    clippy::result_large_err,
    reason = "one per file read, on the way to an error report"
)]
pub fn read_rules(arg: &str) -> Result<Source, load::LoadError> {
    if !arg.ends_with(".srmb") {
        return load::read(arg);
    }
    program_rules(arg, &standard_vocabulary(), None, &|path| {
        Err(format!("no vocabulary file `{path}`"))
    })
}

/// The rules of the program file `arg`, of `vocab`, read back as
/// [`rules_text`] prints them under `header`, checked with `resolve`: a
/// source named `FILE as rules`. A program that does not load, or does not
/// read back, is [`load::LoadError::Diagnosed`] against its bytes shown as
/// fields.
#[allow(
    clippy::result_large_err,
    reason = "one per file read, on the way to an error report"
)]
pub fn program_rules(
    arg: &str,
    vocab: &Vocabulary,
    header: Option<Item>,
    resolve: srm_compiler::check::Resolver,
) -> Result<Source, load::LoadError> {
    let path = Path::new(arg);
    let bytes = crate::fsutil::read(path).map_err(|error| load::LoadError::Io {
        name: arg.to_string(),
        error,
    })?;
    let dir = load::dir_of(path);
    let view = View::new(&bytes, FIELDS);
    let rejected = |diagnostic: Diagnostic| load::LoadError::Diagnosed {
        source: Source {
            name: format!("{arg} as fields"),
            dir: dir.clone(),
            text: view.text().to_string(),
        },
        diagnostic,
    };
    let program = Program::from_bytes(&bytes, Some(vocab.hash())).map_err(|e| {
        let d = diagnostic(&e, &view);
        rejected(match e {
            LoadError::Vocabulary { .. } => d.help(format!(
                "name its vocabulary: `srmc disasm --rules {arg} --vocab VOCAB.srm` prints its \
                 rules as a rule file of that vocabulary"
            )),
            _ => d,
        })
    })?;
    let text = rules_text(&program, vocab, arg, header, resolve).map_err(|why| {
        rejected(
            Diagnostic::new(
                Code::ProgramRules,
                format!("`{arg}` cannot be read as rules"),
            )
            .primary(view.span(&(HEADER_LEN..bytes.len())), why)
            .help("`srmc disasm` prints its table as it is"),
        )
    })?;
    Ok(Source {
        name: format!("{arg} as rules"),
        dir,
        text,
    })
}

/// The rules of `program` (from the file `name`) as rule text under
/// `header` (the `USE` of its vocabulary, if not the standard one): read
/// back from the table ([`decompile`]), printed canonically, and checked
/// again with `resolve` to the same rules ([`confirm`]); the reason
/// otherwise. What `srmc disasm --rules` prints.
fn rules_text(
    program: &Program,
    vocab: &Vocabulary,
    name: &str,
    header: Option<Item>,
    resolve: srm_compiler::check::Resolver,
) -> Result<String, String> {
    let rules = decompile(program, vocab)?;
    let text = format!(
        "// The rules of {name}, read back from its decision table.\n\n{}",
        print_file(&to_file(&rules, vocab, header))
    );
    let (_, checked) = check_source(&text, resolve);
    confirm(&rules, &checked)?;
    Ok(text)
}

/// Reports `e`, the error loading program file `path` of `bytes`, on
/// standard error; the exit code of bad input.
pub fn report(path: &Path, bytes: &[u8], e: &LoadError, color: Color) -> ExitCode {
    let view = View::new(bytes, FIELDS);
    let name = format!("{} as fields", path.display());
    let text = render::to_text(&[diagnostic(e, &view)], &name, view.text(), color.enabled());
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
    ExitCode::from(1)
}

/// The header's fields (`srm_runtime::program`).
const FIELDS: &[Field] = &[
    Field::new("magic", 0..4, Shown::Text),
    Field::new("version", 4..8, Shown::Number),
    Field::new("vocabulary", 8..16, Shown::Hex),
    Field::new("length", 16..24, Shown::Number),
    Field::new("checksum", 24..HEADER_LEN, Shown::Hex),
];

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

/// The diagnostic of `e`, an error loading the file `view` shows, labelled
/// in the view.
fn diagnostic(e: &LoadError, view: &View) -> Diagnostic {
    let len = view.file_len();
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
        let view = View::new(bytes, FIELDS);
        let d = diagnostic(&e, &view);
        prop_assert!(d.code.as_str().starts_with("E7"));
        prop_assert!(!d.labels.is_empty());
        for label in &d.labels {
            let span = &label.span;
            prop_assert!(
                span.start < span.end && span.end <= view.text().len(),
                "{span:?}"
            );
            prop_assert!(view.text()[span.clone()].trim() == &view.text()[span.clone()]);
            prop_assert!(!label.message.is_empty());
        }
        Ok(true)
    }

    #[test]
    fn a_valid_file_shows_every_field_and_the_payload() {
        let bytes = valid();
        let view = View::new(&bytes, FIELDS);
        let names: Vec<&str> = view
            .text()
            .lines()
            .map(|l| &l[..crate::byte_view::NAME])
            .collect();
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
            view.text()
                .starts_with("magic       53 52 4d 42              \"SRMB\"\n")
        );
        assert_eq!(view.span(&(4..8)), view.span(&(5..6)));
        assert_eq!(
            &view.text()[view.span(&(4..8))],
            "02 00 00 00              2"
        );
        let payload = format!("{} bytes", bytes.len() - HEADER_LEN);
        assert_eq!(
            &view.text()[view.span(&(bytes.len()..bytes.len()))],
            payload
        );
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

        /// A valid file with a payload byte changed and its checksum made
        /// good again, so that it may load, as another table: read back as
        /// rules, it is a source of rules that check, or a coded error
        /// labelled in the file's fields, never a panic.
        #[test]
        fn changed_programs_read_back_or_are_located(
            at in any::<prop::sample::Index>(),
            flip in 1..=255u8,
        ) {
            let mut bytes = valid();
            let i = HEADER_LEN + at.index(bytes.len() - HEADER_LEN);
            bytes[i] ^= flip;
            let sum = srm_runtime::hash(&bytes[HEADER_LEN..]);
            bytes[24..HEADER_LEN].copy_from_slice(&sum.to_le_bytes());
            let dir = std::env::temp_dir().join(format!("srm-read-back-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(format!("changed-{i}-{flip}.srmb"));
            std::fs::write(&path, &bytes).unwrap();
            let read = read_rules(path.to_str().unwrap());
            std::fs::remove_file(&path).unwrap();
            match read {
                Ok(source) => {
                    let (_, checked) = check_source(&source.text, &|_| Err("no files".into()));
                    prop_assert!(!checked.has_errors(), "{}", source.text);
                }
                Err(load::LoadError::Diagnosed { source, diagnostic }) => {
                    let code = diagnostic.code.as_str();
                    // The header holds: the payload decodes short (E704),
                    // not at all or inconsistently (E706), or is no rules.
                    prop_assert!(["E704", "E706", "E713"].contains(&code), "{code}");
                    for label in &diagnostic.labels {
                        prop_assert!(label.span.end <= source.text.len());
                        prop_assert!(!label.message.is_empty());
                    }
                }
                Err(e) => prop_assert!(false, "{e}"),
            }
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
