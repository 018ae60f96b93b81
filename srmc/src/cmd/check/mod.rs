//! `srmc check FILE...`: parse and type-check rule and vocabulary files,
//! prove their expectations, and report every problem; `srmc check
//! --explain CODE` says what a code means.

mod expect;

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::ValueEnum;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_compiler::verify::Verdict;

use crate::cmd::build::rule_errors;
use crate::load::{self, LoadError, Source};
use crate::spec::Spec;

/// Check rule and vocabulary files: syntax, names, types, ranges, warnings
/// about rules that can never fire, and whether their expectations hold.
#[derive(clap::Args)]
pub struct Args {
    /// The files to check; `-` reads standard input. A compiled `.srmb` (of
    /// the standard vocabulary) is checked as the rules it reads back as.
    #[arg(required_unless_present = "explain", conflicts_with = "explain")]
    files: Vec<String>,

    /// How to report: `text` for people (on standard error), `json` for
    /// editors and CI (one object per line on standard output).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,

    /// `--deny warnings`: fail (exit 1) on warnings too.
    #[arg(long, value_enum, value_name = "WHAT")]
    deny: Option<Deny>,

    /// Colour in text reports: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,

    /// Print what a diagnostic code (such as E301) means and how to fix it.
    #[arg(long, value_name = "CODE")]
    explain: Option<String>,

    /// Prove the expectations (`EXPECT`) of this file on the rules of each
    /// file checked, besides their own: an evolved rulebase against the
    /// requirements kept apart from it.
    #[arg(long, value_name = "SPEC.srm")]
    expect: Option<String>,

    /// Write each state where an expectation fails into this folder, as a
    /// state file for `srmc explain` (`RULES.NAME.toml`; those an earlier
    /// run left for these rule files are removed first).
    #[arg(long, value_name = "DIR")]
    counterexamples: Option<PathBuf>,
}

/// How diagnostics are reported.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
}

/// What `--deny` can make fatal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Deny {
    Warnings,
}

/// When text reports are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Color {
    Auto,
    Always,
    Never,
}

impl Color {
    /// Whether to colour output written to standard error.
    pub fn enabled(self) -> bool {
        match self {
            Color::Always => true,
            Color::Never => false,
            Color::Auto => {
                std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
            }
        }
    }
}

/// Errors and warnings counted over several files.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tally {
    pub errors: usize,
    pub warnings: usize,
    pub files: usize,
    /// Files that could not be read at all.
    pub unread: usize,
    /// Expectations proved to hold in every state.
    pub proved: usize,
}

impl Tally {
    /// Counts the diagnostics of one more file.
    fn add(&mut self, diags: &[Diagnostic]) {
        self.count(diags);
        self.files += 1;
    }

    /// Counts diagnostics.
    fn count(&mut self, diags: &[Diagnostic]) {
        let errors = diags.iter().filter(|d| d.is_error()).count();
        self.errors += errors;
        self.warnings += diags.len() - errors;
    }
}

impl std::fmt::Display for Tally {
    /// `2 errors, 1 warning in 3 files`, then `; 2 expectations proved`
    /// and `; 1 file not read` if any.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = crate::words::count;
        write!(
            f,
            "{}, {} in {}",
            n(self.errors, "error"),
            n(self.warnings, "warning"),
            n(self.files, "file")
        )?;
        if self.proved > 0 {
            write!(f, "; {} proved", n(self.proved, "expectation"))?;
        }
        if self.unread > 0 {
            write!(f, "; {} not read", n(self.unread, "file"))?;
        }
        Ok(())
    }
}

/// Writes the diagnostics of `source`: ariadne text on standard error, or
/// JSON lines on standard output. Write errors (a closed pipe) are ignored.
pub fn report(diags: &[Diagnostic], source: &Source, format: Format, color: bool) {
    match format {
        Format::Text => {
            let text = render::to_text(diags, &source.name, &source.text, color);
            let _ = std::io::stderr().lock().write_all(text.as_bytes());
        }
        Format::Json => {
            let json = render::to_json_lines(diags, &source.name, &source.text);
            let _ = std::io::stdout().lock().write_all(json.as_bytes());
        }
    }
}

/// Reports a file that could not be read at all: `E006`, with no label
/// since there is no text to point into.
pub fn report_unreadable(e: &LoadError, format: Format) {
    let LoadError::Io { name, .. } = e else {
        return;
    };
    let code = Code::Unreadable;
    match format {
        Format::Text => eprintln!("[{}] Error: {e}", code.as_str()),
        Format::Json => {
            let diag = Diagnostic::new(code, e.to_string());
            let json = render::to_json_lines(&[diag], name, "");
            let _ = std::io::stdout().lock().write_all(json.as_bytes());
        }
    }
}

