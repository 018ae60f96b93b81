//! `srmc build RULES.srm -o RULES.srmb`: check a rule file, then compile it
//! to the decision-table bytecode the rule engine runs. A file with errors
//! is not compiled, nor one that fails its own expectations. An output
//! named `.h` is a C header holding the program's bytes, for a firmware
//! without files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use srm_compiler::check::Checked;
use srm_compiler::codes::Code;
use srm_compiler::lower::lower;

use crate::cmd::check::{Color, Format, report};
use crate::fsutil::write_atomic;
use crate::load::{LoadError, Source};

/// Compile a rule file to bytecode (`.srmb`), after checking it.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file; `-` reads standard input.
    file: String,

    /// Where to write the program; by default the rule file's path with the
    /// extension `.srmb`. A name ending in `.h` (or `.hpp`, `.hh`, `.hxx`)
    /// gets a C header holding the program as an array, for a controller
    /// without files (a microcontroller) to load with `srm_robot_load`.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// Reads and checks the rule file `arg` (or a `.srmb`'s rules,
/// [`crate::program_file::read_rules`]), reporting its diagnostics on
/// standard error. The exit code to stop with if it cannot be read (2) or
/// has errors (1); see [`check_reported`] for failing expectations.
pub fn checked_rules(arg: &str, color: Color) -> Result<(Source, Checked), ExitCode> {
    let source = match crate::program_file::read_rules(arg) {
        Ok(source) => source,
        Err(LoadError::Diagnosed { source, diagnostic }) => {
            report(&[diagnostic], &source, Format::Text, color.enabled());
            return Err(ExitCode::from(1));
        }
        Err(e @ LoadError::Io { .. }) => {
            eprintln!("error: {e}");
            return Err(ExitCode::from(2));
        }
    };
    let checked = check_reported(&source, color)?;
    Ok((source, checked))
}

/// Checks `source`, reporting its diagnostics on standard error; exit code 1
/// if it has errors. Failing expectations (E501) are reported and do not
/// stop it: the rules can still be explained, simulated and compared, to
/// see why; `srmc build` and `srmc prune` refuse them ([`failed_expectations`]).
pub fn check_reported(source: &Source, color: Color) -> Result<Checked, ExitCode> {
    let (_, checked) = source.check();
    report(&checked.diagnostics, source, Format::Text, color.enabled());
    let failed = failed_expectations(&checked);
    let n = rule_errors(&checked);
    if n > 0 {
        eprintln!(
            "error: `{}` has {}",
            source.name,
            crate::words::count(n, "error")
        );
        return Err(ExitCode::from(1));
    }
    if failed > 0 {
        eprintln!(
            "note: `{}` fails {} of its own; going on with its rules",
            source.name,
            crate::words::count(failed, "expectation")
        );
    }
    Ok(checked)
}

/// How many errors a checked file has besides its failing expectations:
/// those that leave its rules unusable.
pub fn rule_errors(checked: &Checked) -> usize {
    let errors = checked.diagnostics.iter().filter(|d| d.is_error()).count();
    errors - failed_expectations(checked)
}

/// How many of its own expectations a checked file fails.
pub fn failed_expectations(checked: &Checked) -> usize {
    checked
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::ExpectFails)
        .count()
}

pub fn run(args: Args) -> ExitCode {
    let output = match (&args.output, args.file.as_str()) {
        (Some(o), _) => o.clone(),
        (None, "-") => {
            eprintln!("error: give `-o FILE` to build from standard input");
            return ExitCode::from(2);
        }
        (None, file) => Path::new(file).with_extension("srmb"),
    };
    if crate::fsutil::same_file(Path::new(&args.file), &output) {
        eprintln!(
            "error: `{}` is the rule file itself: give another `-o FILE`",
            output.display()
        );
        return ExitCode::from(2);
    }
    let (source, checked) = match checked_rules(&args.file, args.color) {
        Ok(c) => c,
        Err(code) => return code,
    };
    if failed_expectations(&checked) > 0 {
        eprintln!(
            "error: `{}` fails its expectations: not built for a robot",
            source.name
        );
        return ExitCode::from(1);
    }
    let program = lower(&checked.rules, &checked.vocab);
    let bytes = program.to_bytes();
    let about = format!(
        "`{}`: {}, {} bytes, vocabulary {}",
        source.name,
        crate::words::count(program.n_rules(), "rule"),
        bytes.len(),
        checked.vocab.platform
    );
    let header = output.extension().is_some_and(|e| {
        ["h", "hh", "hpp", "hxx"]
            .iter()
            .any(|h| e.eq_ignore_ascii_case(h))
    });
    let written = match header {
        true => c_header(&output, &about, &bytes).into_bytes(),
        false => bytes,
    };
    if let Err(e) = write_atomic(&output, &written) {
        return crate::fsutil::cannot_write(&output, &e);
    }
    let what = if header { " (a C header)" } else { "" };
    eprintln!("built `{}`{what} from {about}", output.display());
    ExitCode::SUCCESS
}

/// The C header `output` of a program of `bytes`, built from what `about`
/// says; its array is named after the file.
fn c_header(output: &Path, about: &str, bytes: &[u8]) -> String {
    let stem = output.file_stem().unwrap_or_default().to_string_lossy();
    let name = srm_compiler::c_header::array_name(&stem);
    let about = format!("The srm program built from {about}.");
    srm_compiler::c_header::c_header(&name, &about, bytes)
}
