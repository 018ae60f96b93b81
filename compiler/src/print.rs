//! The one printer: syntax tree to canonical `.srm` text. `srmc fmt` (through
//! [`crate::fmt::format_source`], which adds the comments back) and the
//! learner's output of evolved rulebases both go through it.
//!
//! # The canonical layout
//!
//! ```text
//! RULE AvdFrontRobot (strength = 0.85)
//! IF    ( Stall = false AND
//!         No_of_tracks > 0 ) AND
//! EXIST ( Range < 2.5 AND
//!         Bearing = [-15, 15] AND
//!         Identity = Robot )
//! THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)
//! ```
//!
//! - A rule is its `RULE Name (strength = s)` line, its condition, and its
//!   `THEN  Action = Name (P = v, ...)` line (no parentheses without arguments).
//! - The condition is cut into *units*: each maximal run of consecutive
//!   predicates is one unit, parenthesized `( A AND B )` when it holds more
//!   than one predicate and bare otherwise; each `[NOT] EXIST ( ... )` is a
//!   unit of its own. Units are joined by `AND` at the end of a line and never
//!   reordered.
//! - The first unit follows `IF    `; a later `[NOT] EXIST` unit starts its
//!   own line at column 0, a later predicate unit at column 6, so the text of
//!   units lines up behind a 6-wide keyword column (`IF    `, `EXIST `,
//!   `THEN  `).
//! - Inside a group every predicate (or nested `EXIST`) has its own line,
//!   aligned under the first one, with `AND` at the end of the line.
//! - An expectation lays out as a rule does: its `EXPECT Name` line, its
//!   condition, and `THEN  Action = A`, `THEN  Action = {A, B}` or
//!   `THEN  NOT Action = A`, then its tests of parameters, all on one line
//!   joined by `AND`.
//! - Declarations take one line each: `SENSOR Name : real [0, 4] m`,
//!   `ACTION Name (P : real [0, 1] m/s) NEEDS EXIST (A = B AND C < 1)`.
//! - Spacing: one space around `=`, `<`, `:` and after `,`; none inside
//!   `[lo, hi]`, `{A, B}` and argument or parameter lists; one inside the
//!   parentheses of a condition group (as in the paper).
//! - One blank line before and after every rule and expectation; between declarations, one
//!   where the source had any (none at all from [`print_file`]). No trailing
//!   white space; the text ends with one newline.
//! - Numbers print with [`format_number`].
//! - Comments (from `format_source`) on their own line take the indentation
//!   of the line they precede; comments at the end of consecutive lines are
//!   aligned one space after the longest of those lines, in display columns
//!   (a wide character in a `USE "..."` path counts two).
//!
//! The printer expects trees the parser can produce: an empty `EXIST` body, a
//! name that is a keyword or a non-finite number print as text that does not
//! parse back.

use unicode_width::UnicodeWidthStr;

use crate::ast::*;
use crate::lex::Tok;

/// Width of the keyword column: `IF    `, `EXIST `, `THEN  `.
const KEYWORD_COLUMN: usize = 6;

/// Prints a file in canonical layout, without comments.
pub fn print_file(file: &File) -> String {
    render(file, &layout(file), &[])
}

/// Prints one rule in canonical layout, ending with a newline.
pub fn print_rule(rule: &Rule) -> String {
    let mut out = Layout::default();
    out.rule(rule);
    render_lines(&out.lines)
}

/// Prints `file` with the given comment lines before item `i` (the learner
/// uses this to annotate evolved rules with "fired 312 times, born in
/// generation 4 by WidenInterval of X"). Each string becomes one `// ` line;
/// a string with newlines becomes several.
pub fn print_file_annotated(file: &File, leading: &dyn Fn(usize) -> Vec<String>) -> String {
    let lines = layout(file);
    let mut extras = Vec::new();
    for (l, line) in lines.iter().enumerate() {
        if starts_item(&lines, l) {
            for text in leading(line.item) {
                for part in text.split('\n') {
                    let part = part.trim_end();
                    let comment = if part.is_empty() {
                        "//".to_string()
                    } else {
                        format!("// {part}")
                    };
                    extras.push((before(l), Extra::Comment(comment)));
                }
            }
        }
    }
    render(file, &lines, &extras)
}

