//! The syntax tree of a `.srm` file, with byte spans into its source.
//!
//! The tree is what the parser produces, the type checker reads, the learner
//! mutates and the printer prints. It knows nothing about any vocabulary:
//! names are plain identifiers until [`crate::check`] resolves them.
//!
//! Parentheses that only group a conjunction are not kept: `(A AND B) AND C`
//! and `A AND B AND C` give the same tree.

use serde::{Deserialize, Serialize};

/// A byte range into the source text.
pub type Span = std::ops::Range<usize>;

/// A name, as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// A numeric literal and its value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Number {
    pub value: f64,
    pub span: Span,
}

/// A whole file: its items in source order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct File {
    pub items: Vec<Item>,
}

impl File {
    /// The path of the vocabulary file the file uses (`USE "path"`), as
    /// written; `None` for the standard or a built-in vocabulary.
    pub fn used_path(&self) -> Option<&str> {
        self.items.iter().find_map(|item| match item {
            Item::Use(UseDecl {
                target: UseTarget::Path { path, .. },
                ..
            }) => Some(path.as_str()),
            _ => None,
        })
    }
}

/// One top-level item.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Item {
    /// `PLATFORM Name`: this file declares the vocabulary called `Name`.
    Platform(Ident),
    /// `USE Name` or `USE "path.srm"`: the vocabulary the rules are checked against.
    Use(UseDecl),
    /// `SENSOR Name : type unit`: one of the robot's own sensors.
    Sensor(FeatureDecl),
    /// `TRACK Name : type unit`: an attribute every track carries.
    Track(FeatureDecl),
    /// `ACTION Name (Param : type unit, ...) NEEDS EXIST (...)`.
    Action(ActionDecl),
    /// `RULE Name (strength = s) IF ... THEN Action = ...`.
    Rule(Rule),
    /// `EXPECT Name IF ... THEN [NOT] Action = ...`.
    Expect(Expect),
}

impl Item {
    /// The span of the whole item.
    pub fn span(&self) -> Span {
        match self {
            Item::Platform(id) => id.span.clone(),
            Item::Use(u) => u.span.clone(),
            Item::Sensor(d) | Item::Track(d) => d.span.clone(),
            Item::Action(a) => a.span.clone(),
            Item::Rule(r) => r.span.clone(),
            Item::Expect(e) => e.span.clone(),
        }
    }
}

/// `USE ...`: a vocabulary named by its platform name or by a path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UseDecl {
    pub target: UseTarget,
    pub span: Span,
}

/// What a `USE` names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum UseTarget {
    /// A vocabulary shipped in `stdlib/`, by its `PLATFORM` name.
    Builtin(Ident),
    /// A vocabulary file, relative to the file that uses it (quotes removed).
    Path { path: String, span: Span },
}

/// The declaration of a sensor or a track attribute.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureDecl {
    pub name: Ident,
    pub ty: TypeExpr,
    pub unit: Option<Ident>,
    pub span: Span,
}

/// A declared type: `bool`, `int [lo, hi]`, `real [lo, hi]` or `enum { A, B }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum TypeExpr {
    Bool { span: Span },
    Int { lo: Number, hi: Number, span: Span },
    Real { lo: Number, hi: Number, span: Span },
    Enum { variants: Vec<Ident>, span: Span },
}

impl TypeExpr {
    /// The span of the type expression.
    pub fn span(&self) -> Span {
        match self {
            TypeExpr::Bool { span }
            | TypeExpr::Int { span, .. }
            | TypeExpr::Real { span, .. }
            | TypeExpr::Enum { span, .. } => span.clone(),
        }
    }
}

/// The declaration of an action.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionDecl {
    pub name: Ident,
    pub params: Vec<ParamDecl>,
    /// `NEEDS EXIST (...)`: a rule firing this action must have an `EXIST`
    /// group at least as strict as this one; its matching track is the
    /// action's witness (what `ApproachTarget` steers to).
    pub needs: Option<Vec<Conjunct>>,
    pub span: Span,
}

/// A typed parameter of an action.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamDecl {
    pub name: Ident,
    pub ty: TypeExpr,
    pub unit: Option<Ident>,
    pub span: Span,
}

/// A rule: `RULE Name (strength = s) IF condition THEN Action = A (P = v, ...)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    pub name: Ident,
    pub strength: Number,
    /// The conjuncts of the `IF` part, in source order; empty when the rule
    /// has no `IF` (it then always matches).
    pub condition: Vec<Conjunct>,
    pub action: ActionCall,
    pub span: Span,
}

/// An expectation: `EXPECT Name IF condition THEN Action = A`, `= {A, B}`,
/// or `THEN NOT Action = ...`, and tests of parameters (`AND Speed <= 0.2`,
/// or those alone). Wherever the condition holds, the rule that fires must
/// do one of the actions (with `NOT`: none of them), whatever the tie
/// draws, no rule firing counting as no action; and, if its action has a
/// parameter tested, give it a value the test admits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Expect {
    pub name: Ident,
    /// The conjuncts of the `IF` part; empty when there is no `IF` (the
    /// expectation then covers every state).
    pub condition: Vec<Conjunct>,
    /// `THEN NOT Action = ...`.
    pub negated: bool,
    /// The actions named, in source order; empty when only parameters are
    /// tested.
    pub actions: Vec<Ident>,
    /// The tests of parameters, in source order.
    pub params: Vec<Predicate>,
    /// The `THEN` part, from `THEN` to the end.
    pub then_span: Span,
    pub span: Span,
}

