//! State files as trees of values with spans, so that every error can
//! label the entry it is about: TOML through `toml`'s spanned tables, JSON
//! through serde_json's raw values, whose places in the text are their
//! spans.

use std::ops::Range;

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::value::RawValue;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;

/// A value of a state file and the span of its text.
#[derive(Debug)]
pub struct Node {
    pub span: Range<usize>,
    pub kind: Kind,
}

#[derive(Debug)]
pub enum Kind {
    Bool(bool),
    Number(f64),
    Text(String),
    List(Vec<Node>),
    Table(Vec<Entry>),
    /// What no state holds: a date, a JSON `null`.
    Other,
}

/// A key of a table, where it stands, and its value.
#[derive(Debug)]
pub struct Entry {
    pub key: String,
    pub key_span: Range<usize>,
    pub value: Node,
}

impl Node {
    /// How the value reads in a message: its text, shortened.
    pub fn text<'s>(&self, src: &'s str) -> &'s str {
        let t = src.get(self.span.clone()).unwrap_or("").trim();
        match t.char_indices().nth(40) {
            Some((i, _)) => &t[..i],
            None => t,
        }
    }
}

/// The TOML tree of `text`, with spans.
pub fn toml_tree(text: &str) -> Result<Node, Diagnostic> {
    use toml::de::{DeTable, DeValue};
    fn node(v: &toml::Spanned<DeValue<'_>>) -> Node {
        let kind = match v.get_ref() {
            DeValue::Boolean(b) => Kind::Bool(*b),
            DeValue::String(s) => Kind::Text(s.to_string()),
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
                .map_or(Kind::Other, |n| Kind::Number(n as f64)),
            DeValue::Float(f) => f.as_str().parse().map_or(Kind::Other, Kind::Number),
            DeValue::Datetime(_) => Kind::Other,
            DeValue::Array(items) => Kind::List(items.iter().map(node).collect()),
            DeValue::Table(t) => Kind::Table(entries(t)),
        };
        Node {
            span: v.span(),
            kind,
        }
    }
    fn entries(t: &DeTable<'_>) -> Vec<Entry> {
        t.iter()
            .map(|(k, v)| Entry {
                key: k.get_ref().to_string(),
                key_span: k.span(),
                value: node(v),
            })
            .collect()
    }
    let table = DeTable::parse(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        syntax_error("TOML", e.message().trim(), span)
    })?;
    let entries = entries(table.get_ref());
    // The top-level table starts at its first key (after any comments).
    let start = entries.iter().map(|e| e.key_span.start).min().unwrap_or(0);
    Ok(Node {
        span: start..text.len(),
        kind: Kind::Table(entries),
    })
}

/// How deep a JSON state may nest (a state needs three levels: the
/// state, `tracks`, a track).
const MAX_JSON_DEPTH: usize = 16;

/// The JSON tree of `text`, with spans: each value is read as raw text
/// first, whose place in `text` is its span.
pub fn json_tree(text: &str) -> Result<Node, Diagnostic> {
    let root: &RawValue = serde_json::from_str(text).map_err(|e| json_error(text, 0, &e))?;
    json_node(root, text, 0)
}

/// The diagnostic of serde_json's error `e` in the part of `text` that
/// starts at `base`.
pub fn json_error(text: &str, base: usize, e: &serde_json::Error) -> Diagnostic {
    let at = (base + offset_of(&text[base..], e.line(), e.column())).min(text.len());
    let message = e.to_string();
    // serde_json appends " at line L column C", which the label shows.
    let message = message.split(" at line ").next().unwrap_or(&message);
    syntax_error("JSON", message, at..at)
}

pub fn json_node(raw: &RawValue, text: &str, depth: usize) -> Result<Node, Diagnostic> {
    let s = raw.get();
    // `raw` borrows from `text`, so its address says where it stands.
    let start = s.as_ptr() as usize - text.as_ptr() as usize;
    let span = start..start + s.len();
    if depth > MAX_JSON_DEPTH {
        return Err(
            Diagnostic::new(Code::StateSyntax, "the state nests too deep").primary(
                start..start + 1,
                format!("more than {MAX_JSON_DEPTH} levels deep here"),
            ),
        );
    }
    let parse_err = |e: serde_json::Error| json_error(text, start, &e);
    let kind = match s.as_bytes().first() {
        Some(b'{') => {
            let Entries(raw_entries) = serde_json::from_str(s).map_err(parse_err)?;
            let mut entries = Vec::new();
            for (key, value) in raw_entries {
                let value = json_node(value, text, depth + 1)?;
                let key_span = json_key_span(text, &key, value.span.start);
                entries.push(Entry {
                    key,
                    key_span,
                    value,
                });
            }
            Kind::Table(entries)
        }
        Some(b'[') => {
            let items: Vec<&RawValue> = serde_json::from_str(s).map_err(parse_err)?;
            Kind::List(
                items
                    .into_iter()
                    .map(|v| json_node(v, text, depth + 1))
                    .collect::<Result<_, _>>()?,
            )
        }
        Some(b'"') => Kind::Text(serde_json::from_str(s).map_err(parse_err)?),
        Some(b't' | b'f') => Kind::Bool(serde_json::from_str(s).map_err(parse_err)?),
        Some(b'n') => Kind::Other,
        _ => Kind::Number(serde_json::from_str(s).map_err(parse_err)?),
    };
    Ok(Node { span, kind })
}

/// The span of the key `"key"` written before the value at `value_start`
/// (`"key" : value`); the value's own start if the key is written with
/// escapes.
fn json_key_span(text: &str, key: &str, value_start: usize) -> Range<usize> {
    let before = text[..value_start].trim_end();
    let before = before.strip_suffix(':').unwrap_or(before).trim_end();
    let quoted = format!("\"{key}\"");
    if before.ends_with(&quoted) {
        before.len() - quoted.len()..before.len()
    } else {
        value_start..value_start
    }
}

/// A JSON object's entries, in order, duplicates kept.
struct Entries<'a>(Vec<(String, &'a RawValue)>);

impl<'de: 'a, 'a> Deserialize<'de> for Entries<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Entries<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Self::Value, M::Error> {
                let mut out = Vec::new();
                while let Some(entry) = m.next_entry()? {
                    out.push(entry);
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// The byte offset of 1-based `line` and `column` (serde_json's, in bytes).
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (line_start + column.saturating_sub(1)).min(text.len())
}

fn syntax_error(format: &str, message: &str, span: Range<usize>) -> Diagnostic {
    Diagnostic::new(Code::StateSyntax, format!("not valid {format}: {message}"))
        .primary(span, "here")
}
