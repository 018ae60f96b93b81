//! What may be typed at the cursor, from the tokens of the rule or
//! expectation before it: sensors in a condition, track attributes inside
//! `EXIST ( ... )`, the values of the feature just tested, actions after
//! `Action =` (and in an expectation's set of them), the parameters of the
//! action being called, and keywords between items.

use lsp_types::{CompletionItem, CompletionItemKind};
use srm_compiler::check::describe;
use srm_compiler::lex::{self, Tok};
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};

/// The completions at byte `offset` of `text`, against `vocab`.
pub fn at(text: &str, vocab: &Vocabulary, offset: usize) -> Vec<CompletionItem> {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let tokens: Vec<_> = lex::tokens(&text[..offset])
        .into_iter()
        .filter(|t| !t.tok.is_trivia())
        .collect();
    // The word being typed is what the completion replaces, not context.
    let typed = matches!(tokens.last(), Some(t) if t.tok == Tok::Ident && t.span.end == offset);
    let before = &tokens[..tokens.len() - typed as usize];
    let item = before
        .iter()
        .rposition(|t| t.tok.starts_item())
        .map_or(&before[..0], |i| &before[i..]);
    let word = |t: &lex::Token| &text[t.span.clone()];
    match context(item, &word) {
        Context::Sensors => features(&vocab.sensors, CompletionItemKind::VARIABLE)
            .chain(keywords(&["EXIST", "NOT EXIST"]))
            .collect(),
        Context::TrackAttrs => features(&vocab.tracks, CompletionItemKind::FIELD).collect(),
        Context::Values { feature, in_exist } => {
            let features = if in_exist {
                &vocab.tracks
            } else {
                &vocab.sensors
            };
            let values = match features.iter().find(|f| f.name == feature).map(|f| &f.ty) {
                Some(FeatureType::Enum(values)) => values.clone(),
                Some(FeatureType::Bool) => vec!["false".into(), "true".into()],
                _ => vec![],
            };
            values
                .into_iter()
                .map(|v| completion(v, CompletionItemKind::ENUM_MEMBER, Some(feature.clone())))
                .collect()
        }
        Context::Actions => vocab
            .actions
            .iter()
            .map(|a| {
                let params: Vec<_> = a.params.iter().map(|p| p.name.as_str()).collect();
                let detail = (!params.is_empty()).then(|| format!("({})", params.join(", ")));
                completion(a.name.clone(), CompletionItemKind::FUNCTION, detail)
            })
            .collect(),
        Context::Params { action, given } => vocab
            .actions
            .iter()
            .find(|a| a.name == action)
            .map(|a| {
                let open = a.params.iter().filter(|p| !given.contains(&p.name));
                features_of(open, CompletionItemKind::PROPERTY).collect()
            })
            .unwrap_or_default(),
        Context::Asks { params_only } => {
            let mut seen = Vec::new();
            let params = (vocab.actions.iter().flat_map(|a| &a.params))
                .filter(|p| {
                    let new = !seen.contains(&&p.name);
                    seen.push(&p.name);
                    new
                })
                .collect::<Vec<_>>();
            let words: &[&str] = if params_only {
                &[]
            } else {
                &["Action", "NOT Action"]
            };
            keywords(words)
                .chain(features_of(
                    params.into_iter(),
                    CompletionItemKind::PROPERTY,
                ))
                .collect()
        }
        Context::AfterCondition => keywords(&["AND", "THEN"]).collect(),
        Context::RuleBody => keywords(&["IF", "THEN"]).collect(),
        Context::Items => std::iter::once(new_rule())
            .chain(keywords(&[
                "RULE", "EXPECT", "USE", "SENSOR", "TRACK", "ACTION",
            ]))
            .collect(),
        Context::Nothing => vec![],
    }
}

/// Where the cursor is, as far as completion cares.
#[derive(Debug, PartialEq)]
enum Context {
    Sensors,
    TrackAttrs,
    Values {
        feature: String,
        in_exist: bool,
    },
    Actions,
    Params {
        action: String,
        given: Vec<String>,
    },
    /// What an expectation may ask after `THEN` (the action, or tests of
    /// parameters), or after `AND` there (`params_only`).
    Asks {
        params_only: bool,
    },
    AfterCondition,
    RuleBody,
    Items,
    Nothing,
}

