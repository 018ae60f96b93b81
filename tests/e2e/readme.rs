//! The README's rule examples are what `srmc` accepts and how `srmc fmt`
//! lays them out, so the documentation cannot drift from the tool.

use crate::util::{code, root, srmc, stderr, stdout};

/// The README's fenced blocks that hold rules.
fn rule_blocks() -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    readme
        .split("```")
        .skip(1)
        .step_by(2)
        .map(|block| {
            block
                .trim_start_matches(|c: char| c != '\n')
                .trim_start()
                .to_string()
        })
        .filter(|block| block.contains("RULE "))
        .collect()
}

#[test]
fn readme_rules_check_and_are_formatted() {
    let blocks = rule_blocks();
    assert!(blocks.len() >= 2, "{blocks:?}");
    for block in blocks {
        let o = srmc(&["check", "-"], Some(&block));
        assert_eq!(code(&o), 0, "{block}\n{}", stderr(&o));
        assert!(
            stderr(&o).contains("0 errors, 0 warnings"),
            "{block}\n{}",
            stderr(&o)
        );
        let o = srmc(&["fmt", "-"], Some(&block));
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        assert_eq!(stdout(&o), block, "the README's layout is `srmc fmt`'s");
    }
}
