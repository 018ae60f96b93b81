//! `srmc build`: a checked file becomes a loadable program; a file with
//! errors is refused and nothing is written.

use crate::util::{code, srmc, stderr, temp_dir};

#[test]
fn a_clean_file_builds_a_program_that_loads() {
    let dir = temp_dir("build_clean");
    let out = dir.join("paper.srmb");
    let o = srmc(
        &[
            "build",
            "examples/paper_rule.srm",
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains("1 rule,"), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    let vocab = srm_compiler::check::standard_vocabulary();
    let p = srm_runtime::Program::from_bytes(&bytes, Some(vocab.hash())).unwrap();
    assert_eq!(
        (p.n_rules(), p.rule_name(0), p.strengths()),
        (1, "AvdFrontRobot", &[0.85][..])
    );
}

/// `-o NAME.h` writes the program as a C header: an array named after the
/// file, holding the bytes `-o NAME.srmb` writes.
#[test]
fn an_output_named_h_is_a_c_header_of_the_same_bytes() {
    let dir = temp_dir("build_header");
    let (srmb, header) = (dir.join("rules.srmb"), dir.join("my-rules.h"));
    for out in [&srmb, &header] {
        let o = srmc(
            &["build", "stdlib/apriori.srm", "-o", out.to_str().unwrap()],
            None,
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let bytes = std::fs::read(&srmb).unwrap();
    let text = std::fs::read_to_string(&header).unwrap();
    let decl = format!("static const uint8_t my_rules_srmb[{}] = {{\n", bytes.len());
    let (head, body) = text.split_once(&decl).expect("the array");
    assert!(
        head.contains("built from `stdlib/apriori.srm`: 8 rules,"),
        "{head}"
    );
    assert!(head.contains("srm_robot_load(my_rules_srmb, sizeof my_rules_srmb,"));
    let (body, tail) = body.split_once("};").unwrap();
    let read: Vec<u8> = body
        .split([',', '\n', ' '])
        .filter(|b| !b.is_empty())
        .map(|b| u8::from_str_radix(b.trim_start_matches("0x"), 16).unwrap())
        .collect();
    assert_eq!(read, bytes);
    assert_eq!(tail, "\n\n#endif /* SRM_MY_RULES_SRMB_H */\n");
    // C++ names its headers so too.
    let cpp = dir.join("rules.HPP");
    let o = srmc(
        &["build", "stdlib/apriori.srm", "-o", cpp.to_str().unwrap()],
        None,
    );
    assert!(stderr(&o).contains("(a C header)"), "{}", stderr(&o));
    let text = std::fs::read_to_string(&cpp).unwrap();
    assert!(text.contains("static const uint8_t rules_srmb["), "{text}");
}

#[test]
fn the_output_defaults_to_the_rule_file_with_srmb() {
    let dir = temp_dir("build_default");
    let rules = dir.join("rules.srm");
    std::fs::copy(crate::util::root().join("examples/paper_rule.srm"), &rules).unwrap();
    let o = srmc(&["build", rules.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(dir.join("rules.srmb").exists());
}

#[test]
fn errors_refuse_the_build_and_write_nothing() {
    let dir = temp_dir("build_errors");
    let (rules, out) = (dir.join("bad.srm"), dir.join("bad.srmb"));
    std::fs::write(
        &rules,
        "RULE A (strength = 0.5) IF Stal = false THEN Action = ConsumeTarget\n",
    )
    .unwrap();
    let o = srmc(
        &[
            "build",
            "--color",
            "never",
            rules.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("[E201]") && stderr(&o).contains("has 1 error"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

#[test]
fn unreadable_input_and_stdin_without_output_are_usage_errors() {
    let o = srmc(&["build", "no/such/file.srm"], None);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));
    let o = srmc(&["build", "-"], None);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("-o FILE"), "{}", stderr(&o));
    let dir = temp_dir("build_stdin");
    let out = dir.join("a.srmb");
    let o = srmc(
        &["build", "-", "-o", out.to_str().unwrap()],
        Some("RULE A (strength = 1) THEN Action = ConsumeTarget"),
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(out.exists());
}

#[test]
fn the_output_may_not_be_the_rule_file() {
    let dir = temp_dir("build_over_itself");
    let rules = dir.join("r.srm");
    let text = "RULE R (strength = 0.5)\nTHEN  Action = ConsumeTarget\n";
    std::fs::write(&rules, text).unwrap();
    let path = rules.to_str().unwrap();
    let o = srmc(&["build", path, "-o", path], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("is the rule file itself"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&rules).unwrap(), text);
}