/// The context after `item`, the significant tokens of the current item up
/// to the cursor (empty between items).
fn context<'t>(item: &[lex::Token], word: &impl Fn(&lex::Token) -> &'t str) -> Context {
    let Some(first) = item.first() else {
        return Context::Items;
    };
    let expect = first.tok == Tok::Expect;
    if first.tok != Tok::Rule && !expect {
        return Context::Nothing;
    }
    let then = item.iter().position(|t| t.tok == Tok::Then);
    match then {
        Some(then) if expect => return expected_actions(&item[then + 1..]),
        Some(then) => return action_context(&item[then + 1..], word),
        None => {}
    }
    // In the condition: which EXIST groups are open, what came last.
    let mut exists = Vec::new(); // per open paren: whether it opened an EXIST
    let mut seen_if = false;
    for (i, t) in item.iter().enumerate() {
        match t.tok {
            Tok::If => seen_if = true,
            Tok::LParen => exists.push(i > 0 && item[i - 1].tok == Tok::Exist),
            Tok::RParen => {
                exists.pop();
            }
            _ => {}
        }
    }
    if !seen_if {
        // `RULE Name (strength = s)`, or `EXPECT Name`.
        let head_done = match expect {
            true => item.len() == 2,
            false => item.last().is_some_and(|t| t.tok == Tok::RParen),
        };
        return if head_done {
            Context::RuleBody
        } else {
            Context::Nothing
        };
    }
    let in_exist = exists.contains(&true);
    let n = item.len();
    let last = item[n - 1].tok;
    let tested =
        |k: usize| (n > k && item[n - 1 - k].tok == Tok::Ident).then(|| word(&item[n - 1 - k]));
    match last {
        Tok::If | Tok::And | Tok::LParen if in_exist => Context::TrackAttrs,
        Tok::If | Tok::And | Tok::LParen => Context::Sensors,
        Tok::Eq => match tested(1) {
            Some(feature) => Context::Values {
                feature: feature.to_string(),
                in_exist,
            },
            None => Context::Nothing,
        },
        Tok::LBrace | Tok::Comma => {
            let open = item.iter().rposition(|t| t.tok == Tok::LBrace);
            match open.filter(|&b| b >= 2 && item[b - 1].tok == Tok::Eq) {
                Some(b) if item[b..].iter().all(|t| t.tok != Tok::RBrace) => Context::Values {
                    feature: word(&item[b - 2]).to_string(),
                    in_exist,
                },
                _ => Context::Nothing,
            }
        }
        Tok::Ident | Tok::Number | Tok::RBracket | Tok::RBrace | Tok::RParen => {
            Context::AfterCondition
        }
        _ => Context::Nothing,
    }
}

/// The context after `THEN`: `Action =`, its name, its arguments.
fn action_context<'t>(after: &[lex::Token], word: &impl Fn(&lex::Token) -> &'t str) -> Context {
    match after {
        [] => Context::Nothing,
        [a, eq] if a.tok == Tok::Ident && eq.tok == Tok::Eq => Context::Actions,
        [_, _, _] => Context::Items,
        [_, _, name, open, args @ ..] if open.tok == Tok::LParen => {
            if args.iter().any(|t| t.tok == Tok::RParen) {
                return Context::Items;
            }
            if !matches!(
                args.last().map_or(Tok::LParen, |t| t.tok),
                Tok::LParen | Tok::Comma
            ) {
                return Context::Nothing;
            }
            let given = args
                .windows(2)
                .filter(|w| w[0].tok == Tok::Ident && w[1].tok == Tok::Eq)
                .map(|w| word(&w[0]).to_string())
                .collect();
            Context::Params {
                action: word(name).to_string(),
                given,
            }
        }
        _ => Context::Nothing,
    }
}

/// The context after an expectation's `THEN`: `[NOT] Action =`, an action
/// or a set of them.
fn expected_actions(after: &[lex::Token]) -> Context {
    match after.last() {
        None => return Context::Asks { params_only: false },
        Some(t) if t.tok == Tok::And => return Context::Asks { params_only: true },
        _ => {}
    }
    let after = match after.first() {
        Some(t) if t.tok == Tok::Not => &after[1..],
        _ => after,
    };
    match after {
        [a, eq] if a.tok == Tok::Ident && eq.tok == Tok::Eq => Context::Actions,
        [_, _, open, .., last] if open.tok == Tok::LBrace => match last.tok {
            Tok::LBrace | Tok::Comma => Context::Actions,
            Tok::RBrace => Context::Items,
            _ => Context::Nothing,
        },
        [_, _, open] if open.tok == Tok::LBrace => Context::Actions,
        [_, _, name] if name.tok == Tok::Ident => Context::Items,
        _ => Context::Nothing,
    }
}

/// A whole rule to fill in, laid out as `srmc fmt` lays rules out.
fn new_rule() -> CompletionItem {
    CompletionItem {
        insert_text: Some(
            "RULE Name (strength = 0.5)\nIF    Stall = false\nTHEN  Action = MoveStraight (Speed = 0.5)"
                .to_string(),
        ),
        ..completion(
            "RULE … IF … THEN …".to_string(),
            CompletionItemKind::SNIPPET,
            Some("a new rule".to_string()),
        )
    }
}

fn completion(label: String, kind: CompletionItemKind, detail: Option<String>) -> CompletionItem {
    CompletionItem {
        label,
        kind: Some(kind),
        detail,
        ..CompletionItem::default()
    }
}

fn features(
    all: &[Feature],
    kind: CompletionItemKind,
) -> impl Iterator<Item = CompletionItem> + '_ {
    features_of(all.iter(), kind)
}

fn features_of<'a>(
    features: impl Iterator<Item = &'a Feature> + 'a,
    kind: CompletionItemKind,
) -> impl Iterator<Item = CompletionItem> + 'a {
    features.map(move |f| completion(f.name.clone(), kind, Some(describe::ty(f))))
}

