//! Counted words in messages: "1 rule", "3 rules", "2 passes".

/// `n` and `what`, plural unless `n` is 1 (`-es` after an `s`).
pub fn count(n: usize, what: &str) -> String {
    match (n, what.ends_with('s')) {
        (1, _) => format!("1 {what}"),
        (_, true) => format!("{n} {what}es"),
        _ => format!("{n} {what}s"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_read_as_english() {
        assert_eq!(count(1, "rule"), "1 rule");
        assert_eq!(count(0, "rule"), "0 rules");
        assert_eq!(count(3, "pass"), "3 passes");
        assert_eq!(count(1, "pass"), "1 pass");
    }
}
