//! Why a rule does not match a state: the first of its tests that fails,
//! read as the engine reads it (a number beyond its declared range as the
//! nearest bound), with the values seen.

use srm_compiler::cond::{CheckedRule, Group, Test, ValueSet};
use srm_compiler::vocab::{Feature, Vocabulary};
use srm_runtime::Percept;

/// A value as the rules write it: a bool or enum by name.
pub fn shown(f: &Feature, v: f64) -> String {
    match f.ty.value_names().get(v as usize) {
        Some(name) if f.ty.cardinality().is_some() => name.to_string(),
        _ => format!("{v}"),
    }
}

/// The values a test admits: `[0, 2.5)`, `{Robot, Target}`.
fn set_text(f: &Feature, set: &ValueSet) -> String {
    match set {
        ValueSet::Range(i) => format!(
            "{}{}, {}{}",
            if i.lo_closed { "[" } else { "(" },
            i.lo,
            i.hi,
            if i.hi_closed { "]" } else { ")" }
        ),
        ValueSet::Members(m) => {
            let names = f.ty.value_names();
            let admitted: Vec<&str> = (0..names.len())
                .filter(|&i| m & (1 << i) != 0)
                .map(|i| names[i])
                .collect();
            format!("{{{}}}", admitted.join(", "))
        }
    }
}

/// Why `t` fails on `values`, if it does (on the value as judged: a
/// number beyond its range as the nearest bound).
fn test_failure(t: &Test, features: &[Feature], values: &[f64], src: &str) -> Option<String> {
    let (f, v) = (&features[t.feature], values[t.feature]);
    (!t.set.contains(f.ty.as_declared(v))).then(|| {
        format!(
            "`{}` fails: {} is {}, not in {}",
            &src[t.span.clone()],
            f.name,
            shown(f, v),
            set_text(f, &t.set)
        )
    })
}

/// Why a rule does not match: the first of its tests or groups, in source
/// order, that fails, with the values seen; for an `EXIST` that no track
/// meets, each track's first failing test.
pub struct Reason {
    pub text: String,
    /// (track, why it fails the group) for each track.
    pub tracks: Vec<(usize, String)>,
}

impl Reason {
    fn plain(text: String) -> Reason {
        Reason {
            text,
            tracks: Vec::new(),
        }
    }
}

/// Why `rule` does not match in `percept` ([`Reason`]); `None` when every
/// test holds.
pub fn why_not(
    rule: &CheckedRule,
    vocab: &Vocabulary,
    percept: &Percept,
    src: &str,
) -> Option<Reason> {
    enum Part<'a> {
        Own(&'a Test),
        Group(&'a Group),
    }
    let c = &rule.condition;
    let mut parts: Vec<(usize, Part)> = c
        .own
        .tests
        .iter()
        .map(|t| (t.span.start, Part::Own(t)))
        .collect();
    parts.extend(c.groups.iter().map(|g| (g.span.start, Part::Group(g))));
    parts.sort_by_key(|(at, _)| *at);
    let tracks = || (0..percept.n_tracks()).map(|t| (t, percept.track(t)));
    for (_, part) in parts {
        match part {
            Part::Own(t) => {
                if let Some(why) = test_failure(t, &vocab.sensors, &percept.sensors, src) {
                    return Some(Reason::plain(why));
                }
            }
            Part::Group(g) => {
                let text = &src[g.span.clone()];
                let judged = |row: &[f64]| -> Vec<f64> {
                    let judge = |(v, f): (&f64, &Feature)| f.ty.as_declared(*v);
                    row.iter().zip(&vocab.tracks).map(judge).collect()
                };
                let meets = tracks()
                    .find(|(_, row)| g.conj.matches(&judged(row)))
                    .map(|(t, _)| t);
                match (g.negated, meets) {
                    (true, Some(t)) => {
                        return Some(Reason::plain(format!("`{text}` fails: track {t} meets it")));
                    }
                    (false, None) if percept.n_tracks() == 0 => {
                        return Some(Reason::plain(format!(
                            "`{text}` fails: there are no tracks"
                        )));
                    }
                    (false, None) => {
                        let mut tests: Vec<&Test> = g.conj.tests.iter().collect();
                        tests.sort_by_key(|t| t.span.start);
                        let tracks = tracks()
                            .map(|(t, row)| {
                                let why = tests
                                    .iter()
                                    .find_map(|x| test_failure(x, &vocab.tracks, row, src));
                                (t, why.unwrap_or_default())
                            })
                            .collect();
                        return Some(Reason {
                            text: format!("`{text}` fails: no track meets it"),
                            tracks,
                        });
                    }
                    _ => {}
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rulegen;
    use rand::Rng;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use srm_compiler::check::{check_source, standard_vocabulary};
    use srm_compiler::lower::lower;
    use srm_compiler::print::print_rule;
    use srm_runtime::Scratch;

    /// On random rulebases and percepts, readings beyond the declared
    /// ranges included, explain reads the tests as the engine does: a rule
    /// it finds a failing test in is exactly one the engine found inactive.
    #[test]
    fn a_reason_is_found_exactly_for_the_rules_that_do_not_match() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut reasons = 0;
        for _ in 0..30 {
            let rules = rulegen::rules(&mut rng, &vocab, 30);
            let src: String = rules.iter().map(|r| print_rule(r) + "\n").collect();
            let (_, checked) = check_source(&src, &|_| Err("no files".into()));
            assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
            let program = lower(&checked.rules, &checked.vocab);
            let mut scratch = Scratch::new(&program);
            for _ in 0..20 {
                let n_tracks = rng.random_range(0..8);
                let view = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                srm_runtime::match_rules(&program, &view, &mut scratch);
                for (r, rule) in checked.rules.iter().enumerate() {
                    let why = why_not(rule, &checked.vocab, &view, &src);
                    assert_eq!(
                        why.is_none(),
                        scratch.is_active(r),
                        "rule {r}: {:?}\n{src}\n{view:?}",
                        why.map(|w| w.text)
                    );
                    reasons += usize::from(why.is_some());
                }
            }
        }
        assert!(reasons > 1000, "only {reasons} rules failed a test");
    }
}