fn keywords<'a>(words: &'a [&'a str]) -> impl Iterator<Item = CompletionItem> + 'a {
    words
        .iter()
        .map(|w| completion(w.to_string(), CompletionItemKind::KEYWORD, None))
}

#[cfg(test)]
mod tests {
    use super::*;
    use srm_compiler::check::standard_vocabulary;

    /// The labels offered where `|` stands.
    fn labels(text: &str) -> Vec<String> {
        let offset = text.find('|').unwrap();
        let text = text.replace('|', "");
        at(&text, &standard_vocabulary(), offset)
            .into_iter()
            .map(|c| c.label)
            .collect()
    }

    proptest::proptest! {
        /// Any text, any offset: completions, never a panic; and hover the same.
        #[test]
        fn any_text_and_offset_is_answered(
            text in "(RULE|IF|THEN|EXIST|NOT|AND|Action|Identity|Stall|TurnLeft|Speed|[(){},=<\\[\\]]|é| |\n|0.5|x){0,30}",
            at_fraction in 0.0..=1.0f64,
        ) {
            let vocab = standard_vocabulary();
            let offset = (text.len() as f64 * at_fraction) as usize;
            let _ = at(&text, &vocab, offset);
            let (file, checked) =
                srm_compiler::check::check_source(&text, &|p| Err(format!("no file {p}")));
            let _ = crate::cmd::lsp::hover::at(&file, &checked.vocab, &[&text], offset);
        }
    }

    #[test]
    fn each_place_offers_what_fits_there() {
        let head = "RULE R (strength = 0.5)\nIF ";
        assert_eq!(
            labels(&format!("{head}|")),
            [
                "Stall",
                "Target_in_gripper",
                "No_of_tracks",
                "EXIST",
                "NOT EXIST"
            ]
        );
        assert_eq!(labels(&format!("{head}Sta|")), labels(&format!("{head}|")));
        assert_eq!(
            labels(&format!("{head}EXIST ( Range < 2 AND |")),
            ["Range", "Bearing", "Orientation", "Identity"]
        );
        assert_eq!(
            labels(&format!("{head}EXIST ( Identity = |")),
            ["Robot", "Target", "Obstacle", "Opening"]
        );
        assert_eq!(
            labels(&format!("{head}EXIST ( Identity = {{Robot, T|")),
            ["Robot", "Target", "Obstacle", "Opening"]
        );
        assert_eq!(labels(&format!("{head}Stall = |")), ["false", "true"]);
        assert_eq!(
            labels(&format!("{head}EXIST ( Range < 2 ) AND |"))[0],
            "Stall"
        );
        assert_eq!(labels(&format!("{head}Stall = true |")), ["AND", "THEN"]);
        assert_eq!(
            labels(&format!("{head}Stall = true THEN Action = |")).len(),
            7
        );
        assert_eq!(
            labels(&format!(
                "{head}Stall = true THEN Action = TurnLeft (Speed = 0.1, |"
            )),
            ["Turn_rate"]
        );
        assert_eq!(labels("|")[..2], ["RULE … IF … THEN …", "RULE"]);
        assert_eq!(labels("RULE R (strength = 0.5)\n|"), ["IF", "THEN"]);
        assert_eq!(
            labels("RULE A (strength = 0.5)\nTHEN Action = ConsumeTarget\n\n|")[1],
            "RULE"
        );
        // The new rule's text is a rule that checks clean, as formatted.
        let rule = new_rule().insert_text.unwrap() + "\n";
        let (_, checked) = srm_compiler::check::check_source(&rule, &|p| Err(p.to_string()));
        assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
        assert_eq!(srm_compiler::format_source(&rule).unwrap(), rule);
        assert!(labels(&format!("{head}Range < |")).is_empty());
    }

    #[test]
    fn expectations_offer_what_rules_do_and_actions_in_sets() {
        assert_eq!(labels("EXPECT E\n|"), ["IF", "THEN"]);
        assert_eq!(labels("EXPECT E IF |")[0], "Stall");
        assert_eq!(labels("EXPECT E IF EXIST ( |")[0], "Range");
        let actions = labels("RULE R (strength = 0.5) IF Stall = true THEN Action = |");
        assert_eq!(actions.len(), 7);
        assert_eq!(labels("EXPECT E IF Stall = true THEN Action = |"), actions);
        assert_eq!(labels("EXPECT E THEN NOT Action = {|"), actions);
        assert_eq!(labels("EXPECT E THEN NOT Action = {TurnLeft, |"), actions);
        assert_eq!(labels("EXPECT E THEN Action = TurnLeft\n|")[2], "EXPECT");
        assert_eq!(labels("EXPECT E THEN Action = {TurnLeft}\n|")[1], "RULE");
        assert_eq!(
            labels("EXPECT E IF Stall = true THEN |"),
            ["Action", "NOT Action", "Speed", "Turn_rate"]
        );
        assert_eq!(
            labels("EXPECT E THEN Action = TurnLeft AND |"),
            ["Speed", "Turn_rate"]
        );
    }
}
