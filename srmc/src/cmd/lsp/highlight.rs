//! Semantic tokens, which editors colour a file by: keywords, numbers,
//! strings, comments and operators from the lexer, and each name by what it
//! names (a sensor, track attribute, value, action, parameter, rule), with
//! the `declaration` modifier where it is declared. It works on a file that
//! does not parse: what the parser could not read is coloured by the lexer.

use std::collections::HashMap;

use lsp_types::{SemanticToken, SemanticTokenModifier, SemanticTokenType, SemanticTokensLegend};
use srm_compiler::ast;
use srm_compiler::lex::{self, Tok};

use super::cursor::{self, Target};
use super::text::LineIndex;

/// The token types, in the order their indexes in the legend give.
const TYPES: [SemanticTokenType; 12] = [
    SemanticTokenType::KEYWORD,
    SemanticTokenType::VARIABLE,
    SemanticTokenType::PROPERTY,
    SemanticTokenType::ENUM_MEMBER,
    SemanticTokenType::FUNCTION,
    SemanticTokenType::METHOD,
    SemanticTokenType::PARAMETER,
    SemanticTokenType::TYPE,
    SemanticTokenType::NUMBER,
    SemanticTokenType::STRING,
    SemanticTokenType::COMMENT,
    SemanticTokenType::OPERATOR,
];

/// What the server tells the client its token indexes mean.
pub fn legend() -> SemanticTokensLegend {
    SemanticTokensLegend {
        token_types: TYPES.to_vec(),
        token_modifiers: vec![SemanticTokenModifier::DECLARATION],
    }
}

fn kind(t: &SemanticTokenType) -> u32 {
    TYPES
        .iter()
        .position(|k| k == t)
        .expect("a type of the legend") as u32
}

/// The tokens of `text` (whose tree is `file`), positioned by `index`.
pub fn tokens(text: &str, file: &ast::File, index: &LineIndex) -> Vec<SemanticToken> {
    let names: HashMap<usize, cursor::Name> = cursor::names(file)
        .into_iter()
        .filter(|n| n.target != Target::Use)
        .map(|n| (n.span.start, n))
        .collect();
    let mut out = Vec::new();
    let (mut line, mut start) = (0, 0);
    for t in lex::tokens(text) {
        let word = &text[t.span.clone()];
        let (ty, declared) = match t.tok {
            Tok::Comment => (SemanticTokenType::COMMENT, false),
            Tok::String => (SemanticTokenType::STRING, false),
            Tok::Number => (SemanticTokenType::NUMBER, false),
            Tok::Eq | Tok::Lt | Tok::Le | Tok::Gt | Tok::Ge => (SemanticTokenType::OPERATOR, false),
            Tok::Ident => match names.get(&t.span.start).filter(|n| n.span == t.span) {
                Some(n) => (of(&n.target), n.declared),
                None if matches!(word, "strength" | "Action") => {
                    (SemanticTokenType::KEYWORD, false)
                }
                None if matches!(word, "bool" | "int" | "real" | "enum") => {
                    (SemanticTokenType::TYPE, false)
                }
                None => continue,
            },
            tok if tok.is_trivia() || tok == Tok::Unknown => continue,
            tok if lex::KEYWORDS.contains(&word) && tok != Tok::Ident => {
                (SemanticTokenType::KEYWORD, false)
            }
            _ => continue,
        };
        let (from, to) = (index.position(t.span.start), index.position(t.span.end));
        if from.line != to.line {
            continue; // no token of this language spans lines; be safe
        }
        out.push(SemanticToken {
            delta_line: from.line - line,
            delta_start: if from.line == line {
                from.character - start
            } else {
                from.character
            },
            length: to.character - from.character,
            token_type: kind(&ty),
            token_modifiers_bitset: declared as u32,
        });
        (line, start) = (from.line, from.character);
    }
    out
}

fn of(target: &Target) -> SemanticTokenType {
    match target {
        Target::Rule { .. } | Target::Expect { .. } => SemanticTokenType::FUNCTION,
        Target::Sensor(_) => SemanticTokenType::VARIABLE,
        Target::Track(_) => SemanticTokenType::PROPERTY,
        Target::Value { .. } => SemanticTokenType::ENUM_MEMBER,
        Target::Action(_) => SemanticTokenType::METHOD,
        Target::Param { .. } => SemanticTokenType::PARAMETER,
        Target::Use => SemanticTokenType::KEYWORD,
        Target::Number { .. } => SemanticTokenType::NUMBER,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd::lsp::text::Encoding;

    /// Each token as (line, column, text, type name, declared), decoded
    /// from the relative positions.
    fn decoded(text: &str) -> Vec<(u32, u32, String, String, bool)> {
        let (file, _) = srm_compiler::parse(text);
        let index = LineIndex::new(text, Encoding::Utf16);
        let lines: Vec<&str> = text.lines().collect();
        let (mut line, mut col) = (0, 0);
        tokens(text, &file, &index)
            .into_iter()
            .map(|t| {
                line += t.delta_line;
                col = if t.delta_line == 0 {
                    col + t.delta_start
                } else {
                    t.delta_start
                };
                let word: String = lines[line as usize]
                    .chars()
                    .skip(col as usize)
                    .take(t.length as usize)
                    .collect();
                let ty = TYPES[t.token_type as usize].as_str().to_string();
                (line, col, word, ty, t.token_modifiers_bitset == 1)
            })
            .collect()
    }

    #[test]
    fn names_are_coloured_by_what_they_name() {
        let text = "// é\nRULE Go (strength = 0.8)\nIF Stall = false AND EXIST ( Identity = Target )\n\
                    THEN Action = ApproachTarget (Speed = 0.5)\n";
        let got: Vec<(String, String)> = decoded(text)
            .into_iter()
            .map(|(_, _, w, t, _)| (w, t))
            .collect();
        let want = [
            ("// é", "comment"),
            ("RULE", "keyword"),
            ("Go", "function"),
            ("strength", "keyword"),
            ("=", "operator"),
            ("0.8", "number"),
            ("IF", "keyword"),
            ("Stall", "variable"),
            ("=", "operator"),
            ("false", "enumMember"),
            ("AND", "keyword"),
            ("EXIST", "keyword"),
            ("Identity", "property"),
            ("=", "operator"),
            ("Target", "enumMember"),
            ("THEN", "keyword"),
            ("Action", "keyword"),
            ("=", "operator"),
            ("ApproachTarget", "method"),
            ("Speed", "parameter"),
            ("=", "operator"),
            ("0.5", "number"),
        ];
        let want: Vec<(String, String)> = want
            .iter()
            .map(|(w, t)| (w.to_string(), t.to_string()))
            .collect();
        assert_eq!(got, want);
        let go = decoded(text).into_iter().find(|t| t.2 == "Go").unwrap();
        assert_eq!(
            (go.0, go.1, go.4),
            (1, 5, true),
            "declared at line 1, column 5"
        );
    }

    #[test]
    fn a_file_that_does_not_parse_is_still_coloured() {
        let got = decoded("RULE ( 2 Stal\n");
        let words: Vec<&str> = got.iter().map(|t| t.2.as_str()).collect();
        assert_eq!(words, ["RULE", "2"]);
    }
}
