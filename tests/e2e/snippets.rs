//! The VS Code extension's snippets (`editors/vscode/snippets/srm.json`),
//! expanded with their placeholders' defaults, are rules (or a condition of
//! one) that `srmc check` accepts without a warning and `srmc fmt` leaves
//! as they are.

use crate::util::{code, root, srmc, stderr, stdout};

/// A snippet body with each `${n:default}` replaced by its default.
fn expanded(body: &str) -> String {
    let mut out = String::new();
    let mut rest = body;
    while let Some(at) = rest.find("${") {
        out.push_str(&rest[..at]);
        let inner = &rest[at + 2..];
        let end = inner.find('}').expect("a placeholder ends");
        let (_, default) = inner[..end]
            .split_once(':')
            .expect("a placeholder has a default");
        out.push_str(default);
        rest = &inner[end + 1..];
    }
    out.push_str(rest);
    out
}

#[test]
fn snippets_expand_to_rules_that_check_and_are_formatted() {
    let path = root().join("editors/vscode/snippets/srm.json");
    let snippets: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let snippets = snippets.as_object().unwrap();
    assert!(snippets.len() >= 4);
    for (name, snippet) in snippets {
        let lines: Vec<String> = (snippet["body"].as_array().unwrap().iter())
            .map(|l| expanded(l.as_str().unwrap()))
            .collect();
        let text = lines.join("\n") + "\n";
        let whole = text.starts_with("RULE ") || text.starts_with("EXPECT ");
        // A condition alone is checked inside a rule.
        let file = if whole {
            text.clone()
        } else {
            format!(
                "RULE Snippet (strength = 0.5)\nIF    {text}THEN  Action = MoveStraight (Speed = 0.3)\n"
            )
        };
        let o = srmc(&["check", "-"], Some(&file));
        assert_eq!(code(&o), 0, "{name}:\n{file}\n{}", stderr(&o));
        assert!(
            stderr(&o).contains("0 errors, 0 warnings"),
            "{name}:\n{file}\n{}",
            stderr(&o)
        );
        if whole {
            let o = srmc(&["fmt", "-"], Some(&file));
            assert_eq!(
                stdout(&o),
                file,
                "{name} is laid out as `srmc fmt` lays it out"
            );
        }
    }
}
