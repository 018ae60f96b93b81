//! `srmc fmt`: in place, `--check` with a diff, standard input, comments,
//! CRLF, and files that are broken, not UTF-8 or missing.

use std::path::Path;

use crate::util::{code, srmc, stderr, stdout, temp_dir};

/// The exit code of a finished run.
const MESSY: &str = "// Avoid robots in front.
RULE AvdFrontRobot (strength = 0.85)   // from the paper
IF ( Stall = false AND
   // only with something in sight
   No_of_tracks > 0) AND EXIST (Range < 2.5 AND Bearing = [-15, 15] AND Identity = Robot)
THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
RULE Wander (strength = 0.1) THEN Action = MoveStraight (Speed = 0.5)


// the end
";

const TIDY: &str = "// Avoid robots in front.
RULE AvdFrontRobot (strength = 0.85) // from the paper
IF    ( Stall = false AND
        // only with something in sight
        No_of_tracks > 0 ) AND
EXIST ( Range < 2.5 AND
        Bearing = [-15, 15] AND
        Identity = Robot )
THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)

RULE Wander (strength = 0.1)
THEN  Action = MoveStraight (Speed = 0.5)

// the end
";

fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

fn read(path: &str) -> Vec<u8> {
    std::fs::read(path).unwrap()
}

/// The names of the files in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn formats_in_place_keeping_comments_and_leaves_no_temporary_file() {
    let dir = temp_dir("fmt_in_place");
    let file = write(&dir, "a.srm", MESSY);
    let o = srmc(&["fmt", &file], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), "");
    assert_eq!(String::from_utf8(read(&file)).unwrap(), TIDY);
    assert_eq!(names(&dir), ["a.srm"]);

    // Formatted files are not touched again.
    let modified = std::fs::metadata(&file).unwrap().modified().unwrap();
    let o = srmc(&["fmt", &file], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::metadata(&file).unwrap().modified().unwrap(),
        modified
    );
}

#[test]
fn check_shows_a_diff_exits_1_and_writes_nothing() {
    let dir = temp_dir("fmt_check");
    let messy = write(&dir, "messy.srm", MESSY);
    let tidy = write(&dir, "tidy.srm", TIDY);
    let o = srmc(&["fmt", "--check", &tidy, &messy], None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let diff = stdout(&o);
    assert!(
        diff.starts_with(&format!("--- {messy}\n+++ {messy} (formatted)\n@@ ")),
        "{diff}"
    );
    assert!(diff.contains("\n-IF ( Stall = false AND\n"), "{diff}");
    assert!(diff.contains("\n+IF    ( Stall = false AND\n"), "{diff}");
    assert!(!diff.contains("tidy.srm"), "{diff}");
    assert_eq!(read(&messy), MESSY.as_bytes());

    let o = srmc(&["fmt", "--check", &tidy], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), "");
}

#[test]
fn standard_input_goes_to_standard_output() {
    let o = srmc(&["fmt", "-"], Some(MESSY));
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), TIDY);

    let o = srmc(&["fmt", "--check", "-"], Some(TIDY));
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), "");

    let o = srmc(&["fmt", "--check", "-"], Some(MESSY));
    assert_eq!(code(&o), 1);
    assert!(
        stdout(&o).starts_with("--- <stdin>\n+++ <stdin> (formatted)\n"),
        "{}",
        stdout(&o)
    );

    let o = srmc(&["fmt", "-"], Some("RULE (strength = 0.5)\n"));
    assert_eq!(code(&o), 1);
    assert_eq!(stdout(&o), "");
    assert!(
        stderr(&o).ends_with("error: `<stdin>` has errors: nothing was written\n"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn crlf_files_come_out_with_lf() {
    let dir = temp_dir("fmt_crlf");
    let file = write(&dir, "crlf.srm", MESSY.replace('\n', "\r\n"));
    let o = srmc(&["fmt", &file], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(String::from_utf8(read(&file)).unwrap(), TIDY);
}

#[test]
fn a_broken_file_is_reported_and_left_untouched_while_the_others_are_formatted() {
    let dir = temp_dir("fmt_broken");
    let broken_text = "// half a rule\nRULE A (strength = ) THEN Action = X\nRULE B (strength = 1) IF THEN Action = Y\n";
    let broken = write(&dir, "broken.srm", broken_text);
    let messy = write(&dir, "messy.srm", MESSY);
    let o = srmc(&["fmt", "--color", "never", &broken, &messy], None);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert_eq!(err.matches("[E001] Error").count(), 2, "{err}");
    assert!(err.contains("broken.srm:2:"), "{err}");
    assert!(err.contains("was left unchanged"), "{err}");
    assert_eq!(read(&broken), broken_text.as_bytes());
    assert_eq!(String::from_utf8(read(&messy)).unwrap(), TIDY);
}

#[test]
fn a_file_that_is_not_utf8_is_reported_and_left_untouched() {
    let dir = temp_dir("fmt_not_utf8");
    let bytes = b"RULE A (strength = 1) THEN Action = \xff\n";
    let file = write(&dir, "latin1.srm", bytes);
    let o = srmc(&["fmt", "--color", "never", &file], None);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("E004"), "{}", stderr(&o));
    assert_eq!(read(&file), bytes);
}

#[test]
fn a_missing_file_is_an_io_error() {
    let dir = temp_dir("fmt_missing");
    let missing = dir.join("missing.srm");
    let messy = write(&dir, "messy.srm", MESSY);
    let o = srmc(&["fmt", missing.to_str().unwrap(), &messy], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("[E006] Error: cannot read `"),
        "{}",
        stderr(&o)
    );
    assert_eq!(String::from_utf8(read(&messy)).unwrap(), TIDY);
}

#[test]
fn at_least_one_file_is_required() {
    let o = srmc(&["fmt"], None);
    assert_eq!(code(&o), 2);
}