/// The text of a number that reads back exactly, in the grammar's number
/// syntax: Rust's shortest round-trip digits, in plain decimal (`0.85`, `30`,
/// `-0`) for magnitudes from 1e-6 up to 1e16 and in scientific notation
/// (`1e300`, `-2.5e-7`) beyond. Non-finite values have no literal: they print
/// as `inf`, `-inf` and `NaN`, which do not read back as numbers.
pub fn format_number(v: f64) -> String {
    let magnitude = v.abs();
    if !v.is_finite() || magnitude == 0.0 || (1e-6..1e16).contains(&magnitude) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// One printed line and the source position it comes from.
#[derive(Clone, Debug)]
pub(crate) struct Line {
    /// The text, indentation included, without a newline.
    pub text: String,
    /// The source offset of the first tree node printed on the line.
    pub at: usize,
    /// `Some(k)`: the line starts with keyword `k` (`RULE`, `IF`, `THEN`,
    /// ...), which the tree does not hold or whose span may not cover; in the
    /// source it is the last `k` token at or before `at`.
    pub keyword: Option<Tok>,
    /// The index of the item the line belongs to.
    pub item: usize,
}

impl Line {
    /// The number of leading spaces.
    pub fn indent(&self) -> usize {
        self.text.len() - self.text.trim_start().len()
    }
}

/// Something printed around the lines: a comment or a blank line.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Extra {
    /// A comment, `//` included, without trailing white space.
    Comment(String),
    /// A blank line; kept only between items, and at most one in a row.
    Blank,
}

/// The slot before line `l` (the end of the file when `l` is the number of
/// lines). Slots order the extras: before line `l` < at the end of line `l` <
/// before line `l + 1`.
pub(crate) fn before(l: usize) -> usize {
    2 * l
}

/// The slot at the end of line `l`, after its text.
pub(crate) fn after(l: usize) -> usize {
    2 * l + 1
}

/// Whether line `l` is the first line of an item.
pub(crate) fn starts_item(lines: &[Line], l: usize) -> bool {
    l == 0 || lines[l - 1].item != lines[l].item
}

/// The lines of a file in canonical layout.
pub(crate) fn layout(file: &File) -> Vec<Line> {
    let mut out = Layout::default();
    for (i, item) in file.items.iter().enumerate() {
        out.item = i;
        out.item(item);
    }
    out.lines
}

/// Joins lines and extras (sorted by slot) into the final text: blank lines
/// around rules, comments in their slots, trailing comments aligned.
pub(crate) fn render(file: &File, lines: &[Line], extras: &[(usize, Extra)]) -> String {
    let mut rows = Vec::new();
    let mut extras = extras.iter().peekable();
    for l in 0..=lines.len() {
        if l < lines.len() && l > 0 && starts_item(lines, l) {
            let is_rule =
                |i: usize| matches!(file.items.get(i), Some(Item::Rule(_) | Item::Expect(_)));
            if is_rule(lines[l - 1].item) || is_rule(lines[l].item) {
                rows.push(Row::Blank);
            }
        }
        let indent = lines.get(l).map_or(0, Line::indent);
        while let Some((_, extra)) = extras.next_if(|(slot, _)| *slot == before(l)) {
            rows.push(match extra {
                Extra::Blank => Row::Blank,
                Extra::Comment(c) => Row::Text {
                    text: format!("{:indent$}{c}", ""),
                    comment: None,
                },
            });
        }
        if let Some(line) = lines.get(l) {
            // Only comments go at the end of a line; blank lines never do.
            let comment = extras
                .next_if(|(slot, _)| *slot == after(l))
                .and_then(|(_, extra)| match extra {
                    Extra::Comment(c) => Some(c.clone()),
                    Extra::Blank => None,
                });
            rows.push(Row::Text {
                text: line.text.clone(),
                comment,
            });
        }
    }
    debug_assert!(extras.next().is_none(), "every extra has a slot");
    finish(rows)
}

/// Renders lines with nothing around them.
fn render_lines(lines: &[Line]) -> String {
    finish(
        lines
            .iter()
            .map(|l| Row::Text {
                text: l.text.clone(),
                comment: None,
            })
            .collect(),
    )
}

/// One output line before the final pass.
enum Row {
    Blank,
    Text {
        text: String,
        comment: Option<String>,
    },
}

/// Drops blank rows at the ends and repeated ones, aligns the trailing
/// comments of consecutive rows, and joins the rows.
fn finish(rows: Vec<Row>) -> String {
    let mut kept: Vec<Row> = Vec::with_capacity(rows.len());
    for row in rows {
        let blank = matches!(row, Row::Blank);
        if blank && matches!(kept.last(), None | Some(Row::Blank)) {
            continue;
        }
        kept.push(row);
    }
    if matches!(kept.last(), Some(Row::Blank)) {
        kept.pop();
    }

    let mut out = String::new();
    let mut i = 0;
    while i < kept.len() {
        // A block of consecutive rows that end with a comment.
        let block = kept[i..]
            .iter()
            .take_while(|r| {
                matches!(
                    r,
                    Row::Text {
                        comment: Some(_),
                        ..
                    }
                )
            })
            .count();
        if block == 0 {
            if let Row::Text { text, .. } = &kept[i] {
                out.push_str(text);
            }
            out.push('\n');
            i += 1;
            continue;
        }
        let width = kept[i..i + block]
            .iter()
            .map(|r| match r {
                Row::Text { text, .. } => text.width(),
                Row::Blank => 0,
            })
            .max()
            .unwrap_or(0);
        for row in &kept[i..i + block] {
            if let Row::Text {
                text,
                comment: Some(c),
            } = row
            {
                let pad = width - text.width() + 1;
                out.push_str(&format!("{text}{:pad$}{c}\n", ""));
            }
        }
        i += block;
    }
    out
}

