//! `srmc check`: exit codes, text and JSON reports, `--deny warnings`,
//! `--explain`, standard input, several files, and files that cannot be read
//! or are not UTF-8.

use crate::util::{code, root, srmc, stderr, stdout, temp_dir};

/// The JSON objects of `--format json` output.
fn json_lines(o: &std::process::Output) -> Vec<serde_json::Value> {
    stdout(o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

const THREE_ERRORS: &str = "RULE A (strength = 2) IF Stal = false THEN Action = ConsumeTarget\n\
                            RULE B (strength = 0.5) THEN Action = Jump\n";

const ONE_WARNING: &str =
    "RULE A (strength = 0.5) IF EXIST (Range <= 4) THEN Action = ConsumeTarget\n";

#[test]
fn clean_files_exit_0_with_a_summary() {
    let o = srmc(
        &["check", "examples/paper_rule.srm", "stdlib/pioneer3at.srm"],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stderr(&o), "0 errors, 0 warnings in 2 files\n");
    assert_eq!(stdout(&o), "");
}

#[test]
fn all_errors_of_a_file_are_reported_at_once_with_exit_1() {
    let dir = temp_dir("check_errors");
    let file = dir.join("bad.srm");
    std::fs::write(&file, THREE_ERRORS).unwrap();
    let o = srmc(&["check", "--color", "never", file.to_str().unwrap()], None);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    for c in ["[E306]", "[E201]", "[E202]"] {
        assert!(err.contains(c), "{c} missing in\n{err}");
    }
    assert!(err.contains("bad.srm:1:20"), "{err}");
    assert!(err.contains("did you mean `Stall`?"), "{err}");
    assert!(err.ends_with("3 errors, 0 warnings in 1 file\n"), "{err}");
    assert!(!err.contains('\x1b'), "no colour with --color never");
}

#[test]
fn several_files_are_all_checked_and_counted() {
    let dir = temp_dir("check_several");
    let (bad, warn) = (dir.join("bad.srm"), dir.join("warn.srm"));
    std::fs::write(&bad, THREE_ERRORS).unwrap();
    std::fs::write(&warn, ONE_WARNING).unwrap();
    let o = srmc(
        &[
            "check",
            bad.to_str().unwrap(),
            "examples/paper_rule.srm",
            warn.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(err.contains("[W401]"), "{err}");
    assert!(err.ends_with("3 errors, 1 warning in 3 files\n"), "{err}");
}

#[test]
fn warnings_pass_unless_denied() {
    let dir = temp_dir("check_deny");
    let file = dir.join("warn.srm");
    std::fs::write(&file, ONE_WARNING).unwrap();
    let path = file.to_str().unwrap();
    let o = srmc(&["check", path], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains("Warning: this test of `Range` always holds"));
    let o = srmc(&["check", "--deny", "warnings", path], None);
    assert_eq!(code(&o), 1);
    let o = srmc(
        &["check", "--deny", "warnings", "examples/paper_rule.srm"],
        None,
    );
    assert_eq!(code(&o), 0);
}

#[test]
fn json_reports_one_object_per_diagnostic_on_stdout() {
    let o = srmc(&["check", "--format", "json", "-"], Some(THREE_ERRORS));
    assert_eq!(code(&o), 1);
    assert_eq!(stderr(&o), "", "JSON mode keeps standard error quiet");
    let lines = json_lines(&o);
    assert_eq!(lines.len(), 3);
    let first = &lines[0];
    assert_eq!(first["file"], "<stdin>");
    assert_eq!(first["code"], "E306");
    assert_eq!(first["severity"], "error");
    let label = &first["labels"][0];
    assert_eq!(
        (label["start"].as_u64(), label["end"].as_u64()),
        (Some(19), Some(20))
    );
    assert_eq!(label["from"]["line"], 1);
    assert_eq!(label["from"]["column"], 20);
    assert_eq!(label["primary"], true);
    assert_eq!(lines[1]["help"], "did you mean `Stall`?");
    let (bad, fix) = (&lines[1]["labels"][0], &lines[1]["fix"]);
    assert_eq!(fix["replacement"], "Stall", "the fix puts the name in");
    assert_eq!((&fix["start"], &fix["end"]), (&bad["start"], &bad["end"]));
    assert_eq!(first.get("fix"), None, "no fix where none is sure");
    assert_eq!(lines[2]["labels"][0]["from"]["line"], 2);
}

#[test]
fn crlf_files_are_labelled_on_the_right_line_and_column() {
    let dir = temp_dir("check_crlf");
    let file = dir.join("crlf.srm");
    std::fs::write(
        &file,
        "// 30°\r\nRULE R (strength = 0.5)\r\nIF Stal = false\r\nTHEN Action = ConsumeTarget\r\n",
    )
    .unwrap();
    let o = srmc(&["check", "--format", "json", file.to_str().unwrap()], None);
    assert_eq!(code(&o), 1);
    let lines = json_lines(&o);
    assert_eq!(lines.len(), 1);
    let from = &lines[0]["labels"][0]["from"];
    assert_eq!(
        (from["line"].as_u64(), from["column"].as_u64()),
        (Some(3), Some(4))
    );
    let o = srmc(&["check", "--color", "never", file.to_str().unwrap()], None);
    let err = stderr(&o);
    assert!(err.contains("crlf.srm:3:4"), "{err}");
    let text: Vec<&str> = err.lines().collect();
    let at = text
        .iter()
        .position(|l| l.contains("IF Stal = false"))
        .expect("the line is shown");
    let column = text[at].find("Stal").unwrap();
    assert_eq!(
        text[at + 1].as_bytes()[column],
        b'^',
        "the marker is under `Stal`:\n{err}"
    );
}

#[test]
fn standard_input_is_named_and_resolves_use_from_the_current_directory() {
    let src = "USE \"stdlib/pioneer3at.srm\"\nRULE R (strength = 0.5) IF Stall = true THEN Action = ConsumeTarget\n";
    let o = srmc(&["check", "-"], Some(src));
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = srmc(
        &["check", "--color", "never", "-"],
        Some("RULE R (strength = 0.5) IF Stal = true THEN Action = ConsumeTarget"),
    );
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("<stdin>:1:28"), "{}", stderr(&o));
}

#[test]
fn use_paths_are_relative_to_the_using_file() {
    let dir = temp_dir("check_use");
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::write(
        dir.join("robots/arm.srm"),
        "PLATFORM Arm\nSENSOR Holding : bool\nACTION Grab\n",
    )
    .unwrap();
    let rules = dir.join("rules.srm");
    std::fs::write(
        &rules,
        "USE \"robots/arm.srm\"\nRULE R (strength = 0.5) IF Holding = false THEN Action = Grab\n",
    )
    .unwrap();
    let o = srmc(&["check", rules.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    std::fs::write(
        &rules,
        "USE \"robots/leg.srm\"\nRULE R (strength = 0.5) IF Holding = false THEN Action = Grab\n",
    )
    .unwrap();
    let o = srmc(
        &["check", "--color", "never", rules.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("[E107] Error: cannot read vocabulary `robots/leg.srm`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn unreadable_files_exit_2_and_the_others_are_still_checked() {
    let dir = temp_dir("check_unreadable");
    let o = srmc(
        &[
            "check",
            "no/such/file.srm",
            "examples/paper_rule.srm",
            dir.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(
        err.contains("[E006] Error: cannot read `no/such/file.srm`: "),
        "{err}"
    );
    assert!(
        err.contains(&format!("[E006] Error: cannot read `{}`: ", dir.display())),
        "a directory: {err}"
    );
    assert!(
        err.ends_with("0 errors, 0 warnings in 1 file; 2 files not read\n"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");

    // In JSON, an unreadable file is a line of its own, in file order.
    let o = srmc(
        &["check", "--format", "json", "no/such/file.srm", "-"],
        Some(THREE_ERRORS),
    );
    assert_eq!(code(&o), 2);
    assert_eq!(stderr(&o), "", "JSON mode keeps standard error quiet");
    let lines = json_lines(&o);
    assert_eq!(lines.len(), 4);
    let first = &lines[0];
    assert_eq!(
        (&first["file"], &first["code"], &first["severity"]),
        (&"no/such/file.srm".into(), &"E006".into(), &"error".into())
    );
    assert!(
        first["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("cannot read `no/such/file.srm`: ")),
        "{first}"
    );
    assert_eq!(first["labels"], serde_json::json!([]));
    assert_eq!(lines[1]["file"], "<stdin>");
}

#[test]
fn a_file_that_is_not_utf8_gets_e004_at_the_bad_byte() {
    let dir = temp_dir("check_utf8");
    let file = dir.join("latin1.srm");
    let mut bytes = b"// caf".to_vec();
    bytes.push(0xe9);
    bytes.extend(b"\nRULE R (strength = 0.5) THEN Action = ConsumeTarget\n");
    std::fs::write(&file, bytes).unwrap();
    let o = srmc(&["check", "--format", "json", file.to_str().unwrap()], None);
    assert_eq!(code(&o), 1);
    let lines = json_lines(&o);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0]["code"], "E004");
    assert_eq!(
        lines[0]["message"],
        "the file is not UTF-8: byte 0xe9 at offset 6"
    );
    assert_eq!(lines[0]["labels"][0]["start"], 6);
    let o = srmc(&["check", "--color", "never", file.to_str().unwrap()], None);
    assert!(
        stderr(&o).contains("[E004] Error: the file is not UTF-8"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn explain_prints_the_code_summary_and_explanation() {
    let o = srmc(&["check", "--explain", "E301"], None);
    assert_eq!(code(&o), 0);
    let out = stdout(&o);
    assert!(
        out.starts_with("E301: operator does not fit the type\n\n"),
        "{out}"
    );
    assert!(out.contains("`= [lo, hi]`"), "{out}");
    let o = srmc(&["check", "--explain", "w404"], None);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).starts_with("W404: "));
}

#[test]
fn usage_errors_exit_2() {
    let o = srmc(&["check", "--explain", "E999"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("unknown diagnostic code `E999`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(code(&srmc(&["check"], None)), 2, "no file");
    assert_eq!(
        code(&srmc(
            &["check", "--format", "xml", "examples/paper_rule.srm"],
            None
        )),
        2
    );
    assert_eq!(
        code(&srmc(
            &["check", "--explain", "E301", "examples/paper_rule.srm"],
            None
        )),
        2
    );
}

#[test]
fn colour_is_on_only_when_asked_or_on_a_terminal() {
    let o = srmc(&["check", "--color", "always", "-"], Some(ONE_WARNING));
    assert!(stderr(&o).contains('\x1b'), "colour asked for");
    let o = srmc(&["check", "-"], Some(ONE_WARNING));
    assert!(
        !stderr(&o).contains('\x1b'),
        "auto: standard error is a pipe here"
    );
}

#[test]
fn an_endless_input_is_refused_and_a_byte_order_mark_ignored() {
    let o = srmc(&["check", "/dev/zero"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("cannot read `/dev/zero`: larger than 64 MiB"),
        "{}",
        stderr(&o)
    );

    let dir = temp_dir("check_bom");
    let file = dir.join("bom.srm");
    let rules = std::fs::read_to_string(root().join("examples/paper_rule.srm")).unwrap();
    std::fs::write(&file, format!("\u{feff}{rules}")).unwrap();
    let o = srmc(&["check", file.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}
