//! Every place of a document that names what the name under the cursor
//! names (`textDocument/references`), and renaming it there
//! (`textDocument/rename`).
//!
//! Names are compared by what they name ([`cursor::Target`]): `Range` the
//! track attribute is not a sensor called `Range`, and the value `Robot` of
//! `Identity` is no other feature's `Robot`. Renaming is for the names the
//! document owns: its rules and expectations, and what it declares itself
//! (a vocabulary file's sensors, attributes, values, actions and
//! parameters). A name declared in the vocabulary a rule file uses is
//! renamed there, since every file using it would change meaning; the
//! server then renames its uses in the open files that use that vocabulary
//! too ([`vocabulary_name`], [`uses`]), and lists them among its references.

use srm_compiler::ast::{self, Span};
use srm_compiler::lex::{KEYWORDS, Tok};

use super::cursor::{self, Name, Target};

/// Whether `a` and `b` name the same thing.
fn same(a: &Target, b: &Target) -> bool {
    match (a, b) {
        (Target::Rule { name: x, .. }, Target::Rule { name: y, .. })
        | (Target::Expect { name: x, .. }, Target::Expect { name: y, .. })
        | (Target::Sensor(x), Target::Sensor(y))
        | (Target::Track(x), Target::Track(y))
        | (Target::Action(x), Target::Action(y)) => x == y,
        (Target::Value { .. }, Target::Value { .. })
        | (Target::Param { .. }, Target::Param { .. }) => a == b,
        _ => false,
    }
}

/// The names of `file` that name what the name at byte `offset` names, in
/// source order, its declarations among them only with `declarations`;
/// empty when the cursor is on no name (or on a number or a `USE`).
pub fn at(file: &ast::File, offset: usize, declarations: bool) -> Vec<Span> {
    matching(file, offset)
        .into_iter()
        .filter(|n| declarations || !n.declared)
        .map(|n| n.span)
        .collect()
}

/// What the name at `offset` names, if it is a vocabulary's name (a
/// sensor, track attribute, value, action or parameter) that `file`
/// declares: files using `file` use it too.
pub fn vocabulary_name(file: &ast::File, offset: usize) -> Option<Target> {
    let (_, target) = cursor::at(file, offset)?;
    let vocabulary = !matches!(
        target,
        Target::Rule { .. } | Target::Expect { .. } | Target::Use | Target::Number { .. }
    );
    (vocabulary && matching(file, offset).iter().any(|n| n.declared)).then_some(target)
}

/// The places of `file` that use what `target` names (its declarations
/// aside), in source order.
pub fn uses(file: &ast::File, target: &Target) -> Vec<Span> {
    cursor::names(file)
        .into_iter()
        .filter(|n| !n.declared && same(&n.target, target))
        .map(|n| n.span)
        .collect()
}

/// The names of `file` naming what the name at `offset` names.
fn matching(file: &ast::File, offset: usize) -> Vec<Name> {
    let Some((_, target)) = cursor::at(file, offset) else {
        return Vec::new();
    };
    cursor::names(file)
        .into_iter()
        .filter(|n| same(&n.target, &target))
        .collect()
}

/// The span of the name at `offset`, if this document can rename it; else
/// why not.
pub fn renamable(file: &ast::File, offset: usize) -> Result<Span, String> {
    owned(file, offset).map(|(span, _)| span)
}

/// The name at `offset` and what it names, if this document owns it (see
/// the module's documentation); else why not.
fn owned(file: &ast::File, offset: usize) -> Result<(Span, Target), String> {
    let nothing = || "there is no name here to rename".to_string();
    let (span, target) = cursor::at(file, offset).ok_or_else(nothing)?;
    let owned = matches!(target, Target::Rule { .. } | Target::Expect { .. })
        || matching(file, offset).iter().any(|n| n.declared);
    match target {
        Target::Use | Target::Number { .. } => Err(nothing()),
        _ if !owned => Err(format!(
            "`{}` is declared in the vocabulary this file uses: rename it there",
            name_of(&target)
        )),
        _ => Ok((span, target)),
    }
}

