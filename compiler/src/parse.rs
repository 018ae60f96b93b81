//! Text to syntax tree. Parsing never fails: it returns the items it could
//! read *and* a diagnostic for each item it could not.
//!
//! The logos token stream cuts the file at the keywords that start items
//! (`RULE`, `SENSOR`, ...); pest then parses each piece with the grammar of
//! `grammar/srm.pest`. A broken rule therefore costs only that rule, and every
//! syntax error of a file is reported at once.

use pest::Parser as _;
use pest::error::{ErrorVariant, InputLocation};
use pest::iterators::Pair;
use pest_derive::Parser;

use crate::ast::*;
use crate::codes::Code;
use crate::diag::Diagnostic;
use crate::lex::{self, Tok};

/// The deepest nesting of `(`, `[` and `{` accepted.
pub const MAX_DEPTH: usize = 32;

#[derive(Parser)]
#[grammar = "../../grammar/srm.pest"]
struct SrmParser;

/// Parses a whole file.
pub fn parse(src: &str) -> (File, Vec<Diagnostic>) {
    pest::set_error_detail(true);
    let tokens = lex::tokens(src);
    let mut file = File::default();
    let mut diags = Vec::new();

    let starts: Vec<usize> = tokens
        .iter()
        .filter(|t| t.tok.starts_item())
        .map(|t| t.span.start)
        .collect();
    let first = starts.first().copied().unwrap_or(src.len());
    if let Some(junk) = tokens
        .iter()
        .find(|t| !t.tok.is_trivia() && t.span.start < first)
    {
        diags.push(Diagnostic::new(Code::Syntax, "expected an item").primary(
            junk.span.clone(),
            "expected RULE, EXPECT, USE, PLATFORM, SENSOR, TRACK or ACTION here",
        ));
    }

    for (i, &start) in starts.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(src.len());
        match parse_item(src, start, end, &tokens) {
            Ok(item) => file.items.push(item),
            Err(d) => diags.push(d),
        }
    }
    (file, diags)
}

/// Parses the item in `src[start..end]`.
fn parse_item(
    src: &str,
    start: usize,
    end: usize,
    tokens: &[lex::Token],
) -> Result<Item, Diagnostic> {
    check_depth(tokens, start, end)?;
    let text = &src[start..end];
    let mut pairs = SrmParser::parse(Rule::item_entry, text)
        .map_err(|e| syntax_error(e, src, start, tokens))?;
    let entry = pairs.next().expect("item_entry matched");
    let item = entry
        .into_inner()
        .next()
        .expect("item_entry holds one item");
    Builder { base: start }.item(item)
}

