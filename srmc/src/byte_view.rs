//! A binary file laid out as text for diagnostics: a line per header field,
//! its bytes in hex (and what they hold where that helps), then the
//! payload's size. Labels point into it, since a binary file has no lines of
//! its own; `srmc` shows program files and checkpoints this way.

use std::ops::Range;

use srm_compiler::ast::Span;

/// The width of the parts' names in a [`View`].
pub const NAME: usize = 12;

/// How a header field's bytes read.
#[derive(Clone, Copy)]
pub enum Shown {
    /// Text (a magic string), besides the hex.
    Text,
    /// A little-endian number, besides the hex.
    Number,
    /// The hex alone.
    Hex,
}

/// A header field: its name, bytes, and how it reads.
pub struct Field {
    name: &'static str,
    bytes: Range<usize>,
    shown: Shown,
}

impl Field {
    pub const fn new(name: &'static str, bytes: Range<usize>, shown: Shown) -> Field {
        Field { name, bytes, shown }
    }

    /// Where the field ends.
    pub fn end(&self) -> usize {
        self.bytes.end
    }
}

/// A file's bytes laid out as text, a line per part of the file.
pub struct View {
    /// The lines, each ending with a newline.
    text: String,
    /// Per line: the file bytes it shows and its span in `text`.
    lines: Vec<(Range<usize>, Span)>,
    /// The file's length.
    len: usize,
}

impl View {
    /// The view of `bytes`, a file that starts with header `fields` (in
    /// order, the header ending with the last): each field the file
    /// reaches; the payload's size; and, for a file that ends inside the
    /// header, where it ends.
    pub fn new(bytes: &[u8], fields: &[Field]) -> View {
        let len = bytes.len();
        let header = fields.last().map_or(0, |f| f.bytes.end);
        let mut view = View {
            text: String::new(),
            lines: Vec::new(),
            len,
        };
        for f in fields {
            let at = f.bytes.start.min(len)..f.bytes.end.min(len);
            if at.is_empty() {
                continue;
            }
            let field = &bytes[at.clone()];
            let hex: Vec<String> = field.iter().map(|b| format!("{b:02x}")).collect();
            let value = match f.shown {
                Shown::Text => format!("{:?}", String::from_utf8_lossy(field)),
                Shown::Number if at == f.bytes => {
                    let mut le = [0u8; 8];
                    le[..field.len().min(8)].copy_from_slice(&field[..field.len().min(8)]);
                    u64::from_le_bytes(le).to_string()
                }
                Shown::Number | Shown::Hex => String::new(),
            };
            view.line(at, f.name, format!("{:<24} {value}", hex.join(" ")));
        }
        if len < header {
            view.line(len..len, "end", format!("after {len} bytes"));
        } else {
            view.line(header..len, "payload", format!("{} bytes", len - header));
        }
        view
    }

    /// The text, a line per part, each ending with a newline.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The length of the file shown.
    pub fn file_len(&self) -> usize {
        self.len
    }

    /// Adds a line: a part's name in the first `NAME` columns, then what it
    /// holds, which is what labels point at.
    fn line(&mut self, at: Range<usize>, name: &str, shown: String) {
        self.text.push_str(&format!("{name:<NAME$}"));
        let start = self.text.len();
        self.text.push_str(shown.trim_end());
        self.lines.push((at, start..self.text.len()));
        self.text.push('\n');
    }

    /// The span of the lines showing file bytes `at`; the last line if
    /// none does (bytes beyond the file's end).
    pub fn span(&self, at: &Range<usize>) -> Span {
        let mut shown = self
            .lines
            .iter()
            .filter(|(r, _)| r.start < at.end && at.start < r.end)
            .map(|(_, s)| s);
        match (shown.next(), shown.next_back()) {
            (Some(first), last) => first.start..last.unwrap_or(first).end,
            (None, _) => self.lines.last().map_or(0..0, |(_, s)| s.clone()),
        }
    }
}
