//! Where the name under the cursor is declared: a sensor, track attribute,
//! value, action or parameter in the file itself, in the vocabulary file it
//! `USE`s, or in the standard vocabulary's file; a `USE` goes to the file.

use srm_compiler::ast::{self, Item, Span, TypeExpr};

use super::cursor::{self, Target};

/// A file declarations may be in: its name for the editor and its text.
pub struct Declaring<'t, U> {
    pub uri: U,
    pub text: &'t str,
}

/// The file and span declaring the name at byte `offset` of `file`: the
/// first of `files` (the file itself first) that declares it; for a `USE`,
/// the start of the second, the used file.
pub fn at<'f, U>(
    file: &ast::File,
    offset: usize,
    files: &'f [Declaring<'f, U>],
) -> Option<(&'f Declaring<'f, U>, Span)> {
    let (_, target) = cursor::at(file, offset)?;
    if target == Target::Use {
        return files.get(1).map(|f| (f, 0..0));
    }
    files.iter().find_map(|f| {
        let (parsed, _) = srm_compiler::parse(f.text);
        parsed
            .items
            .iter()
            .find_map(|item| declared(item, &target))
            .map(|span| (f, span))
    })
}

/// The span of the name `target` names, if `item` declares it.
fn declared(item: &Item, target: &Target) -> Option<Span> {
    let is = |id: &ast::Ident, name: &str| (id.name == name).then(|| id.span.clone());
    match (item, target) {
        (Item::Sensor(d), Target::Sensor(name)) | (Item::Track(d), Target::Track(name)) => {
            is(&d.name, name)
        }
        (Item::Action(a), Target::Action(name)) => is(&a.name, name),
        (Item::Action(a), Target::Param { action, param }) if a.name.name == *action => {
            a.params.iter().find_map(|p| is(&p.name, param))
        }
        (
            Item::Sensor(d),
            Target::Value {
                feature,
                in_exist: false,
                value,
            },
        )
        | (
            Item::Track(d),
            Target::Value {
                feature,
                in_exist: true,
                value,
            },
        ) if d.name.name == *feature => match &d.ty {
            TypeExpr::Enum { variants, .. } => variants.iter().find_map(|v| is(v, value)),
            _ => None,
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use srm_compiler::vocab::STANDARD_SOURCE;

    #[test]
    fn names_go_to_their_declarations() {
        let rules = "USE \"mine.srm\"\nRULE Go (strength = 0.8)\n\
            IF Bumped = true AND EXIST ( Identity = Target )\nTHEN Action = ApproachTarget (Speed = 0.5)\n";
        let mine = "SENSOR Bumped : bool\n";
        let (file, _) = srm_compiler::parse(rules);
        let files = [
            Declaring {
                uri: "rules",
                text: rules,
            },
            Declaring {
                uri: "mine",
                text: mine,
            },
            Declaring {
                uri: "std",
                text: STANDARD_SOURCE,
            },
        ];
        let go = |word: &str| {
            let (f, span) = at(&file, rules.find(word).unwrap() + 1, &files)?;
            Some((f.uri, f.text[span].to_string()))
        };
        assert_eq!(go("Bumped"), Some(("mine", "Bumped".into())));
        assert_eq!(go("Identity"), Some(("std", "Identity".into())));
        assert_eq!(go("Target"), Some(("std", "Target".into())));
        assert_eq!(go("ApproachTarget"), Some(("std", "ApproachTarget".into())));
        assert_eq!(go("Speed"), Some(("std", "Speed".into())));
        assert_eq!(go("USE"), Some(("mine", String::new())));
        assert_eq!(go("true"), None, "a bool's values are not declared");
    }
}
