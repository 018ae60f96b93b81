//! Snapshots of the checker's diagnostics: every `tests/check/*.srm` file is
//! checked (its `USE "path"` read relative to it) and its source and ariadne
//! report, without colour, are snapshotted side by side. Files named `ok_*`
//! must check clean; every other file must have a diagnostic.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use srm_compiler::check::{Checked, check_source};
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;

/// Checks the fixture at `path`, reading its vocabulary files beside it.
fn check_fixture(path: &Path, src: &str) -> Checked {
    let dir = path.parent().expect("a fixture has a directory");
    let resolve = |p: &str| std::fs::read_to_string(dir.join(p)).map_err(|e| e.to_string());
    check_source(src, &resolve).1
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .expect("a file")
        .to_string_lossy()
        .into_owned()
}

/// Carriage returns made visible, so a CRLF snapshot shows them.
fn visible(text: &str) -> String {
    text.replace('\r', "\\r")
}

#[test]
fn every_fixture_renders_as_snapshotted() {
    insta::glob!("check/*.srm", |path| {
        let src = std::fs::read_to_string(path).expect("a UTF-8 fixture");
        let name = file_name(path);
        let checked = check_fixture(path, &src);
        if name.starts_with("ok_") {
            assert_eq!(checked.diagnostics, [], "{name} must check clean");
        } else {
            assert!(
                !checked.diagnostics.is_empty(),
                "{name} must have diagnostics"
            );
        }
        let report = render::to_text(&checked.diagnostics, &name, &src, false);
        insta::assert_snapshot!(format!(
            "{}\n---- {} ----\n{}",
            visible(&src),
            name,
            visible(&report)
        ));
    });
}

/// The codes a checked text can produce: the parser's and the checker's
/// (`E1xx` to `E501`). `E004` comes from reading files (see the e2e tests),
/// other `E0xx` from the formatter; `W502` needs a search longer than its
/// budget, which the prover's own tests give with a small budget.
fn from_check_source(c: Code) -> bool {
    matches!(
        c,
        Code::Syntax | Code::TooDeep | Code::BadNumber | Code::ExpectFails
    ) || c.as_str()[1..].starts_with(['1', '2', '3', '4'])
}

/// Every `tests/check/*.srm` fixture: its path and text.
fn fixtures() -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/check");
    let mut all = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("the fixture folder") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|e| e == "srm") {
            let src = std::fs::read_to_string(&path).expect("a UTF-8 fixture");
            all.push((path, src));
        }
    }
    all
}

#[test]
fn every_code_has_a_fixture() {
    let mut seen = BTreeSet::new();
    for (path, src) in fixtures() {
        let checked = check_fixture(&path, &src);
        seen.extend(checked.diagnostics.iter().map(|d| d.code.as_str()));
    }
    let missing: Vec<&str> = Code::ALL
        .iter()
        .filter(|c| from_check_source(**c) && !seen.contains(c.as_str()))
        .map(|c| c.as_str())
        .collect();
    assert!(missing.is_empty(), "codes without a fixture: {missing:?}");
}

#[test]
fn a_crlf_file_is_labelled_like_its_lf_twin() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/check/crlf.srm");
    let crlf = std::fs::read_to_string(&path).expect("the CRLF fixture");
    assert!(
        crlf.contains("\r\n"),
        "crlf.srm must keep its CRLF line endings (check .gitattributes)"
    );
    let lf = crlf.replace("\r\n", "\n");
    let (a, b) = (check_fixture(&path, &crlf), check_fixture(&path, &lf));
    assert_eq!(a.diagnostics.len(), 3);
    assert_eq!(a.diagnostics.len(), b.diagnostics.len());
    for (da, db) in a.diagnostics.iter().zip(&b.diagnostics) {
        assert_eq!(da.code, db.code);
        for (la, lb) in da.labels.iter().zip(&db.labels) {
            assert_eq!(
                &crlf[la.span.clone()],
                &lf[lb.span.clone()],
                "the same text is labelled"
            );
            assert_eq!(
                render::line_col(&crlf, la.span.start),
                render::line_col(&lf, lb.span.start)
            );
        }
    }
    let text = |c: &Checked, src: &str| {
        render::to_text(&c.diagnostics, "crlf.srm", src, false).replace('\r', "")
    };
    assert_eq!(text(&a, &crlf), text(&b, &lf));
}

/// Every fix of every fixture does what it says: written in, the
/// diagnostic it fixes is gone and no new error takes its place.
#[test]
fn every_fix_fixes_its_diagnostic() {
    let mut fixed = BTreeSet::new();
    for (path, src) in fixtures() {
        let before = check_fixture(&path, &src).diagnostics;
        for d in before.iter().filter(|d| d.fix.is_some()) {
            let fix = d.fix.as_ref().unwrap();
            let mut text = src.clone();
            text.replace_range(fix.span.clone(), &fix.replacement);
            let after = check_fixture(&path, &text).diagnostics;
            let name = file_name(&path);
            assert_eq!(
                after.iter().filter(|a| a.code == d.code).count() + 1,
                before.iter().filter(|b| b.code == d.code).count(),
                "{name}: writing `{}` fixes one {}",
                fix.replacement,
                d.code.as_str()
            );
            let of_its_kind =
                |all: &[Diagnostic]| all.iter().filter(|a| a.is_error() == d.is_error()).count();
            assert!(
                of_its_kind(&after) < of_its_kind(&before),
                "{name}: the fix `{}` leaves as many {}",
                fix.replacement,
                if d.is_error() { "errors" } else { "warnings" }
            );
            assert!(
                after.iter().filter(|a| a.is_error()).count()
                    <= before.iter().filter(|b| b.is_error()).count(),
                "{name}: the fix `{}` makes errors",
                fix.replacement
            );
            fixed.insert(d.code.as_str());
        }
    }
    // Misspelt sensors, track attributes, values, actions, parameters and
    // vocabularies; rules that repeat another or never fire.
    assert_eq!(
        fixed.into_iter().collect::<Vec<_>>(),
        ["E201", "E202", "E203", "E204", "E205", "W403", "W404"],
    );
}