/// Rejects nesting deeper than [`MAX_DEPTH`] before pest recurses into it.
fn check_depth(tokens: &[lex::Token], start: usize, end: usize) -> Result<(), Diagnostic> {
    let mut depth = 0usize;
    let from = tokens.partition_point(|t| t.span.start < start);
    for t in tokens[from..].iter().take_while(|t| t.span.start < end) {
        match t.tok {
            Tok::LParen | Tok::LBracket | Tok::LBrace => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(Diagnostic::new(Code::TooDeep, "nesting too deep").primary(
                        t.span.clone(),
                        format!("more than {MAX_DEPTH} levels deep here"),
                    ));
                }
            }
            Tok::RParen | Tok::RBracket | Tok::RBrace => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

/// Turns a pest error into a located diagnostic. With pest's error detail
/// on, the position is the furthest the parser got and the expectation lists
/// what could stand there, literal punctuation included.
fn syntax_error(
    e: pest::error::Error<Rule>,
    src: &str,
    base: usize,
    tokens: &[lex::Token],
) -> Diagnostic {
    // The furthest attempt is used when it stands at the start of a token
    // (or at the end): attempts inside a keyword's look-ahead end mid-token.
    let at_token = |pos: usize| {
        pos >= src.len()
            || tokens
                .iter()
                .any(|t| t.span.start == pos && !t.tok.is_trivia())
    };
    // Nor is it when it stands right after a keyword where pest itself
    // stops at the keyword (`int/s` as a unit: the attempt is the keyword
    // look-ahead's, after `int`; the error is the keyword).
    let stops_at_keyword = |pos: usize| {
        let here = match e.location {
            InputLocation::Pos(p) | InputLocation::Span((p, _)) => base + p,
        };
        tokens.iter().any(|t| {
            t.span.start == here
                && t.span.end == pos
                && lex::KEYWORDS.contains(&&src[t.span.clone()])
        })
    };
    let (at, expected) = match furthest_attempt(&e)
        .filter(|(pos, _)| at_token(base + pos) && !stops_at_keyword(base + pos))
    {
        Some((pos, expected)) => (base + pos, expected),
        None => {
            let pos = match e.location {
                InputLocation::Pos(p) => p,
                InputLocation::Span((s, _)) => s,
            };
            let expected = match &e.variant {
                ErrorVariant::ParsingError { positives, .. } => describe_expected(
                    positives
                        .iter()
                        .map(|r| rule_name(*r).to_string())
                        .collect(),
                ),
                ErrorVariant::CustomError { message } => message.clone(),
            };
            (base + pos, expected)
        }
    };
    let found = tokens
        .iter()
        .find(|t| t.span.start >= at && !t.tok.is_trivia());
    let (span, found_text) = match found {
        Some(t) if t.span.start == at => {
            (t.span.clone(), format!("found `{}`", &src[t.span.clone()]))
        }
        _ if at >= src.len() => (
            src.len()..src.len(),
            "found the end of the file".to_string(),
        ),
        _ => (at..at + next_char_len(src, at), "here".to_string()),
    };
    // A reserved word that looks like a name (`int`, `real`, `strength`)
    // where a name, unit or condition could stand gets a help line.
    let word = &src[span.clone()];
    let reserved = found.is_some_and(|t| t.tok == Tok::Ident && t.span == span)
        && lex::KEYWORDS.contains(&word)
        && ["a name", "a unit", "a condition"]
            .iter()
            .any(|e| expected.contains(e));
    let help =
        reserved.then(|| format!("`{word}` is a keyword; names and units cannot be keywords"));
    let diag =
        Diagnostic::new(Code::Syntax, format!("expected {expected}")).primary(span, found_text);
    match help {
        Some(h) => diag.help(h),
        None => diag,
    }
}

/// The furthest position pest tried and what it expected there.
fn furthest_attempt(e: &pest::error::Error<Rule>) -> Option<(usize, String)> {
    let attempts = e.parse_attempts()?;
    // Literal tokens (punctuation, keywords written inline); character
    // ranges come from inside named rules, and `//` is the comment rule.
    let mut names: Vec<String> = attempts
        .expected_tokens()
        .iter()
        .map(|t| t.to_string())
        .filter(|text| {
            let is_range = text.chars().count() == 4 && text.get(1..3) == Some("..");
            !text.trim().is_empty() && !is_range && text != "BUILTIN_RULE" && text != "//"
        })
        .map(|text| match text.as_str() {
            // The first characters of names, numbers and paths.
            "_" => "a name".to_string(),
            "-" => "a number".to_string(),
            "\"" => "a quoted path".to_string(),
            _ => format!("`{text}`"),
        })
        .collect();
    let has_tokens = !names.is_empty();
    for stack in attempts.call_stacks() {
        let Some(&kind) = stack.deepest.get_rule() else {
            continue;
        };
        // With literal tokens at hand, name only the rules that are tokens
        // themselves, not the constructs around them.
        if has_tokens && !is_token_rule(kind) {
            continue;
        }
        let name = rule_name(kind);
        if name != "something else" {
            names.push(name.to_string());
        }
    }
    (!names.is_empty()).then(|| (attempts.max_position, describe_expected(names)))
}

fn next_char_len(src: &str, at: usize) -> usize {
    src[at..].chars().next().map_or(0, char::len_utf8)
}

/// "a name, `=` or `AND`" from the things pest wanted.
fn describe_expected(mut names: Vec<String>) -> String {
    names.sort_unstable();
    names.dedup();
    match names.as_slice() {
        [] => "something else".to_string(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

/// Rules that match a single token.
fn is_token_rule(kind: Rule) -> bool {
    is_keyword(kind)
        || matches!(
            kind,
            Rule::ident | Rule::number | Rule::string | Rule::op | Rule::unit | Rule::EOI
        )
}

/// How a grammar rule reads in an error message.
fn rule_name(kind: Rule) -> &'static str {
    match kind {
        Rule::ident => "a name",
        Rule::number => "a number",
        Rule::string => "a quoted path",
        Rule::op => "a comparison (`=`, `<`, `<=`, `>`, `>=`)",
        Rule::interval => "an interval `[lo, hi]`",
        Rule::set => "a set `{A, B}`",
        Rule::unit => "a unit",
        Rule::kw_platform => "`PLATFORM`",
        Rule::kw_use => "`USE`",
        Rule::kw_sensor => "`SENSOR`",
        Rule::kw_track => "`TRACK`",
        Rule::kw_action => "`ACTION`",
        Rule::kw_needs => "`NEEDS`",
        Rule::kw_rule => "`RULE`",
        Rule::kw_expect => "`EXPECT`",
        Rule::kw_if => "`IF`",
        Rule::kw_then => "`THEN`",
        Rule::kw_and => "`AND`",
        Rule::kw_not => "`NOT`",
        Rule::kw_exist => "`EXIST`",
        Rule::kw_strength => "`strength`",
        Rule::kw_action_lhs => "`Action`",
        Rule::kw_bool
        | Rule::kw_int
        | Rule::kw_real
        | Rule::kw_enum
        | Rule::bool_type
        | Rule::int_type
        | Rule::real_type
        | Rule::enum_type => "a type (`bool`, `int [lo, hi]`, `real [lo, hi]`, `enum {...}`)",
        Rule::predicate | Rule::exist | Rule::group | Rule::condition | Rule::not => "a condition",
        Rule::args | Rule::arg => "action arguments",
        Rule::param_decls | Rule::param_decl => "parameter declarations",
        Rule::EOI => "the end of the item",
        _ => "something else",
    }
}

/// Builds tree nodes from pest pairs, shifting spans by the item's offset.
struct Builder {
    base: usize,
}

impl Builder {
    fn span(&self, p: &Pair<Rule>) -> Span {
        let s = p.as_span();
        self.base + s.start()..self.base + s.end()
    }

    fn ident(&self, p: Pair<Rule>) -> Ident {
        Ident {
            name: p.as_str().to_string(),
            span: self.span(&p),
        }
    }

    fn number(&self, p: Pair<Rule>) -> Result<Number, Diagnostic> {
        let span = self.span(&p);
        let value: f64 = p
            .as_str()
            .parse()
            .expect("the grammar admits only valid floats");
        if !value.is_finite() {
            return Err(Diagnostic::new(Code::BadNumber, "number out of range")
                .primary(span, "this is not a finite number"));
        }
        Ok(Number { value, span })
    }

    fn item(&self, p: Pair<Rule>) -> Result<Item, Diagnostic> {
        let span = self.span(&p);
        let kind = p.as_rule();
        let mut inner = p.into_inner().filter(|q| !is_keyword(q.as_rule()));
        Ok(match kind {
            Rule::platform => Item::Platform(self.ident(inner.next().expect("platform name"))),
            Rule::use_decl => {
                let t = inner.next().expect("use target");
                let target = match t.as_rule() {
                    Rule::string => {
                        let s = t.as_str();
                        UseTarget::Path {
                            path: s[1..s.len() - 1].to_string(),
                            span: self.span(&t),
                        }
                    }
                    _ => UseTarget::Builtin(self.ident(t)),
                };
                Item::Use(UseDecl { target, span })
            }
            Rule::sensor_decl | Rule::track_decl => {
                let name = self.ident(inner.next().expect("feature name"));
                let ty = self.type_expr(inner.next().expect("feature type"))?;
                let unit = inner.next().map(|u| self.ident(u));
                let decl = FeatureDecl {
                    name,
                    ty,
                    unit,
                    span,
                };
                if kind == Rule::sensor_decl {
                    Item::Sensor(decl)
                } else {
                    Item::Track(decl)
                }
            }
            Rule::action_decl => {
                let name = self.ident(inner.next().expect("action name"));
                let mut params = Vec::new();
                let mut needs = None;
                for q in inner {
                    match q.as_rule() {
                        Rule::param_decls => {
                            for pd in q.into_inner() {
                                params.push(self.param_decl(pd)?);
                            }
                        }
                        Rule::needs => {
                            let cond = q
                                .into_inner()
                                .find(|c| c.as_rule() == Rule::condition)
                                .expect("needs body");
                            needs = Some(self.condition(cond)?);
                        }
                        r => unreachable!("unexpected {r:?} in an action declaration"),
                    }
                }
                Item::Action(ActionDecl {
                    name,
                    params,
                    needs,
                    span,
                })
            }
            Rule::rule => Item::Rule(self.rule(inner, span)?),
            Rule::expect => Item::Expect(self.expect(inner, span)?),
            r => unreachable!("unexpected item {r:?}"),
        })
    }

    fn param_decl(&self, p: Pair<Rule>) -> Result<ParamDecl, Diagnostic> {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let name = self.ident(inner.next().expect("param name"));
        let ty = self.type_expr(inner.next().expect("param type"))?;
        let unit = inner.next().map(|u| self.ident(u));
        Ok(ParamDecl {
            name,
            ty,
            unit,
            span,
        })
    }

    fn type_expr(&self, p: Pair<Rule>) -> Result<TypeExpr, Diagnostic> {
        let span = self.span(&p);
        let kind = p.as_rule();
        let mut inner = p.into_inner().filter(|q| !is_keyword(q.as_rule()));
        Ok(match kind {
            Rule::bool_type => TypeExpr::Bool { span },
            Rule::int_type | Rule::real_type => {
                let (lo, hi) = self.interval(inner.next().expect("type range"))?;
                if kind == Rule::int_type {
                    TypeExpr::Int { lo, hi, span }
                } else {
                    TypeExpr::Real { lo, hi, span }
                }
            }
            Rule::enum_type => TypeExpr::Enum {
                variants: inner.map(|v| self.ident(v)).collect(),
                span,
            },
            r => unreachable!("unexpected type {r:?}"),
        })
    }

    fn interval(&self, p: Pair<Rule>) -> Result<(Number, Number), Diagnostic> {
        let mut inner = p.into_inner();
        let lo = self.number(inner.next().expect("lower bound"))?;
        let hi = self.number(inner.next().expect("upper bound"))?;
        Ok((lo, hi))
    }

    fn rule<'i>(
        &self,
        mut inner: impl Iterator<Item = Pair<'i, Rule>>,
        span: Span,
    ) -> Result<crate::ast::Rule, Diagnostic> {
        let name = self.ident(inner.next().expect("rule name"));
        let strength = self.number(inner.next().expect("strength"))?;
        let mut condition = Vec::new();
        let mut action = None;
        for q in inner {
            match q.as_rule() {
                Rule::condition => condition = self.condition(q)?,
                Rule::then => action = Some(self.then(q)?),
                r => unreachable!("unexpected {r:?} in a rule"),
            }
        }
        Ok(crate::ast::Rule {
            name,
            strength,
            condition,
            action: action.expect("the grammar requires THEN"),
            span,
        })
    }

    fn expect<'i>(
        &self,
        mut inner: impl Iterator<Item = Pair<'i, Rule>>,
        span: Span,
    ) -> Result<Expect, Diagnostic> {
        let name = self.ident(inner.next().expect("expectation name"));
        let mut condition = Vec::new();
        let mut then = None;
        for q in inner {
            match q.as_rule() {
                Rule::condition => condition = self.condition(q)?,
                Rule::expect_then => then = Some(q),
                r => unreachable!("unexpected {r:?} in an expectation"),
            }
        }
        let then = then.expect("the grammar requires THEN");
        // From `THEN` to the end of what it asks, without the white space
        // the grammar's last try of `AND` took.
        let start = self.span(&then).start;
        let end = then.clone().into_inner().last().map(|q| self.span(&q).end);
        let then_span = start..end.unwrap_or(start);
        let mut negated = false;
        let mut actions = Vec::new();
        let mut params = Vec::new();
        for q in then.into_inner() {
            match q.as_rule() {
                Rule::action_ask => {
                    for a in q.into_inner() {
                        match a.as_rule() {
                            Rule::not => negated = true,
                            Rule::ident => actions.push(self.ident(a)),
                            Rule::set => actions.extend(a.into_inner().map(|i| self.ident(i))),
                            _ => {}
                        }
                    }
                }
                Rule::predicate => params.push(self.predicate(q)?),
                _ => {}
            }
        }
        Ok(Expect {
            name,
            condition,
            negated,
            actions,
            params,
            then_span,
            span,
        })
    }

    /// `THEN Action = Name (args)`; the call's span runs from `Name` to the end.
    fn then(&self, p: Pair<Rule>) -> Result<ActionCall, Diagnostic> {
        let end = self.span(&p).end;
        let mut inner = p.into_inner().filter(|q| !is_keyword(q.as_rule()));
        let name = self.ident(inner.next().expect("action name"));
        let mut args = Vec::new();
        if let Some(a) = inner.next() {
            for arg in a.into_inner() {
                let span = self.span(&arg);
                let mut parts = arg.into_inner();
                let name = self.ident(parts.next().expect("arg name"));
                let value = self.number(parts.next().expect("arg value"))?;
                args.push(Arg { name, value, span });
            }
        }
        Ok(ActionCall {
            span: name.span.start..end,
            name,
            args,
        })
    }

    fn condition(&self, p: Pair<Rule>) -> Result<Vec<Conjunct>, Diagnostic> {
        let mut out = Vec::new();
        self.conjuncts_into(p, &mut out)?;
        Ok(out)
    }

    /// Flattens groups: `(A AND B) AND C` gives `[A, B, C]`.
    fn conjuncts_into(&self, p: Pair<Rule>, out: &mut Vec<Conjunct>) -> Result<(), Diagnostic> {
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::kw_and => {}
                Rule::group => {
                    let cond = q.into_inner().next().expect("group body");
                    self.conjuncts_into(cond, out)?;
                }
                Rule::exist => {
                    let span = self.span(&q);
                    let mut negated = false;
                    let mut body = Vec::new();
                    for r in q.into_inner() {
                        match r.as_rule() {
                            Rule::not => negated = true,
                            Rule::condition => body = self.condition(r)?,
                            _ => {}
                        }
                    }
                    out.push(Conjunct::Exist(Exist {
                        negated,
                        body,
                        span,
                    }));
                }
                Rule::predicate => out.push(Conjunct::Pred(self.predicate(q)?)),
                r => unreachable!("unexpected {r:?} in a condition"),
            }
        }
        Ok(())
    }

    fn predicate(&self, p: Pair<Rule>) -> Result<Predicate, Diagnostic> {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let feature = self.ident(inner.next().expect("feature"));
        let op_pair = inner.next().expect("operator");
        let op_span = self.span(&op_pair);
        let op = match op_pair.as_str() {
            "=" => Op::Eq,
            "<" => Op::Lt,
            "<=" => Op::Le,
            ">" => Op::Gt,
            ">=" => Op::Ge,
            o => unreachable!("unexpected operator {o}"),
        };
        let v = inner.next().expect("value");
        let value = match v.as_rule() {
            Rule::number => Value::Number(self.number(v)?),
            Rule::ident => Value::Ident(self.ident(v)),
            Rule::interval => {
                let vspan = self.span(&v);
                let (lo, hi) = self.interval(v)?;
                Value::Interval {
                    lo,
                    hi,
                    span: vspan,
                }
            }
            Rule::set => {
                let vspan = self.span(&v);
                Value::Set {
                    items: v.into_inner().map(|i| self.ident(i)).collect(),
                    span: vspan,
                }
            }
            r => unreachable!("unexpected value {r:?}"),
        };
        Ok(Predicate {
            feature,
            op,
            op_span,
            value,
            span,
        })
    }
}

