//! Comments and blank lines, which the syntax tree does not hold: taken from
//! the lossless logos token stream and placed back by position around the
//! printed lines.
//!
//! - A comment on its own line goes before the printed line that holds the
//!   next token, with that line's indentation (at the end of the file when no
//!   token follows).
//! - A comment at the end of a line goes at the end of the printed line that
//!   holds the token before it; when that line already has one, it goes on
//!   its own line after it.
//! - A blank line is kept where it separates two items (or comments at the
//!   end of the file), at most one in a row; blank lines inside an item go.
//!
//! Comments never change order: a comment whose place would come before that
//! of the comment preceding it in the source moves down next to it.

use crate::lex::{Tok, Token};
use crate::print::{Extra, Line, after, before, starts_item};

/// The comments and blank lines of `src`, each with the slot it goes in
/// ([`before`] or [`after`] a line of `lines`, the printed lines of the tree
/// parsed from `src`), sorted by slot.
pub(crate) fn place(src: &str, tokens: &[Token], lines: &[Line]) -> Vec<(usize, Extra)> {
    let anchors = anchors(tokens, lines);
    let item_starts: Vec<usize> = (0..lines.len())
        .filter(|&l| starts_item(lines, l))
        .map(|l| anchors[l])
        .collect();
    // The line that holds the source offset `at`.
    let owner = |at: usize| anchors.partition_point(|&a| a <= at).saturating_sub(1);
    let end = before(lines.len());

    // The start of the next token that is neither trivia nor `(`, for every
    // index: the printer may open a group at the start of a line where the
    // source had none, or drop one, so a `(` does not say where a line starts.
    let mut next_code = vec![None; tokens.len() + 1];
    for i in (0..tokens.len()).rev() {
        next_code[i] = if tokens[i].tok.is_trivia() || tokens[i].tok == Tok::LParen {
            next_code[i + 1]
        } else {
            Some(tokens[i].span.start)
        };
    }

    let mut placed = Vec::new();
    let mut last_slot = 0;
    let mut prev_code: Option<usize> = None; // start of the last non-trivia token
    let mut line_start = true; // nothing but spaces since the last newline
    let mut after_newline = false; // the last non-space token is a newline
    for (i, t) in tokens.iter().enumerate() {
        match t.tok {
            // A lone `\r` is white space to pest, and to us.
            Tok::Space => continue,
            Tok::Unknown if src[t.span.clone()].trim().is_empty() => continue,
            Tok::Comment => {
                let text = src[t.span.clone()].trim_end().to_string();
                let slot = match (line_start, prev_code) {
                    (false, Some(prev)) => {
                        let slot = after(owner(prev)).max(last_slot);
                        // An occupied end of line: the comment goes below it.
                        if slot == last_slot && slot % 2 == 1 {
                            slot + 1
                        } else {
                            slot
                        }
                    }
                    _ => {
                        let natural = next_code[i].map_or(end, |at| before(owner(at)));
                        let slot = natural.max(last_slot);
                        slot + slot % 2
                    }
                };
                placed.push((slot, Extra::Comment(text)));
                last_slot = slot;
                line_start = false;
                after_newline = false;
            }
            Tok::Newline => {
                if after_newline {
                    let between_items = match next_code[i] {
                        None => true,
                        Some(at) => item_starts.binary_search(&at).is_ok(),
                    };
                    let natural = next_code[i].map_or(end, |at| before(owner(at)));
                    if between_items && natural >= last_slot {
                        placed.push((natural, Extra::Blank));
                        last_slot = natural;
                    }
                }
                line_start = true;
                after_newline = true;
            }
            _ => {
                prev_code = Some(t.span.start);
                line_start = false;
                after_newline = false;
            }
        }
    }
    placed
}

/// The source offset where each printed line starts: its first tree node, or
/// the keyword at or before it (see [`Line::keyword`]).
fn anchors(tokens: &[Token], lines: &[Line]) -> Vec<usize> {
    lines
        .iter()
        .map(|line| {
            let Some(keyword) = line.keyword else {
                return line.at;
            };
            let upto = tokens.partition_point(|t| t.span.start <= line.at);
            tokens[..upto]
                .iter()
                .rev()
                .find(|t| t.tok == keyword)
                .map_or(line.at, |t| t.span.start)
        })
        .collect()
}

/// The text of every comment in `src`, in order, without trailing white space.
pub fn texts(src: &str) -> Vec<&str> {
    texts_of(src, &crate::lex::tokens(src))
}

/// [`texts`] from the tokens of `src`.
pub(crate) fn texts_of<'s>(src: &'s str, tokens: &[Token]) -> Vec<&'s str> {
    tokens
        .iter()
        .filter(|t| t.tok == Tok::Comment)
        .map(|t| src[t.span.clone()].trim_end())
        .collect()
}