pub fn run(args: Args) -> ExitCode {
    if let Some(code) = &args.explain {
        return explain(code);
    }
    let color = args.format == Format::Text && args.color.enabled();
    let mut tally = Tally::default();
    let spec = match &args.expect {
        None => None,
        Some(path) => match load::read(path) {
            Ok(source) => {
                let (_, checked) = source.check();
                report(&checked.diagnostics, &source, args.format, color);
                tally.add(&checked.diagnostics);
                if checked.expects.is_empty() && !checked.has_errors() {
                    eprintln!("error: {path} has no EXPECT to prove (--expect)");
                    return ExitCode::from(2);
                }
                Some(Spec { source, checked })
            }
            Err(LoadError::Diagnosed { source, diagnostic }) => {
                report(&[diagnostic], &source, args.format, color);
                return ExitCode::from(1);
            }
            Err(e @ LoadError::Io { .. }) => {
                report_unreadable(&e, args.format);
                return ExitCode::from(2);
            }
        },
    };
    if spec.as_ref().is_some_and(|s| rule_errors(&s.checked) > 0) {
        if args.format == Format::Text {
            eprintln!("{tally}; the files were not checked against it");
        }
        return ExitCode::from(1);
    }
    let mut states = Vec::new();
    let mut read = Vec::new();
    for arg in &args.files {
        match crate::program_file::read_rules(arg) {
            Ok(source) => {
                let (file, checked) = source.check();
                report(&checked.diagnostics, &source, args.format, color);
                tally.add(&checked.diagnostics);
                tally.proved += proved(&checked.verdicts);
                let dir = args.counterexamples.as_deref();
                if let Some(dir) = dir {
                    states.extend(expect::own_states(dir, &source, &checked));
                }
                if let Some(spec) = spec.as_ref().filter(|_| rule_errors(&checked) == 0) {
                    let judged = expect::judge(spec, &source, &file, &checked, dir);
                    report(&judged.on_file, &source, args.format, color);
                    report(&judged.on_spec, &spec.source, args.format, color);
                    tally.count(&judged.on_file);
                    tally.count(&judged.on_spec);
                    tally.proved += judged.proved;
                    states.extend(judged.states);
                }
                read.push(arg.as_str());
            }
            Err(LoadError::Diagnosed { source, diagnostic }) => {
                let diags = [diagnostic];
                report(&diags, &source, args.format, color);
                tally.add(&diags);
            }
            Err(e @ LoadError::Io { .. }) => {
                report_unreadable(&e, args.format);
                tally.unread += 1;
            }
        }
    }
    if args.format == Format::Text {
        eprintln!("{tally}");
    }
    if let Some(dir) = &args.counterexamples
        && let Err(code) = expect::write(dir, &read, &states)
    {
        return code;
    }
    if tally.unread > 0 {
        ExitCode::from(2)
    } else if tally.errors > 0 || (args.deny == Some(Deny::Warnings) && tally.warnings > 0) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// How many of `verdicts` say an expectation holds.
fn proved(verdicts: &[Verdict]) -> usize {
    verdicts.iter().filter(|v| **v == Verdict::Holds).count()
}

/// `--explain CODE`: the code, its summary and its explanation on standard
/// output; exit 2 for an unknown code.
fn explain(code: &str) -> ExitCode {
    match code.parse::<Code>() {
        Ok(c) => {
            let text = format!("{}: {}\n\n{}\n", c.as_str(), c.summary(), c.explanation());
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            ExitCode::SUCCESS
        }
        Err(()) => {
            let known: Vec<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
            eprintln!(
                "error: unknown diagnostic code `{code}`; the codes are {}",
                known.join(", ")
            );
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_counts_with_plurals() {
        let t = Tally {
            errors: 2,
            warnings: 1,
            files: 3,
            unread: 0,
            proved: 0,
        };
        assert_eq!(t.to_string(), "2 errors, 1 warning in 3 files");
        let t = Tally {
            errors: 0,
            warnings: 0,
            files: 1,
            unread: 2,
            proved: 3,
        };
        assert_eq!(
            t.to_string(),
            "0 errors, 0 warnings in 1 file; 3 expectations proved; 2 files not read"
        );
    }
}
