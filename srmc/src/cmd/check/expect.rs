//! Expectations beyond a file's own: `--expect SPEC.srm` proves the
//! expectations of one file on the rules of each file checked (an evolved
//! rulebase against the requirements kept beside it), and
//! `--counterexamples DIR` writes each state where an expectation fails as
//! a state file for `srmc explain`.

use std::path::{Path, PathBuf};

use srm_compiler::ast::File;
use srm_compiler::check::Checked;
use srm_compiler::cond::CheckedExpect;
use srm_compiler::diag::Diagnostic;
use srm_compiler::verify::Verdict;

use crate::load::Source;
use crate::spec::Spec;

/// What the spec's expectations make of one file's rules.
#[derive(Default)]
pub struct Judged {
    /// About the spec's expectations, against the spec's text.
    pub on_spec: Vec<Diagnostic>,
    /// About the checked file, against its text.
    pub on_file: Vec<Diagnostic>,
    /// The state files of the failures, with their paths.
    pub states: Vec<(PathBuf, String)>,
    /// How many of the spec's expectations hold for the file's rules.
    pub proved: usize,
}

/// Proves the spec's expectations on the rules of `source` (checked
/// without error into `file` and `checked`); the failures' state files
/// are to go into `dir`, if given.
pub fn judge(
    spec: &Spec,
    source: &Source,
    file: &File,
    checked: &Checked,
    dir: Option<&Path>,
) -> Judged {
    let mut out = Judged::default();
    if let Some(d) = spec.other_vocabulary(file, checked) {
        out.on_file.push(d);
        return out;
    }
    let of = &spec.source.name;
    for (e, (verdict, d)) in spec
        .checked
        .expects
        .iter()
        .zip(spec.judge(checked, &source.name))
    {
        out.on_spec.extend(d);
        out.proved += (verdict == Verdict::Holds) as usize;
        out.states
            .extend(dir.and_then(|d| state_file(d, source, of, checked, e, &verdict)));
    }
    out
}

/// The state files, in `dir`, of a file's failing expectations of its own.
pub fn own_states(dir: &Path, source: &Source, checked: &Checked) -> Vec<(PathBuf, String)> {
    checked
        .expects
        .iter()
        .zip(&checked.verdicts)
        .filter_map(|(e, v)| state_file(dir, source, &source.name, checked, e, v))
        .collect()
}

/// The path (`DIR/STEM.NAME.toml`) and text of the state file of
/// `verdict` on `e` (of the file `of`) for the rules of `source`, if it
/// fails.
fn state_file(
    dir: &Path,
    source: &Source,
    of: &str,
    checked: &Checked,
    e: &CheckedExpect,
    verdict: &Verdict,
) -> Option<(PathBuf, String)> {
    let Verdict::Fails(cx) = verdict else {
        return None;
    };
    let what = match cx.rule {
        Some(r) => format!("rule `{}` may fire", checked.rules[r].name),
        None => "no rule fires".to_string(),
    };
    let path = dir.join(format!("{}.{}.toml", stem(&source.name), e.name));
    let comments = [
        format!(
            "A state where expectation `{}` of {of} fails: {what}.",
            e.name
        ),
        format!(
            "srmc explain {} --state {} tells why (srmc check --counterexamples).",
            source.name,
            path.display()
        ),
    ];
    let text = crate::state::to_toml(&cx.percept, &checked.vocab, &comments);
    Some((path, text))
}

/// The stem that names a rule file's state files: its file name without
/// `.srm`, or `stdin`.
fn stem(name: &str) -> String {
    match name {
        "<stdin>" => "stdin".to_string(),
        _ => Path::new(name)
            .file_stem()
            .map_or("rules".into(), |s| s.to_string_lossy().into_owned()),
    }
}

/// Writes the state files into `dir`, first removing the ones an earlier
/// run left for these rule files (`STEM.NAME.toml` with one of `sources`'
/// stems), so that a failure fixed leaves no file behind.
pub fn write(
    dir: &Path,
    sources: &[&str],
    states: &[(PathBuf, String)],
) -> Result<(), std::process::ExitCode> {
    let stems: Vec<String> = sources.iter().map(|s| format!("{}.", stem(s))).collect();
    let earlier = |name: &str| {
        stems.iter().any(|s| {
            name.strip_prefix(s.as_str())
                .and_then(|rest| rest.strip_suffix(".toml"))
                .is_some_and(is_name)
        })
    };
    crate::state::write_files(dir, states, earlier)
}

/// Whether `s` could be an expectation's name.
fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
