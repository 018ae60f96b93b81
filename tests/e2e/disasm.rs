//! `srmc disasm`: golden tables of the programs in `programs/` (each
//! snapshot shows the source, then the table), and every damaged file an
//! error with exit 1.

use crate::util::{srmc, stderr, stdout, temp_dir};

fn code(o: &std::process::Output) -> i32 {
    o.status.code().expect("srmc exits normally")
}

/// Builds `src` into `dir/name.srmb` and returns its path.
fn build(dir: &std::path::Path, name: &str, src: &str) -> String {
    let rules = dir.join(format!("{name}.srm"));
    std::fs::write(&rules, src).unwrap();
    let out = dir.join(format!("{name}.srmb"));
    let o = srmc(
        &[
            "build",
            rules.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    out.to_str().unwrap().to_string()
}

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

#[test]
fn damaged_files_are_clear_errors() {
    let dir = temp_dir("disasm_damaged");
    let program = build(&dir, "paper", include_str!("../../examples/paper_rule.srm"));
    let bytes = std::fs::read(&program).unwrap();
    let write = |name: &str, b: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, b).unwrap();
        p.to_str().unwrap().to_string()
    };
    let mut newer = bytes.clone();
    newer[4] = 9;
    let mut flipped = bytes.clone();
    *flipped.last_mut().unwrap() ^= 1;
    let cases = [
        (
            write("cut.srmb", &bytes[..bytes.len() - 10]),
            "the program is truncated",
        ),
        (
            write("head.srmb", &bytes[..12]),
            "shorter than the 32-byte header",
        ),
        (
            write(
                "text.srmb",
                b"RULE A (strength = 1) THEN Action = ConsumeTarget",
            ),
            "does not start with `SRMB`",
        ),
        (
            write("newer.srmb", &newer),
            "format version 9 is not supported",
        ),
        (write("flipped.srmb", &flipped), "checksum"),
    ];
    for (path, expected) in cases {
        let o = srmc(&["disasm", &path], None);
        assert_eq!(code(&o), 1, "{path}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{path}: {}", stderr(&o));
        assert_eq!(stdout(&o), "");
    }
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