fn is_keyword(r: Rule) -> bool {
    matches!(
        r,
        Rule::kw_platform
            | Rule::kw_use
            | Rule::kw_sensor
            | Rule::kw_track
            | Rule::kw_action
            | Rule::kw_needs
            | Rule::kw_rule
            | Rule::kw_expect
            | Rule::kw_if
            | Rule::kw_then
            | Rule::kw_and
            | Rule::kw_not
            | Rule::kw_exist
            | Rule::kw_strength
            | Rule::kw_action_lhs
            | Rule::kw_bool
            | Rule::kw_int
            | Rule::kw_real
            | Rule::kw_enum
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../examples/paper_rule.srm");
    const STDLIB: &str = include_str!("../../stdlib/pioneer3at.srm");

    #[test]
    fn the_papers_rule_parses_as_written() {
        let (file, diags) = parse(PAPER);
        assert!(diags.is_empty(), "{diags:?}");
        let [Item::Rule(rule)] = file.items.as_slice() else {
            panic!("one rule expected")
        };
        assert_eq!(rule.name.name, "AvdFrontRobot");
        assert_eq!(rule.strength.value, 0.85);
        assert_eq!(rule.condition.len(), 3, "the sensor group is flattened");
        let Conjunct::Exist(e) = &rule.condition[2] else {
            panic!("EXIST expected")
        };
        assert!(!e.negated);
        assert_eq!(e.body.len(), 3);
        assert_eq!(rule.action.name.name, "TurnLeft");
        assert_eq!(rule.action.args.len(), 2);
        assert_eq!(
            &PAPER[rule.action.span.clone()],
            "TurnLeft (Speed = 0, Turn_rate = 30)"
        );
        assert_eq!(&PAPER[rule.span.clone()], PAPER.trim_end());
    }

    #[test]
    fn the_standard_vocabulary_parses() {
        let (file, diags) = parse(STDLIB);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(file.items.len(), 1 + 3 + 4 + 7);
    }

    #[test]
    fn every_broken_item_is_reported_and_the_rest_kept() {
        let src = "RULE A (strength = 0.5) IF Stall = THEN Action = ConsumeTarget\n\
                   RULE B (strength = 0.5) THEN Action = ConsumeTarget\n\
                   RULE C (strength 0.5) THEN Action = ConsumeTarget\n";
        let (file, diags) = parse(src);
        assert_eq!(file.items.len(), 1);
        assert_eq!(diags.len(), 2);
        assert!(diags.iter().all(|d| d.code == Code::Syntax));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let src = format!(
            "RULE A (strength = 0.5) IF {}Stall = false{} THEN Action = ConsumeTarget",
            "(".repeat(10_000),
            ")".repeat(10_000)
        );
        let (_, diags) = parse(&src);
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].code, Code::TooDeep);
    }

    #[test]
    fn not_exist_and_sets_parse() {
        let src = "RULE Free (strength = 0.2)\nIF NOT EXIST (Range < 1 AND Identity = {Robot, Obstacle})\nTHEN Action = MoveStraight (Speed = 0.5)";
        let (file, diags) = parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        let Item::Rule(r) = &file.items[0] else {
            panic!()
        };
        let Conjunct::Exist(e) = &r.condition[0] else {
            panic!()
        };
        assert!(e.negated);
        let Conjunct::Pred(p) = &e.body[1] else {
            panic!()
        };
        assert!(matches!(&p.value, Value::Set { items, .. } if items.len() == 2));
    }

    #[test]
    fn huge_numbers_are_errors() {
        let (_, diags) = parse("RULE A (strength = 1e999) THEN Action = ConsumeTarget");
        assert_eq!(diags[0].code, Code::BadNumber);
    }
}
