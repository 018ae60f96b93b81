//! A compiled program read back as rules: `srmc disasm --rules` prints the
//! rule file a `.srmb` reads back as (golden, and building it gives the
//! same bytes), and the commands that read rules take a `.srmb` as those
//! rules: `check` (with `--expect`), `diff`, `explain`.

use crate::util::{build, code, root, srmc, stderr, stdout, temp_dir};

#[test]
fn programs_print_as_rules_that_build_to_the_same_bytes() {
    let dir = temp_dir("read_back_golden");
    insta::glob!("programs/*.srm", |path| {
        let src = std::fs::read_to_string(path).unwrap();
        let name = path.file_stem().unwrap().to_str().unwrap();
        let program = build(&dir, name, &src);
        let o = srmc(&["disasm", "--rules", &program], None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let text = stdout(&o).replace(dir.to_str().unwrap(), "<dir>");
        let again = build(&dir, &format!("{name}_again"), &stdout(&o));
        assert_eq!(
            std::fs::read(&again).unwrap(),
            std::fs::read(&program).unwrap(),
            "{name}: the printed rules build to another program"
        );
        insta::assert_snapshot!(format!("{src}\n---- srmc disasm --rules ----\n{text}"));
    });
}

#[test]
fn commands_that_read_rules_read_a_program_as_its_rules() {
    let dir = temp_dir("read_back_commands");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let program = build(&dir, "apriori", &apriori);

    let o = srmc(
        &["check", &program, "--expect", "examples/requirements.srm"],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).ends_with("0 errors, 0 warnings in 2 files; 3 expectations proved\n"),
        "{}",
        stderr(&o)
    );

    let o = srmc(
        &["diff", "stdlib/apriori.srm", &program, "--exit-code"],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!("+++ new: {program} as rules (8 rules)")),
        "{}",
        stdout(&o)
    );
    assert!(stdout(&o).contains("8 alike, 0 changed"), "{}", stdout(&o));

    let state = "tests/e2e/states/team.toml";
    let from_rules = srmc(&["explain", "stdlib/apriori.srm", "--state", state], None);
    let from_program = srmc(&["explain", &program, "--state", state], None);
    assert_eq!(code(&from_program), 0, "{}", stderr(&from_program));
    // The same explanation, but for the file named and the rules' lines.
    let explained = |o| without_lines(stdout(o).split_once("\n\n").unwrap().1);
    assert!(stdout(&from_program).contains("fires: ApproachSeenTarget"));
    assert_eq!(explained(&from_program), explained(&from_rules));

    // `srmc fmt` writes rule files, so it leaves a program alone.
    let bytes = std::fs::read(&program).unwrap();
    let o = srmc(&["fmt", &program], None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("`srmc disasm --rules`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&program).unwrap(), bytes);

    // A program's diagnostics point into the rules it reads back as, which
    // `srmc disasm --rules` prints with the same lines.
    let shadowed = build(
        &dir,
        "shadowed",
        "RULE A (strength = 0.9) IF Stall = true THEN Action = ConsumeTarget\n\
         RULE B (strength = 0.5) IF Stall = true THEN Action = MoveStraight (Speed = 0.3)\n",
    );
    let o = srmc(&["check", "--color", "never", &shadowed], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("{shadowed} as rules:7:")),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("can never fire"), "{}", stderr(&o));
    let printed = stdout(&srmc(&["disasm", "--rules", &shadowed], None));
    assert!(
        printed.lines().nth(6).unwrap().starts_with("RULE B"),
        "{printed}"
    );
}

#[test]
fn a_program_of_another_vocabulary_reads_back_with_it_named() {
    let dir = temp_dir("read_back_vocab");
    let vocab = dir.join("arm.srm");
    std::fs::write(
        &vocab,
        "PLATFORM Arm\nSENSOR Holding : bool\nSENSOR Load : real [0, 5] kg\n\
         ACTION Grab\nACTION Drop\n",
    )
    .unwrap();
    let program = build(
        &dir,
        "arm_rules",
        "USE \"arm.srm\"\n\
         RULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n\
         RULE D (strength = 0.75) IF Holding = true AND Load > 4 THEN Action = Drop\n",
    );
    let o = srmc(&["check", "--color", "never", &program], None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("[E703]"), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "`srmc disasm --rules {program} --vocab VOCAB.srm`"
        )),
        "{}",
        stderr(&o)
    );

    let vocab = vocab.to_str().unwrap();
    let o = srmc(&["disasm", "--rules", &program, "--vocab", vocab], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains(&format!("USE \"{vocab}\"\n")), "{text}");
    assert!(
        text.contains("IF    ( Holding = true AND\n        Load > 4 )"),
        "{text}"
    );
    let again = build(&dir, "arm_again", &text);
    assert_eq!(
        std::fs::read(&again).unwrap(),
        std::fs::read(&program).unwrap()
    );
}

/// A program `srmc build` cannot make (here, a strength above 1) loads and
/// runs, but is no rules: E713, labelled on its payload, exit 1.
#[test]
fn a_program_no_rules_can_say_is_a_coded_error() {
    let dir = temp_dir("read_back_unreadable");
    let vocab = srm_compiler::check::standard_vocabulary();
    let rule = srm_runtime::RuleSpec {
        name: "Eager".into(),
        strength: 1.5,
        action: vocab.action("ConsumeTarget").unwrap(),
        params: vec![],
        own: vec![],
        groups: vec![],
        witness: None,
    };
    let signature = srm_compiler::lower::signature(&vocab);
    let program = srm_runtime::Program::build(vocab.hash(), signature, &[rule]).unwrap();
    let path = dir.join("eager.srmb");
    std::fs::write(&path, program.to_bytes()).unwrap();
    let path = path.to_str().unwrap();

    for args in [
        &["check", "--color", "never", path][..],
        &["disasm", "--rules", "--color", "never", path],
    ] {
        let o = srmc(args, None);
        assert_eq!(code(&o), 1, "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("[E713] Error"), "{err}");
        assert!(err.contains("strength 1.5 is outside [0, 1]"), "{err}");
        assert!(err.contains(&format!("{path} as fields")), "{err}");
    }
    // Its table prints as it is.
    let o = srmc(&["disasm", path], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("Eager  1.5"), "{}", stdout(&o));
}

/// `text` without its `(line N)` references.
fn without_lines(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find(" (line ") {
        out.push_str(&rest[..i]);
        let after = &rest[i + " (line ".len()..];
        rest = after.split_once(')').map_or("", |(_, r)| r);
    }
    out.push_str(rest);
    out
}
