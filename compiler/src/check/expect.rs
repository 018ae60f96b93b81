//! The prover's verdicts on expectations as diagnostics: E501 for one that
//! fails, with the state where it does, W502 for one it could not decide.

use srm_runtime::Percept;

use crate::codes::Code;
use crate::cond::{CheckedExpect, CheckedRule};
use crate::diag::Diagnostic;
use crate::verify::{self, Verdict};
use crate::vocab::{Feature, FeatureType, Vocabulary};

use super::describe;

/// The diagnostic of `verdict` on `expect`, `None` when it holds.
/// `rules_from` names the file of the rules when it is not the
/// expectation's; else the rule that fires in the counterexample is
/// labelled too.
pub fn diagnostic(
    rules: &[CheckedRule],
    expect: &CheckedExpect,
    vocab: &Vocabulary,
    verdict: &Verdict,
    rules_from: Option<&str>,
) -> Option<Diagnostic> {
    let name = match rules_from {
        Some(file) => format!("{}` for `{file}", expect.name),
        None => expect.name.clone(),
    };
    let cx = match verdict {
        Verdict::Holds => return None,
        Verdict::Undecided => {
            return Some(
                Diagnostic::new(
                    Code::ExpectUndecided,
                    format!("expectation `{name}` is neither proved nor refuted"),
                )
                .primary(
                    expect.name_span.clone(),
                    "the search for a failing state gave up",
                )
                .help("narrow its condition, or split it into narrower expectations"),
            );
        }
        Verdict::Fails(cx) => cx,
    };
    let state = format!("it fails when {}", state(&cx.percept, vocab));
    let Some(r) = cx.rule else {
        return Some(
            Diagnostic::new(
                Code::ExpectFails,
                format!(
                    "expectation `{name}` fails: in a state its condition covers, no rule fires"
                ),
            )
            .primary(
                expect.then_span.clone(),
                "no rule is active there, so the robot stands still",
            )
            .help(state),
        );
    };
    let rule = &rules[r];
    let d = Diagnostic::new(
        Code::ExpectFails,
        format!(
            "expectation `{name}` fails: in a state its condition covers, rule `{}` may fire",
            rule.name
        ),
    )
    .primary(
        expect.then_span.clone(),
        format!("`{}` does {} there", rule.name, describe::call(rule, vocab)),
    );
    let tied: Vec<String> = verify::strongest(rules, &cx.percept)
        .into_iter()
        .filter(|&q| q != r)
        .map(|q| format!("`{}`", rules[q].name))
        .collect();
    let fires = match tied.as_slice() {
        [] => "fires there".to_string(),
        _ => format!("fires there, or (a tie) {}", tied.join(" or ")),
    };
    let d = match rules_from {
        None => d.secondary(rule.name_span.clone(), fires),
        Some(_) => d,
    };
    Some(d.help(state))
}

/// A state in words: the own sensors, then the tracks.
pub fn state(p: &Percept, vocab: &Vocabulary) -> String {
    let own = values(&p.sensors, &vocab.sensors);
    let tracks: Vec<String> = (0..p.n_tracks())
        .map(|t| format!("({})", values(p.track(t), &vocab.tracks)))
        .collect();
    match tracks.len() {
        0 => format!("{own}, with no track"),
        1 => format!("{own}, with one track {}", tracks[0]),
        n => format!("{own}, with {n} tracks {}", tracks.join(", ")),
    }
}

/// `Name = value` for each feature, joined by commas.
fn values(values: &[f64], features: &[Feature]) -> String {
    features
        .iter()
        .zip(values)
        .map(|(f, &v)| format!("{} = {}", f.name, value(f, v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A value as a test would name it: `false`, `Target`, `2.5 m`.
fn value(f: &Feature, v: f64) -> String {
    match &f.ty {
        FeatureType::Bool | FeatureType::Enum(_) => {
            f.ty.value_names()
                .get(v as usize)
                .map_or_else(|| describe::num(v), |n| n.to_string())
        }
        FeatureType::Int { .. } | FeatureType::Real { .. } => match &f.unit {
            Some(u) => format!("{} {u}", describe::num(v)),
            None => describe::num(v),
        },
    }
}