/// The spans to replace with `new` to rename the name at `offset`
/// everywhere in `file`; why not, when the document does not own it, `new`
/// is no name (or a keyword), or another name of the same kind is already
/// `new`.
pub fn rename(file: &ast::File, offset: usize, new: &str) -> Result<Vec<Span>, String> {
    let (_, target) = owned(file, offset)?;
    let ident = srm_compiler::lex::tokens(new);
    if ident.len() != 1 || ident[0].tok != Tok::Ident || KEYWORDS.contains(&new) {
        return Err(format!(
            "`{new}` is not a name (a letter or `_`, then letters, digits and `_`, no keyword)"
        ));
    }
    let renamed = renamed_to(&target, new);
    let taken = cursor::names(file).iter().any(|n| {
        n.declared
            && !same(&n.target, &target)
            && renamed.as_ref().is_some_and(|r| same(&n.target, r))
    });
    if taken {
        return Err(format!("`{new}` already names another {}", kind(&target)));
    }
    Ok(at(file, offset, true))
}

/// What a name is, in a message.
fn kind(target: &Target) -> &'static str {
    match target {
        Target::Rule { .. } => "rule",
        Target::Expect { .. } => "expectation",
        Target::Sensor(_) => "sensor",
        Target::Track(_) => "track attribute",
        Target::Value { .. } => "value",
        Target::Action(_) => "action",
        Target::Param { .. } => "parameter",
        Target::Use | Target::Number { .. } => "name",
    }
}

/// `target` with its own name `new`: what a clash would look like.
fn renamed_to(target: &Target, new: &str) -> Option<Target> {
    let new = new.to_string();
    Some(match target.clone() {
        Target::Rule {
            strength, action, ..
        } => Target::Rule {
            name: new,
            strength,
            action,
        },
        Target::Expect { asks, .. } => Target::Expect { name: new, asks },
        Target::Sensor(_) => Target::Sensor(new),
        Target::Track(_) => Target::Track(new),
        Target::Value {
            feature, in_exist, ..
        } => Target::Value {
            feature,
            in_exist,
            value: new,
        },
        Target::Action(_) => Target::Action(new),
        Target::Param { action, .. } => Target::Param { action, param: new },
        Target::Use | Target::Number { .. } => return None,
    })
}