/// One conjunct of a condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Conjunct {
    /// A test of one sensor (at top level) or track attribute (inside `EXIST`).
    Pred(Predicate),
    /// `EXIST (...)` or `NOT EXIST (...)`: some (no) track satisfies the body.
    Exist(Exist),
}

impl Conjunct {
    /// The span of the conjunct.
    pub fn span(&self) -> Span {
        match self {
            Conjunct::Pred(p) => p.span.clone(),
            Conjunct::Exist(e) => e.span.clone(),
        }
    }
}

/// `[NOT] EXIST ( body )`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Exist {
    pub negated: bool,
    pub body: Vec<Conjunct>,
    pub span: Span,
}

/// `Name op value`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Predicate {
    pub feature: Ident,
    pub op: Op,
    pub op_span: Span,
    pub value: Value,
    pub span: Span,
}

/// A comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Op {
    Eq,
    Lt,
    Le,
    Gt,
    Ge,
}

impl Op {
    /// The operator as written.
    pub fn as_str(self) -> &'static str {
        match self {
            Op::Eq => "=",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
        }
    }
}

/// The right-hand side of a predicate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// `2.5`
    Number(Number),
    /// `[lo, hi]`, closed at both ends.
    Interval { lo: Number, hi: Number, span: Span },
    /// `Robot`, `true`, `false`.
    Ident(Ident),
    /// `{Robot, Target}`: any of these enum values.
    Set { items: Vec<Ident>, span: Span },
}

impl Value {
    /// The span of the value.
    pub fn span(&self) -> Span {
        match self {
            Value::Number(n) => n.span.clone(),
            Value::Interval { span, .. } | Value::Set { span, .. } => span.clone(),
            Value::Ident(id) => id.span.clone(),
        }
    }
}

/// `Action = Name (Param = value, ...)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionCall {
    pub name: Ident,
    pub args: Vec<Arg>,
    pub span: Span,
}

/// `Param = value`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arg {
    pub name: Ident,
    pub value: Number,
    pub span: Span,
}

/// Visits every span of a tree mutably; used to compare trees "spans aside".
pub trait VisitSpans {
    /// Calls `f` on every span in `self`.
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span));

    /// Sets every span to `0..0`, so that trees parsed from differently laid
    /// out texts compare equal when they mean the same.
    fn clear_spans(&mut self) {
        self.visit_spans(&mut |s| *s = 0..0);
    }
}

impl<T: VisitSpans> VisitSpans for Vec<T> {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.iter_mut().for_each(|x| x.visit_spans(f));
    }
}

impl<T: VisitSpans> VisitSpans for Option<T> {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        if let Some(x) = self {
            x.visit_spans(f);
        }
    }
}

impl VisitSpans for Ident {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        f(&mut self.span);
    }
}

impl VisitSpans for Number {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        f(&mut self.span);
    }
}

impl VisitSpans for File {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.items.visit_spans(f);
    }
}

impl VisitSpans for Item {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            Item::Platform(id) => id.visit_spans(f),
            Item::Use(u) => {
                f(&mut u.span);
                match &mut u.target {
                    UseTarget::Builtin(id) => id.visit_spans(f),
                    UseTarget::Path { span, .. } => f(span),
                }
            }
            Item::Sensor(d) | Item::Track(d) => d.visit_spans(f),
            Item::Action(a) => a.visit_spans(f),
            Item::Rule(r) => r.visit_spans(f),
            Item::Expect(e) => e.visit_spans(f),
        }
    }
}

impl VisitSpans for FeatureDecl {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.ty.visit_spans(f);
        self.unit.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for TypeExpr {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            TypeExpr::Bool { span } => f(span),
            TypeExpr::Int { lo, hi, span } | TypeExpr::Real { lo, hi, span } => {
                lo.visit_spans(f);
                hi.visit_spans(f);
                f(span);
            }
            TypeExpr::Enum { variants, span } => {
                variants.visit_spans(f);
                f(span);
            }
        }
    }
}

impl VisitSpans for ActionDecl {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.params.visit_spans(f);
        self.needs.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for ParamDecl {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.ty.visit_spans(f);
        self.unit.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for Rule {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.strength.visit_spans(f);
        self.condition.visit_spans(f);
        self.action.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for Expect {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.condition.visit_spans(f);
        self.actions.visit_spans(f);
        self.params.visit_spans(f);
        f(&mut self.then_span);
        f(&mut self.span);
    }
}

impl VisitSpans for Conjunct {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            Conjunct::Pred(p) => p.visit_spans(f),
            Conjunct::Exist(e) => {
                e.body.visit_spans(f);
                f(&mut e.span);
            }
        }
    }
}

impl VisitSpans for Predicate {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.feature.visit_spans(f);
        f(&mut self.op_span);
        self.value.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for Value {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            Value::Number(n) => n.visit_spans(f),
            Value::Interval { lo, hi, span } => {
                lo.visit_spans(f);
                hi.visit_spans(f);
                f(span);
            }
            Value::Ident(id) => id.visit_spans(f),
            Value::Set { items, span } => {
                items.visit_spans(f);
                f(span);
            }
        }
    }
}

impl VisitSpans for ActionCall {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.args.visit_spans(f);
        f(&mut self.span);
    }
}

impl VisitSpans for Arg {
    fn visit_spans(&mut self, f: &mut dyn FnMut(&mut Span)) {
        self.name.visit_spans(f);
        self.value.visit_spans(f);
        f(&mut self.span);
    }
}
