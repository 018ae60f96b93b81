//! A file's outline (`textDocument/documentSymbol`) and the names of every
//! rule file of the workspace (`workspace/symbol`): rules with their
//! strength and action, expectations with what they ask, and declarations.

use lsp_types::SymbolKind;
use srm_compiler::ast::{self, Item};

/// An item of a file's outline.
pub struct Entry<'a> {
    /// Its name, with the name's span.
    pub name: &'a ast::Ident,
    /// What it is: `0.8 → Wait` for a rule, `sensor` for a sensor.
    pub detail: String,
    pub kind: SymbolKind,
    /// The whole item.
    pub span: &'a ast::Span,
}

/// The items of `file` that have a name, in source order.
pub fn outline(file: &ast::File) -> Vec<Entry<'_>> {
    let entry = |name, detail: &str, kind, span| Entry {
        name,
        detail: detail.to_string(),
        kind,
        span,
    };
    (file.items.iter())
        .filter_map(|item| {
            Some(match item {
                Item::Rule(r) => Entry {
                    name: &r.name,
                    detail: format!("{} → {}", r.strength.value, r.action.name.name),
                    kind: SymbolKind::FUNCTION,
                    span: &r.span,
                },
                Item::Expect(e) => Entry {
                    name: &e.name,
                    detail: format!("expects {}", srm_compiler::print::print_asks(e)),
                    kind: SymbolKind::PROPERTY,
                    span: &e.span,
                },
                Item::Sensor(d) => entry(&d.name, "sensor", SymbolKind::FIELD, &d.span),
                Item::Track(d) => entry(&d.name, "track attribute", SymbolKind::FIELD, &d.span),
                Item::Action(a) => entry(&a.name, "action", SymbolKind::METHOD, &a.span),
                Item::Platform(id) => entry(id, "platform", SymbolKind::NAMESPACE, &id.span),
                Item::Use(_) => return None,
            })
        })
        .collect()
}

/// Whether `name` matches an editor's `query`: the query's characters occur
/// in it in order, case aside (`avdrob` matches `AvoidRobot`), as editors
/// filter symbols; an empty query matches every name.
pub fn matches(query: &str, name: &str) -> bool {
    let mut name = name.chars().flat_map(char::to_lowercase);
    query
        .chars()
        .flat_map(char::to_lowercase)
        .all(|q| name.any(|c| c == q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queries_match_their_characters_in_order() {
        assert!(matches("avdrob", "AvoidRobot"));
        assert!(matches("", "Go"));
        assert!(matches("ROBOT", "AvoidRobot"));
        assert!(!matches("robotavoid", "AvoidRobot"));
        assert!(!matches("x", "AvoidRobot"));
    }

    #[test]
    fn the_outline_names_every_named_item() {
        let text = "PLATFORM Rover\nSENSOR Docked : bool\nTRACK Range : real [0, 4] m\n\
                    ACTION Wait\nRULE Rest (strength = 0.9) IF Docked = true THEN Action = Wait\n\
                    EXPECT Still IF Docked = true THEN Action = Wait\n";
        let (file, _) = srm_compiler::parse(text);
        let entries: Vec<(&str, &str)> = outline(&file)
            .iter()
            .map(|e| (e.name.name.as_str(), &text[e.span.clone()][..4]))
            .collect();
        assert_eq!(
            entries,
            [
                ("Rover", "Rove"),
                ("Docked", "SENS"),
                ("Range", "TRAC"),
                ("Wait", "ACTI"),
                ("Rest", "RULE"),
                ("Still", "EXPE")
            ]
        );
        assert_eq!(outline(&file)[4].detail, "0.9 → Wait");
    }
}