/// The name a target names, as written.
fn name_of(target: &Target) -> &str {
    match target {
        Target::Rule { name, .. } | Target::Expect { name, .. } => name,
        Target::Sensor(n) | Target::Track(n) | Target::Action(n) => n,
        Target::Value { value, .. } => value,
        Target::Param { param, .. } => param,
        Target::Use | Target::Number { .. } => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RULES: &str = "RULE Near (strength = 0.8)\n\
        IF    Stall = false AND EXIST ( Range < 1 AND Identity = Robot )\n\
        THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n\
        RULE Far (strength = 0.5)\n\
        IF    EXIST ( Range > 3 AND Identity = {Robot, Target} )\n\
        THEN  Action = TurnLeft (Speed = 0.5, Turn_rate = 10)\n\
        EXPECT Calm IF Stall = false THEN Speed <= 0.5\n";

    const VOCAB: &str = "PLATFORM Rover\n\
        SENSOR Mode : enum { Idle, Busy }\n\
        TRACK Mode : enum { Idle, Far }\n\
        ACTION Go (Speed : real [0, 1] m/s) NEEDS EXIST (Mode = Far)\n\
        RULE Run (strength = 0.5) IF Mode = Busy AND EXIST (Mode = Far) THEN Action = Go (Speed = 0.5)\n";

    /// The words at the spans of `at(word)` (its `n`th occurrence).
    fn found(text: &str, word: &str, n: usize, declarations: bool) -> Vec<(usize, String)> {
        let (file, _) = srm_compiler::parse(text);
        let offset = text.match_indices(word).nth(n).unwrap().0 + 1;
        at(&file, offset, declarations)
            .into_iter()
            .map(|s| (s.start, text[s].to_string()))
            .collect()
    }

    #[test]
    fn references_are_of_the_same_thing() {
        let starts =
            |word: &str| -> Vec<usize> { RULES.match_indices(word).map(|(i, _)| i).collect() };
        // Both track attributes `Range`, both values `Robot` of `Identity`.
        let range: Vec<usize> = found(RULES, "Range", 1, false)
            .iter()
            .map(|f| f.0)
            .collect();
        assert_eq!(range, starts("Range"));
        assert_eq!(found(RULES, "Robot", 0, false).len(), 2);
        // `Speed` of `TurnLeft` twice, and as the expectation's parameter
        // (of no action named: another target).
        assert_eq!(found(RULES, "Speed", 0, false).len(), 2);
        assert_eq!(found(RULES, "Stall", 1, false).len(), 2);
        assert_eq!(found(RULES, "Near", 0, true), [(5, "Near".to_string())]);
        assert!(
            found(RULES, "Near", 0, false).is_empty(),
            "a rule is only declared"
        );
        assert!(
            found(RULES, "30", 0, true).is_empty(),
            "a number is no name"
        );
        // The sensor `Mode` and the track attribute `Mode` are two names;
        // so are their values `Idle`.
        let mode = found(VOCAB, "Mode", 0, true);
        let sensor = [
            VOCAB.find("Mode").unwrap(),
            VOCAB.find("IF Mode").unwrap() + 3,
        ];
        assert_eq!(mode.iter().map(|f| f.0).collect::<Vec<_>>(), sensor);
        assert_eq!(
            found(VOCAB, "Mode", 1, true).len(),
            3,
            "TRACK, NEEDS and EXIST"
        );
        assert_eq!(found(VOCAB, "Idle", 0, true).len(), 1);
    }

    #[test]
    fn what_the_file_owns_is_renamed_everywhere_in_it() {
        let rename_in = |text: &str, word: &str, n: usize, new: &str| {
            let (file, _) = srm_compiler::parse(text);
            let offset = text.match_indices(word).nth(n).unwrap().0;
            rename(&file, offset, new).map(|spans| {
                let mut out = text.to_string();
                for s in spans.iter().rev() {
                    out.replace_range(s.clone(), new);
                }
                out
            })
        };
        let renamed = rename_in(VOCAB, "Busy", 0, "Working").unwrap();
        assert!(
            renamed.contains("enum { Idle, Working }") && renamed.contains("IF Mode = Working")
        );
        let (_, checked) = srm_compiler::check::check_source(&renamed, &|_| Err("none".into()));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let renamed = rename_in(RULES, "Near", 0, "Close").unwrap();
        assert!(renamed.starts_with("RULE Close (strength"));
        // Names of the standard vocabulary are renamed in its file.
        assert_eq!(
            rename_in(RULES, "Range", 0, "Distance").unwrap_err(),
            "`Range` is declared in the vocabulary this file uses: rename it there"
        );
        assert_eq!(
            rename_in(RULES, "Near", 0, "Far").unwrap_err(),
            "`Far` already names another rule"
        );
        assert_eq!(
            rename_in(VOCAB, "Idle", 0, "Busy").unwrap_err(),
            "`Busy` already names another value"
        );
        // The other `Idle`, of the track attribute, may become `Busy`.
        assert!(rename_in(VOCAB, "Idle", 1, "Busy").is_ok());
        for bad in ["2x", "EXIST", "a b", ""] {
            assert!(
                rename_in(RULES, "Near", 0, bad)
                    .unwrap_err()
                    .contains("is not a name"),
                "{bad}"
            );
        }
        assert!(rename_in(RULES, "30", 0, "x").is_err());
    }
}
