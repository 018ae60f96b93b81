//! Byte offsets, which the compiler's spans are, to and from the editor's
//! positions: a line and a column counted in the encoding agreed at start
//! (UTF-16 code units unless the client offers UTF-8 or UTF-32).

use lsp_types::{Position, PositionEncodingKind, Range};

/// What a column counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
    Utf32,
}

impl Encoding {
    /// The client's first choice among those it offers, UTF-16 if it offers
    /// none (the protocol's default).
    pub fn negotiate(offered: Option<&[PositionEncodingKind]>) -> Encoding {
        offered
            .unwrap_or_default()
            .iter()
            .find_map(|kind| match kind.as_str() {
                "utf-8" => Some(Encoding::Utf8),
                "utf-16" => Some(Encoding::Utf16),
                "utf-32" => Some(Encoding::Utf32),
                _ => None,
            })
            .unwrap_or(Encoding::Utf16)
    }

    /// The encoding as the protocol names it.
    pub fn kind(self) -> PositionEncodingKind {
        match self {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
            Encoding::Utf32 => PositionEncodingKind::UTF32,
        }
    }

    fn width(self, c: char) -> usize {
        match self {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
            Encoding::Utf32 => 1,
        }
    }
}

/// A text's line starts, for converting both ways.
pub struct LineIndex<'t> {
    text: &'t str,
    starts: Vec<usize>,
    encoding: Encoding,
}

impl<'t> LineIndex<'t> {
    pub fn new(text: &'t str, encoding: Encoding) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex {
            text,
            starts,
            encoding,
        }
    }

    /// The position of byte `offset` (clamped to the text, and back to a
    /// character boundary).
    pub fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let column: usize = self.text[self.starts[line]..offset]
            .chars()
            .map(|c| self.encoding.width(c))
            .sum();
        Position::new(line as u32, column as u32)
    }

    /// The range of a byte span.
    pub fn range(&self, span: &std::ops::Range<usize>) -> Range {
        Range::new(self.position(span.start), self.position(span.end))
    }

    /// The byte offset of a position: a column past the line's end is its
    /// end, a line past the text's end is the text's end.
    pub fn offset(&self, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return self.text.len();
        };
        let end = self
            .starts
            .get(position.line as usize + 1)
            .map_or(self.text.len(), |&next| next - 1);
        let mut column = 0;
        for (i, c) in self.text[start..end].char_indices() {
            if column >= position.character as usize {
                return start + i;
            }
            column += self.encoding.width(c);
        }
        end
    }

    /// The range of the whole text.
    pub fn all(&self) -> Range {
        self.range(&(0..self.text.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn columns_count_the_agreed_units() {
        let text = "ab\n// é𝄞x\n";
        let at = |e| LineIndex::new(text, e).position(text.find('x').unwrap());
        assert_eq!(at(Encoding::Utf8), Position::new(1, 9));
        assert_eq!(at(Encoding::Utf16), Position::new(1, 6));
        assert_eq!(at(Encoding::Utf32), Position::new(1, 5));
        let index = LineIndex::new(text, Encoding::Utf16);
        assert_eq!(index.offset(Position::new(1, 6)), text.find('x').unwrap());
        assert_eq!(index.offset(Position::new(0, 99)), 2, "past the line's end");
        assert_eq!(index.offset(Position::new(9, 0)), text.len());
        assert_eq!(index.all().end, Position::new(2, 0));
    }

    #[test]
    fn the_client_chooses_among_the_encodings() {
        let kinds = [
            PositionEncodingKind::new("utf-7"),
            PositionEncodingKind::UTF8,
        ];
        assert_eq!(Encoding::negotiate(Some(&kinds)), Encoding::Utf8);
        assert_eq!(Encoding::negotiate(None), Encoding::Utf16);
    }

    proptest! {
        /// Every character boundary goes to a position and back.
        #[test]
        fn offsets_round_trip(text in "(a|é|𝄞|\n|\r\n| ){0,40}", e in 0..3usize) {
            let encoding = [Encoding::Utf8, Encoding::Utf16, Encoding::Utf32][e];
            let index = LineIndex::new(&text, encoding);
            for offset in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
                prop_assert_eq!(index.offset(index.position(offset)), offset);
            }
        }
    }
}
