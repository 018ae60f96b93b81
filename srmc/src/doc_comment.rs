//! The comment a vocabulary gives a declaration: beside it on its line, or
//! in the comment lines just above it (up to a heading such as `// ----
//! actions ----`, which is a section's). Hover shows it, and `srmc vocab`.

/// The comment of the `kind` (`SENSOR`, `TRACK`, `ACTION`) declaration of
/// `name` in the first of `sources` that declares it, as one paragraph;
/// `None` without one.
pub fn of(sources: &[&str], kind: &str, name: &str) -> Option<String> {
    for source in sources {
        let lines: Vec<&str> = source.lines().collect();
        let declares = |line: &str| {
            let mut words = line.split(|c: char| c.is_whitespace() || c == '(' || c == ':');
            words.next() == Some(kind) && words.find(|w| !w.is_empty()) == Some(name)
        };
        let Some(i) = lines.iter().position(|l| declares(l)) else {
            continue;
        };
        if let Some((_, beside)) = lines[i].split_once("//") {
            return Some(beside.trim().to_string());
        }
        // A heading (`// ---- actions ----`) is a section's, not this one's.
        let heading = |c: &&str| c.starts_with("--") && c.ends_with("--");
        let above: Vec<&str> = lines[..i]
            .iter()
            .rev()
            .map_while(|l| l.trim().strip_prefix("//").map(str::trim))
            .take_while(|c| !heading(c))
            .collect();
        return (!above.is_empty()).then(|| above.into_iter().rev().collect::<Vec<_>>().join(" "));
    }
    None
}
