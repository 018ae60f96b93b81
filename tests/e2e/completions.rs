//! `srmc completions SHELL`: a script for every shell clap_complete knows,
//! and bash's completes subcommands and flags.

use crate::util::{code, srmc, stderr, stdout, temp_dir};

#[test]
fn every_shell_gets_a_script_naming_the_subcommands() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = srmc(&["completions", shell], None);
        assert_eq!(code(&o), 0, "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for sub in ["check", "prune", "evolve", "sim"] {
            assert!(script.contains(sub), "{shell} lacks {sub}");
        }
    }
    let o = srmc(&["completions", "tcsh"], None);
    assert_eq!(code(&o), 2);
}

#[test]
fn bash_completes_subcommands_and_flags() {
    let dir = temp_dir("completions");
    let script = dir.join("srmc.bash");
    std::fs::write(&script, stdout(&srmc(&["completions", "bash"], None))).unwrap();
    let complete = |words: &str| {
        let n = words.split_whitespace().count() - usize::from(!words.ends_with(' '));
        let program = format!(
            "source {}; COMP_WORDS=({words}); COMP_CWORD={n}; COMP_LINE='{words}'; COMP_POINT=${{#COMP_LINE}}; _srmc srmc \"${{COMP_WORDS[$COMP_CWORD]}}\" \"${{COMP_WORDS[$COMP_CWORD-1]}}\"; echo \"${{COMPREPLY[@]}}\"",
            script.display()
        );
        let o = std::process::Command::new("bash")
            .args(["-c", &program])
            .output()
            .expect("bash runs");
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    assert_eq!(complete("srmc pru"), "prune");
    let flags = complete("srmc prune --tol");
    assert_eq!(flags, "--tolerance");
}
