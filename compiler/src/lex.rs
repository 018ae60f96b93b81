//! A lossless token stream of a `.srm` text, by logos.
//!
//! Every byte of the source belongs to exactly one token, trivia (white
//! space, newlines, comments) and unknown characters included, so the stream
//! survives broken input. The parser uses it to cut a file into items before
//! pest parses each one; the printer uses it to find comments and blank lines.
//! pest remains the only judge of the syntax: tests check that the two agree
//! on token boundaries.

use logos::Logos;

use crate::ast::Span;

/// The words the grammar reserves (`keyword` in `grammar/srm.pest`): no
/// name or unit is one of them. The lower-case ones and `strength` and
/// `Action` lex as [`Tok::Ident`].
pub const KEYWORDS: &[&str] = &[
    "PLATFORM", "USE", "SENSOR", "TRACK", "ACTION", "NEEDS", "RULE", "EXPECT", "IF", "THEN", "AND",
    "NOT", "EXIST", "strength", "Action", "bool", "int", "real", "enum",
];

/// A token kind.
#[derive(Logos, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tok {
    #[regex(r"[ \t]+")]
    Space,
    #[regex(r"\r?\n")]
    Newline,
    #[regex(r"//[^\n]*", allow_greedy = true)]
    Comment,

    #[token("PLATFORM")]
    Platform,
    #[token("USE")]
    Use,
    #[token("SENSOR")]
    Sensor,
    #[token("TRACK")]
    Track,
    #[token("ACTION")]
    Action,
    #[token("NEEDS")]
    Needs,
    #[token("RULE")]
    Rule,
    #[token("EXPECT")]
    Expect,
    #[token("IF")]
    If,
    #[token("THEN")]
    Then,
    #[token("AND")]
    And,
    #[token("NOT")]
    Not,
    #[token("EXIST")]
    Exist,

    #[regex(r"[A-Za-z_][A-Za-z0-9_]*")]
    Ident,
    #[regex(r"-?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?")]
    Number,
    #[regex(r#""[^"\n]*""#)]
    String,

    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token(",")]
    Comma,
    #[token(":")]
    Colon,
    #[token("/")]
    Slash,
    #[token("%")]
    Percent,
    #[token("=")]
    Eq,
    #[token("<")]
    Lt,
    #[token("<=")]
    Le,
    #[token(">")]
    Gt,
    #[token(">=")]
    Ge,

    /// Any character that starts no token.
    Unknown,
}

impl Tok {
    /// White space, newlines and comments.
    pub fn is_trivia(self) -> bool {
        matches!(self, Tok::Space | Tok::Newline | Tok::Comment)
    }

    /// A keyword that starts a top-level item.
    pub fn starts_item(self) -> bool {
        matches!(
            self,
            Tok::Platform
                | Tok::Use
                | Tok::Sensor
                | Tok::Track
                | Tok::Action
                | Tok::Rule
                | Tok::Expect
        )
    }
}

/// One token with its byte span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

/// Splits `src` into tokens that cover it without gaps.
pub fn tokens(src: &str) -> Vec<Token> {
    let mut lexer = Tok::lexer(src);
    let mut out = Vec::new();
    while let Some(result) = lexer.next() {
        let tok = result.unwrap_or(Tok::Unknown);
        out.push(Token {
            tok,
            span: lexer.span(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn keywords_need_a_word_boundary() {
        let toks: Vec<Tok> = tokens("RULEX RULE").into_iter().map(|t| t.tok).collect();
        assert_eq!(toks, vec![Tok::Ident, Tok::Space, Tok::Rule]);
    }

    #[test]
    fn comments_end_at_the_newline() {
        let toks: Vec<Tok> = tokens("a // b\r\nc").into_iter().map(|t| t.tok).collect();
        assert_eq!(
            toks,
            vec![
                Tok::Ident,
                Tok::Space,
                Tok::Comment,
                Tok::Newline,
                Tok::Ident
            ]
        );
    }

    proptest! {
        #[test]
        fn tokens_cover_any_text_without_gaps(src in "\\PC{0,200}") {
            let toks = tokens(&src);
            let mut at = 0;
            for t in &toks {
                prop_assert_eq!(t.span.start, at);
                prop_assert!(t.span.end > t.span.start);
                at = t.span.end;
            }
            prop_assert_eq!(at, src.len());
        }
    }
}
