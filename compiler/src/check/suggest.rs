//! "Did you mean `X`?": the declared name closest to a misspelt one.

use crate::ast::Ident;
use crate::diag::Diagnostic;

/// How similar two names must be (normalized Damerau-Levenshtein, case
/// ignored) for one to be suggested for the other.
const MIN_SIMILARITY: f64 = 0.6;

/// The candidate most similar to `name`, if one is similar enough. A name
/// that differs only in case always qualifies; ties go to the first
/// candidate.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let score = if c.eq_ignore_ascii_case(name) {
            1.0
        } else {
            strsim::normalized_damerau_levenshtein(&lower, &c.to_lowercase())
        };
        if score >= MIN_SIMILARITY && best.is_none_or(|(_, b)| score > b) {
            best = Some((c, score));
        }
    }
    best.map(|(c, _)| c)
}

/// A help line for an unknown `name` among `candidates` (called `what`, such
/// as "sensors"): a suggestion if one is close, else the list of candidates
/// when it is short, else `None`.
pub fn help(name: &str, candidates: &[&str], what: &str) -> Option<String> {
    if let Some(c) = closest(name, candidates.iter().copied()) {
        return Some(format!("did you mean `{c}`?"));
    }
    match candidates {
        [] => Some(format!("the vocabulary declares no {what}")),
        list if list.len() <= 8 => Some(format!(
            "the {what} are {}",
            list.iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        _ => None,
    }
}

/// `d` about the unknown name `id`, with the help of [`help`] and, when a
/// candidate is close, the fix that writes it instead.
pub fn unknown(d: Diagnostic, id: &Ident, candidates: &[&str], what: &str) -> Diagnostic {
    let d = match closest(&id.name, candidates.iter().copied()) {
        Some(c) => d.fix(id.span.clone(), c),
        None => d,
    };
    match help(&id.name, candidates, what) {
        Some(h) => d.help(h),
        None => d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRACKS: [&str; 4] = ["Range", "Bearing", "Orientation", "Identity"];

    #[test]
    fn typos_find_the_intended_name() {
        assert_eq!(closest("Rnage", TRACKS), Some("Range"));
        assert_eq!(closest("Bering", TRACKS), Some("Bearing"));
        assert_eq!(closest("identity", TRACKS), Some("Identity"));
        assert_eq!(closest("Idenity", TRACKS), Some("Identity"));
    }

    #[test]
    fn unrelated_names_get_no_suggestion() {
        assert_eq!(closest("Speed", TRACKS), None);
        assert_eq!(closest("X", TRACKS), None);
        assert_eq!(closest("Range", []), None);
    }

    #[test]
    fn the_help_lists_short_candidate_lists() {
        assert_eq!(
            help("Rnage", &TRACKS, "track attributes").as_deref(),
            Some("did you mean `Range`?")
        );
        assert_eq!(
            help("Speed", &TRACKS, "track attributes").as_deref(),
            Some("the track attributes are `Range`, `Bearing`, `Orientation`, `Identity`")
        );
        assert_eq!(
            help("Speed", &[], "actions").as_deref(),
            Some("the vocabulary declares no actions")
        );
    }
}
