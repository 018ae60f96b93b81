//! `srmc disasm`: golden tables of the programs in `programs/` (each
//! snapshot shows the source, then the table), and every damaged file a
//! coded error with exit 1.

use crate::util::{build, code, srmc, stderr, stdout, temp_dir};

#[test]
fn programs_disassemble_to_their_golden_tables() {
    let dir = temp_dir("disasm_golden");
    insta::glob!("programs/*.srm", |path| {
        let src = std::fs::read_to_string(path).unwrap();
        let name = path.file_stem().unwrap().to_str().unwrap();
        let program = build(&dir, name, &src);
        let o = srmc(&["disasm", &program], None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        insta::assert_snapshot!(format!("{src}\n---- srmc disasm ----\n{}", stdout(&o)));
    });
}

/// Every damaged file is an error with exit 1, its code (`E701` to `E706`,
/// each at least once) and labels on the fields of the file at fault.
#[test]
fn damaged_files_are_coded_errors_labelled_at_the_fault() {
    let dir = temp_dir("disasm_damaged");
    let program = build(&dir, "paper", include_str!("../../examples/paper_rule.srm"));
    let bytes = std::fs::read(&program).unwrap();
    let changed = |at: usize, value: u8| {
        let mut b = bytes.clone();
        b[at] = value;
        b
    };
    // A payload of the right length and checksum that does not decode.
    let mut garbage = bytes.clone();
    garbage[32..].fill(0xff);
    let sum = srm_runtime::hash(&garbage[32..]);
    garbage[24..32].copy_from_slice(&sum.to_le_bytes());
    let mut longer = bytes.clone();
    longer.extend_from_slice(b"xyz");
    let cases: [(&str, Vec<u8>); 9] = [
        ("empty", vec![]),
        ("head", bytes[..12].to_vec()),
        (
            "text",
            b"RULE A (strength = 1) THEN Action = ConsumeTarget".to_vec(),
        ),
        ("newer", changed(4, 9)),
        ("vocabulary", changed(9, bytes[9] ^ 1)),
        ("cut", bytes[..bytes.len() - 10].to_vec()),
        ("longer", longer),
        (
            "flipped",
            changed(bytes.len() - 1, bytes[bytes.len() - 1] ^ 1),
        ),
        ("garbage", garbage),
    ];
    let mut seen = std::collections::BTreeSet::new();
    for (name, damaged) in cases {
        let path = dir.join(format!("{name}.srmb"));
        std::fs::write(&path, damaged).unwrap();
        let o = srmc(
            &["disasm", "--color", "never", path.to_str().unwrap()],
            None,
        );
        assert_eq!(code(&o), 1, "{name}: {}", stderr(&o));
        assert_eq!(stdout(&o), "");
        let err = stderr(&o).replace(dir.to_str().unwrap(), "<dir>");
        seen.extend(
            err.match_indices("[E7")
                .map(|(i, _)| err[i + 1..i + 5].to_string()),
        );
        insta::assert_snapshot!(format!("damaged_{name}"), err);
    }
    let codes: Vec<String> = (1..=6).map(|n| format!("E70{n}")).collect();
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), codes);

    let o = srmc(
        &["disasm", dir.join("missing.srmb").to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));
}

#[test]
fn a_program_of_another_vocabulary_is_refused_unless_named() {
    let dir = temp_dir("disasm_vocab");
    let vocab = dir.join("arm.srm");
    std::fs::write(
        &vocab,
        "PLATFORM Arm\nSENSOR Holding : bool\nACTION Grab\nACTION Drop\n",
    )
    .unwrap();
    let program = build(
        &dir,
        "arm_rules",
        "USE \"arm.srm\"\nRULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n",
    );
    let o = srmc(&["disasm", &program], None);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("compiled against another vocabulary"),
        "{}",
        stderr(&o)
    );
    let o = srmc(
        &["disasm", &program, "--vocab", vocab.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains("G     0.5       false    Grab"),
        "{}",
        stdout(&o)
    );
}