/// Builds the lines of items.
#[derive(Default)]
struct Layout {
    lines: Vec<Line>,
    item: usize,
}

impl Layout {
    fn push(&mut self, text: String, at: usize, keyword: Option<Tok>) {
        self.lines.push(Line {
            text,
            at,
            keyword,
            item: self.item,
        });
    }

    /// Appends `s` to the last line.
    fn append(&mut self, s: &str) {
        if let Some(line) = self.lines.last_mut() {
            line.text.push_str(s);
        }
    }

    fn item(&mut self, item: &Item) {
        let (text, keyword) = match item {
            Item::Platform(name) => (format!("PLATFORM {}", name.name), Tok::Platform),
            Item::Use(u) => match &u.target {
                UseTarget::Builtin(name) => (format!("USE {}", name.name), Tok::Use),
                UseTarget::Path { path, .. } => (format!("USE \"{path}\""), Tok::Use),
            },
            Item::Sensor(d) => (
                format!("SENSOR {}", feature(&d.name, &d.ty, &d.unit)),
                Tok::Sensor,
            ),
            Item::Track(d) => (
                format!("TRACK {}", feature(&d.name, &d.ty, &d.unit)),
                Tok::Track,
            ),
            Item::Action(a) => (action_decl(a), Tok::Action),
            Item::Rule(r) => return self.rule(r),
            Item::Expect(e) => return self.expect(e),
        };
        self.push(text, item.span().start, Some(keyword));
    }

    fn rule(&mut self, r: &Rule) {
        let head = format!(
            "RULE {} (strength = {})",
            r.name.name,
            format_number(r.strength.value)
        );
        self.push(head, r.span.start, Some(Tok::Rule));
        self.condition(&r.condition);
        let then = format!(
            "{:KEYWORD_COLUMN$}Action = {}{}",
            "THEN",
            r.action.name.name,
            args(&r.action.args)
        );
        self.push(then, r.action.span.start, Some(Tok::Then));
    }

    fn expect(&mut self, e: &Expect) {
        self.push(
            format!("EXPECT {}", e.name.name),
            e.span.start,
            Some(Tok::Expect),
        );
        self.condition(&e.condition);
        let then = format!("{:KEYWORD_COLUMN$}{}", "THEN", print_asks(e));
        self.push(then, e.then_span.start, Some(Tok::Then));
    }

    /// The `IF` part: one unit per run of predicates or `EXIST` group.
    fn condition(&mut self, conjuncts: &[Conjunct]) {
        let units = units(conjuncts);
        for (u, unit) in units.iter().enumerate() {
            let (lead, keyword) = match (u, unit) {
                (0, _) => (format!("{:KEYWORD_COLUMN$}", "IF"), Some(Tok::If)),
                (_, Unit::Exist(_)) => (String::new(), None),
                (_, Unit::Preds(_)) => (" ".repeat(KEYWORD_COLUMN), None),
            };
            match unit {
                Unit::Exist(e) => self.exist(lead, e, e.span.start, keyword),
                Unit::Preds(preds) if preds.len() == 1 => {
                    self.push(lead + &predicate(preds[0]), preds[0].span.start, keyword)
                }
                Unit::Preds(preds) => {
                    let col = lead.len() + 2;
                    for (i, p) in preds.iter().enumerate() {
                        if i == 0 {
                            self.push(format!("{lead}( {}", predicate(p)), p.span.start, keyword);
                        } else {
                            self.push(format!("{:col$}{}", "", predicate(p)), p.span.start, None);
                        }
                        self.append(if i + 1 < preds.len() { " AND" } else { " )" });
                    }
                }
            }
            if u + 1 < units.len() {
                self.append(" AND");
            }
        }
    }

    /// `[NOT] EXIST ( ... )` after `lead`, its first line anchored at `at`.
    fn exist(&mut self, lead: String, e: &Exist, at: usize, keyword: Option<Tok>) {
        let open = format!("{lead}{}EXIST ( ", if e.negated { "NOT " } else { "" });
        let col = open.len();
        if e.body.is_empty() {
            self.push(open.trim_end().to_string(), at, keyword);
        }
        for (i, c) in e.body.iter().enumerate() {
            let (lead, at, keyword) = if i == 0 {
                (open.clone(), at, keyword)
            } else {
                (" ".repeat(col), c.span().start, None)
            };
            match c {
                Conjunct::Pred(p) => self.push(lead + &predicate(p), at, keyword),
                Conjunct::Exist(inner) => self.exist(lead, inner, at, keyword),
            }
            if i + 1 < e.body.len() {
                self.append(" AND");
            }
        }
        self.append(" )");
    }
}

/// A piece of a condition that the layout treats as one.
enum Unit<'a> {
    Preds(Vec<&'a Predicate>),
    Exist(&'a Exist),
}

/// Cuts a condition into runs of predicates and `EXIST` groups.
fn units(conjuncts: &[Conjunct]) -> Vec<Unit<'_>> {
    let mut units = Vec::new();
    for c in conjuncts {
        match (c, units.last_mut()) {
            (Conjunct::Exist(e), _) => units.push(Unit::Exist(e)),
            (Conjunct::Pred(p), Some(Unit::Preds(run))) => run.push(p),
            (Conjunct::Pred(p), _) => units.push(Unit::Preds(vec![p])),
        }
    }
    units
}

/// `Name op value`.
fn predicate(p: &Predicate) -> String {
    format!("{} {} {}", p.feature.name, p.op.as_str(), value(&p.value))
}

fn value(v: &Value) -> String {
    match v {
        Value::Number(n) => format_number(n.value),
        Value::Interval { lo, hi, .. } => interval(lo, hi),
        Value::Ident(id) => id.name.clone(),
        Value::Set { items, .. } => names(items),
    }
}

fn interval(lo: &Number, hi: &Number) -> String {
    format!("[{}, {}]", format_number(lo.value), format_number(hi.value))
}

/// `{A, B}`.
fn names(items: &[Ident]) -> String {
    let names: Vec<&str> = items.iter().map(|i| i.name.as_str()).collect();
    format!("{{{}}}", names.join(", "))
}

/// ` (P = v, ...)`, or nothing without arguments.
fn args(args: &[Arg]) -> String {
    if args.is_empty() {
        return String::new();
    }
    let args: Vec<String> = args
        .iter()
        .map(|a| format!("{} = {}", a.name.name, format_number(a.value.value)))
        .collect();
    format!(" ({})", args.join(", "))
}

/// `Name : type unit`, as in `SENSOR`, `TRACK` and action parameters.
fn feature(name: &Ident, ty: &TypeExpr, unit: &Option<Ident>) -> String {
    let ty = match ty {
        TypeExpr::Bool { .. } => "bool".to_string(),
        TypeExpr::Int { lo, hi, .. } => format!("int {}", interval(lo, hi)),
        TypeExpr::Real { lo, hi, .. } => format!("real {}", interval(lo, hi)),
        TypeExpr::Enum { variants, .. } => format!("enum {}", names(variants)),
    };
    match unit {
        Some(u) => format!("{} : {ty} {}", name.name, u.name),
        None => format!("{} : {ty}", name.name),
    }
}

/// `ACTION Name (P : type unit, ...) NEEDS EXIST (...)` on one line.
fn action_decl(a: &ActionDecl) -> String {
    let mut text = format!("ACTION {}", a.name.name);
    if !a.params.is_empty() {
        let params: Vec<String> = a
            .params
            .iter()
            .map(|p| feature(&p.name, &p.ty, &p.unit))
            .collect();
        text.push_str(&format!(" ({})", params.join(", ")));
    }
    if let Some(needs) = &a.needs {
        text.push_str(&format!(" NEEDS EXIST ({})", print_condition(needs)));
    }
    text
}

/// What an expectation asks, as its `THEN` part writes it after the
/// keyword: `NOT Action = {A, B} AND Speed <= 0.2`.
pub fn print_asks(e: &Expect) -> String {
    let names: Vec<&str> = e.actions.iter().map(|a| a.name.as_str()).collect();
    let not = if e.negated { "NOT " } else { "" };
    let mut asks: Vec<String> = match names.as_slice() {
        [] => Vec::new(),
        [one] => vec![format!("{not}Action = {one}")],
        many => vec![format!("{not}Action = {{{}}}", many.join(", "))],
    };
    asks.extend(e.params.iter().map(predicate));
    asks.join(" AND ")
}

/// A condition (or part of one) on one line, as a message quotes it:
/// `A = B AND EXIST (C < 1)`.
pub fn print_condition(conjuncts: &[Conjunct]) -> String {
    let parts: Vec<String> = conjuncts
        .iter()
        .map(|c| match c {
            Conjunct::Pred(p) => predicate(p),
            Conjunct::Exist(e) => {
                format!(
                    "{}EXIST ({})",
                    if e.negated { "NOT " } else { "" },
                    print_condition(&e.body)
                )
            }
        })
        .collect();
    parts.join(" AND ")
}
