//! `PLATFORM`, `SENSOR`, `TRACK` and `ACTION` declarations to a
//! [`Vocabulary`], on top of a used one or from nothing.

use std::collections::{HashMap, HashSet};

use crate::ast::{self, Conjunct, Ident, Item, Span, TypeExpr};
use crate::codes::Code;
use crate::diag::Diagnostic;
use crate::vocab::{ActionDef, Feature, FeatureType, Vocabulary};

use super::typing::{self, ConjBuilder};
use super::{describe, suggest};

/// The most variants an enum may have (one bit each in a `u64`).
pub const MAX_VARIANTS: usize = 64;

/// Names whose declarations had errors. They are left out of the vocabulary;
/// a rule that uses one is not checked further and gets no error of its own
/// for it, so that one broken declaration gives one error.
#[derive(Clone, Debug, Default)]
pub struct Broken {
    pub sensors: HashSet<String>,
    pub tracks: HashSet<String>,
    pub actions: HashSet<String>,
}

impl Broken {
    pub fn is_empty(&self) -> bool {
        self.sensors.is_empty() && self.tracks.is_empty() && self.actions.is_empty()
    }

    /// Adds the names of `other`.
    pub fn extend(&mut self, other: Broken) {
        self.sensors.extend(other.sensors);
        self.tracks.extend(other.tracks);
        self.actions.extend(other.actions);
    }
}

/// The vocabulary that `file`'s `PLATFORM`, `SENSOR`, `TRACK` and `ACTION`
/// items declare (its `USE` and rules are ignored), and the diagnostics of
/// those declarations.
pub fn vocabulary(file: &ast::File) -> (Vocabulary, Vec<Diagnostic>) {
    let (vocab, _, diags) = extend(None, file);
    (vocab, diags)
}

/// `file`'s declarations added to `base` (the used vocabulary), with the
/// names whose declarations failed.
pub(super) fn extend(
    base: Option<&Vocabulary>,
    file: &ast::File,
) -> (Vocabulary, Broken, Vec<Diagnostic>) {
    let vocab = base.cloned().unwrap_or_else(|| Vocabulary::empty(""));
    let inherited = |fs: &[Feature]| fs.iter().map(|f| (f.name.clone(), None)).collect();
    let mut b = Builder {
        base: base.map(|v| v.platform.clone()),
        sensors: inherited(&vocab.sensors),
        tracks: inherited(&vocab.tracks),
        actions: vocab
            .actions
            .iter()
            .map(|a| (a.name.clone(), None))
            .collect(),
        vocab,
        platform: None,
        broken: Broken::default(),
        diags: Vec::new(),
    };
    for item in &file.items {
        match item {
            Item::Platform(id) => b.platform(id),
            Item::Sensor(d) => b.feature(d, Kind::Sensor),
            Item::Track(d) => b.feature(d, Kind::Track),
            Item::Use(_) | Item::Action(_) | Item::Rule(_) | Item::Expect(_) => {}
        }
    }
    // Actions last: their NEEDS may test tracks declared after them.
    for item in &file.items {
        if let Item::Action(a) = item {
            b.action(a);
        }
    }
    (b.vocab, b.broken, b.diags)
}

/// The declared names of one namespace, with where each was declared
/// (`None`: in the used vocabulary).
type Names = HashMap<String, Option<Span>>;

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Sensor,
    Track,
}

struct Builder {
    vocab: Vocabulary,
    /// The used vocabulary's platform name, if extending one.
    base: Option<String>,
    platform: Option<Span>,
    sensors: Names,
    tracks: Names,
    actions: Names,
    broken: Broken,
    diags: Vec<Diagnostic>,
}

/// Records `id` in `names`, or reports it as declared twice (`what`: "sensor").
fn declare(
    names: &mut Names,
    id: &Ident,
    what: &str,
    base: Option<&str>,
    diags: &mut Vec<Diagnostic>,
) -> bool {
    match names.get(&id.name) {
        None => {
            names.insert(id.name.clone(), Some(id.span.clone()));
            true
        }
        Some(Some(first)) => {
            diags.push(
                Diagnostic::new(
                    Code::DuplicateDecl,
                    format!("{what} `{}` is declared twice", id.name),
                )
                .primary(id.span.clone(), "declared again here")
                .secondary(first.clone(), "first declared here")
                .help("rename or delete one of the two declarations"),
            );
            false
        }
        Some(None) => {
            let base = base
                .filter(|b| !b.is_empty())
                .unwrap_or("the used vocabulary");
            diags.push(
                Diagnostic::new(
                    Code::DuplicateDecl,
                    format!("{what} `{}` is already declared by `{base}`", id.name),
                )
                .primary(id.span.clone(), "declared again here")
                .help("a used vocabulary can be extended, not changed: give this one another name"),
            );
            false
        }
    }
}

impl Builder {
    fn platform(&mut self, id: &Ident) {
        match &self.platform {
            Some(first) => self.diags.push(
                Diagnostic::new(Code::DuplicateHeader, "more than one PLATFORM")
                    .primary(id.span.clone(), "a second platform name")
                    .secondary(first.clone(), "the platform is named here")
                    .help("a file declares at most one platform: delete one"),
            ),
            None => {
                self.platform = Some(id.span.clone());
                self.vocab.platform = id.name.clone();
            }
        }
    }

    fn feature(&mut self, d: &ast::FeatureDecl, kind: Kind) {
        let (names, what, broken) = match kind {
            Kind::Sensor => (&mut self.sensors, "sensor", &mut self.broken.sensors),
            Kind::Track => (&mut self.tracks, "track attribute", &mut self.broken.tracks),
        };
        if !declare(names, &d.name, what, self.base.as_deref(), &mut self.diags) {
            return;
        }
        match feature_type(&d.ty, &mut self.diags) {
            Some(ty) => {
                let f = Feature {
                    name: d.name.name.clone(),
                    ty,
                    unit: d.unit.as_ref().map(|u| u.name.clone()),
                };
                match kind {
                    Kind::Sensor => self.vocab.sensors.push(f),
                    Kind::Track => self.vocab.tracks.push(f),
                }
            }
            None => {
                broken.insert(d.name.name.clone());
            }
        }
    }

    fn action(&mut self, a: &ast::ActionDecl) {
        if !declare(
            &mut self.actions,
            &a.name,
            "action",
            self.base.as_deref(),
            &mut self.diags,
        ) {
            return;
        }
        let mut ok = true;
        let mut names = Names::new();
        let mut params = Vec::new();
        for p in &a.params {
            if !declare(&mut names, &p.name, "parameter", None, &mut self.diags) {
                continue;
            }
            match feature_type(&p.ty, &mut self.diags) {
                Some(ty @ (FeatureType::Int { .. } | FeatureType::Real { .. })) => {
                    params.push(Feature {
                        name: p.name.name.clone(),
                        ty,
                        unit: p.unit.as_ref().map(|u| u.name.clone()),
                    });
                }
                Some(_) => {
                    ok = false;
                    self.diags.push(
                        Diagnostic::new(
                            Code::ParamType,
                            format!("parameter `{}` is not a number", p.name.name),
                        )
                        .primary(p.ty.span(), "a rule gives parameters as numbers")
                        .help("declare it `int [lo, hi]` or `real [lo, hi]`"),
                    );
                }
                None => ok = false,
            }
        }
        let needs = match &a.needs {
            Some(body) => match self.needs(body) {
                Some(c) => Some(c),
                None => {
                    ok = false;
                    None
                }
            },
            None => None,
        };
        if ok {
            self.vocab.actions.push(ActionDef {
                name: a.name.name.clone(),
                params,
                needs,
            });
        } else {
            self.broken.actions.insert(a.name.name.clone());
        }
    }

    /// The normal form of a `NEEDS EXIST (...)` body, or `None` after errors.
    fn needs(&mut self, body: &[Conjunct]) -> Option<crate::cond::Conj> {
        let mut ok = true;
        let mut conj = ConjBuilder::default();
        for c in body {
            let p = match c {
                Conjunct::Pred(p) => p,
                Conjunct::Exist(e) => {
                    ok = false;
                    self.diags.push(
                        Diagnostic::new(
                            Code::NeedsNotTrack,
                            "NEEDS EXIST ( ... ) holds only tests of track attributes",
                        )
                        .primary(e.span.clone(), "an EXIST inside NEEDS EXIST")
                        .help("write the track tests directly: `NEEDS EXIST (Identity = Target)`"),
                    );
                    continue;
                }
            };
            let name = &p.feature.name;
            let Some(id) = self.vocab.track(name) else {
                ok = false;
                if self.broken.tracks.contains(name) {
                    continue;
                }
                let d = if self.vocab.sensor(name).is_some() || self.broken.sensors.contains(name) {
                    Diagnostic::new(
                        Code::NeedsNotTrack,
                        format!("NEEDS may only test track attributes, and `{name}` is a sensor"),
                    )
                    .primary(p.feature.span.clone(), "one of the robot's own sensors")
                    .help("test it in the rules that use this action instead")
                } else {
                    unknown_track(&p.feature, &self.vocab)
                };
                self.diags.push(d);
                continue;
            };
            let f = &self.vocab.tracks[id];
            match typing::value_set(p, f) {
                Ok(set) => conj.add(id, f, set, p.span.clone()),
                Err(ds) => {
                    ok = false;
                    self.diags.extend(ds);
                }
            }
        }
        for (span, id) in &conj.always {
            self.diags
                .push(typing::always_holds(span.clone(), &self.vocab.tracks[*id]));
        }
        for c in &conj.conflicts {
            self.diags.push(typing::conflict(
                Code::NeverHolds,
                "no track can meet this NEEDS",
                c,
                &self.vocab.tracks[c.feature],
                "no rule can ever use this action: fix the bounds",
            ));
        }
        ok.then_some(conj.conj)
    }
}

/// E201 for a name tested inside `EXIST` that no track attribute has.
pub(super) fn unknown_track(id: &Ident, vocab: &Vocabulary) -> Diagnostic {
    let names: Vec<&str> = vocab.tracks.iter().map(|f| f.name.as_str()).collect();
    let d = Diagnostic::new(
        Code::UnknownFeature,
        format!("unknown track attribute `{}`", id.name),
    )
    .primary(
        id.span.clone(),
        format!("not a track attribute{}", of(vocab)),
    );
    suggest::unknown(d, id, &names, "track attributes")
}

/// " of Pioneer3AT", or nothing for an unnamed vocabulary.
pub(super) fn of(vocab: &Vocabulary) -> String {
    if vocab.platform.is_empty() {
        String::new()
    } else {
        format!(" of {}", vocab.platform)
    }
}

/// The checked type of a declaration, or `None` after reporting its errors.
fn feature_type(ty: &TypeExpr, diags: &mut Vec<Diagnostic>) -> Option<FeatureType> {
    match ty {
        TypeExpr::Bool { .. } => Some(FeatureType::Bool),
        TypeExpr::Int { lo, hi, span } | TypeExpr::Real { lo, hi, span } => {
            let int = matches!(ty, TypeExpr::Int { .. });
            let mut ok = true;
            if int {
                for b in [lo, hi].into_iter().filter(|b| b.value.fract() != 0.0) {
                    ok = false;
                    diags.push(
                        Diagnostic::new(
                            Code::IntBound,
                            format!(
                                "the bound `{}` of an int is not an integer",
                                describe::num(b.value)
                            ),
                        )
                        .primary(b.span.clone(), "not an integer")
                        .help("round the bound, or declare the feature `real`"),
                    );
                }
            }
            if lo.value > hi.value {
                ok = false;
                let (l, h) = (describe::num(lo.value), describe::num(hi.value));
                diags.push(
                    Diagnostic::new(Code::EmptyDeclRange, "the declared range is empty")
                        .primary(
                            span.clone(),
                            format!("no value is at least {l} and at most {h}"),
                        )
                        .help(format!("the lower bound comes first: `[{h}, {l}]`")),
                );
            }
            let (lo, hi) = (lo.value, hi.value);
            ok.then_some(if int {
                FeatureType::Int { lo, hi }
            } else {
                FeatureType::Real { lo, hi }
            })
        }
        TypeExpr::Enum { variants, .. } => {
            let mut names = Names::new();
            let mut out = Vec::new();
            for v in variants {
                if declare(&mut names, v, "enum variant", None, diags) {
                    out.push(v.name.clone());
                }
            }
            if out.len() > MAX_VARIANTS {
                let extra = variants.iter().find(|v| v.name == out[MAX_VARIANTS]);
                let span = extra.map_or(ty.span(), |v| v.span.clone());
                diags.push(
                    Diagnostic::new(
                        Code::EnumSize,
                        format!(
                            "an enum has at most {MAX_VARIANTS} variants, this one {}",
                            out.len()
                        ),
                    )
                    .primary(span, format!("variant number {}", MAX_VARIANTS + 1))
                    .help("merge variants, or split the feature into two enums"),
                );
                return None;
            }
            Some(FeatureType::Enum(out))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;
    use crate::vocab::STANDARD_SOURCE;

    fn build(src: &str) -> (Vocabulary, Vec<Code>) {
        let (file, syntax) = parse(src);
        assert!(syntax.is_empty(), "{syntax:?}");
        let (v, diags) = vocabulary(&file);
        (v, diags.iter().map(|d| d.code).collect())
    }

    #[test]
    fn the_standard_vocabulary_builds_clean() {
        let (v, codes) = build(STANDARD_SOURCE);
        assert_eq!(codes, []);
        assert_eq!(v.platform, "Pioneer3AT");
        assert_eq!(v.sensors.len(), 3);
        assert_eq!(v.tracks.len(), 4);
        assert_eq!(v.actions.len(), 7);
        let approach = &v.actions[v.action("ApproachTarget").unwrap()];
        let needs = approach.needs.as_ref().unwrap();
        assert_eq!(needs.tests.len(), 1);
        assert_eq!(needs.tests[0].feature, v.track("Identity").unwrap());
        assert_eq!(needs.tests[0].set, crate::cond::ValueSet::Members(0b0010));
        assert_eq!(v.tracks[0].unit.as_deref(), Some("m"));
    }

    #[test]
    fn duplicates_are_errors_in_each_namespace() {
        let (v, codes) = build(
            "SENSOR A : bool\nSENSOR A : bool\nTRACK A : bool\nACTION A\nACTION A\nACTION B (P : real [0, 1], P : real [0, 1])",
        );
        assert_eq!(
            codes,
            [
                Code::DuplicateDecl,
                Code::DuplicateDecl,
                Code::DuplicateDecl
            ]
        );
        assert_eq!(
            (v.sensors.len(), v.tracks.len(), v.actions.len()),
            (1, 1, 2)
        );
        assert_eq!(v.actions[1].params.len(), 1);
        let (_, codes) = build("TRACK K : enum { A, B, A }");
        assert_eq!(codes, [Code::DuplicateDecl]);
    }

    #[test]
    fn ranges_must_be_ordered_and_int_bounds_integral() {
        let (v, codes) =
            build("SENSOR A : real [4, 0]\nSENSOR B : int [0.5, 3]\nSENSOR C : int [3, 3]");
        assert_eq!(codes, [Code::EmptyDeclRange, Code::IntBound]);
        assert_eq!(v.sensors.len(), 1, "only the good one is kept");
    }

    #[test]
    fn enums_have_at_most_64_variants() {
        let variants = |n: usize| {
            (0..n)
                .map(|i| format!("V{i}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (v, codes) = build(&format!("TRACK K : enum {{{}}}", variants(64)));
        assert_eq!(codes, []);
        assert_eq!(
            v.tracks[0].ty.domain(),
            crate::cond::ValueSet::Members(u64::MAX)
        );
        let (_, codes) = build(&format!("TRACK K : enum {{{}}}", variants(65)));
        assert_eq!(codes, [Code::EnumSize]);
    }

    #[test]
    fn needs_may_only_test_track_attributes() {
        let src = "SENSOR S : bool\nTRACK T : bool\n\
                   ACTION A NEEDS EXIST (S = true)\nACTION B NEEDS EXIST (EXIST (T = true))\n\
                   ACTION C NEEDS EXIST (Tt = true)\nACTION D NEEDS EXIST (T = true)";
        let (v, codes) = build(src);
        assert_eq!(
            codes,
            [
                Code::NeedsNotTrack,
                Code::NeedsNotTrack,
                Code::UnknownFeature
            ]
        );
        assert_eq!(v.actions.len(), 1);
    }

    #[test]
    fn parameters_are_numbers() {
        let (v, codes) = build("ACTION A (P : bool)\nACTION B (P : int [0, 3] m)");
        assert_eq!(codes, [Code::ParamType]);
        assert_eq!(v.actions.len(), 1);
        assert_eq!(v.actions[0].params[0].unit.as_deref(), Some("m"));
    }

    #[test]
    fn an_extension_may_not_redeclare_a_used_name() {
        let (base, _) = build(STANDARD_SOURCE);
        let (file, _) = parse("SENSOR Stall : bool\nSENSOR Battery : real [0, 100] %");
        let (v, _, diags) = extend(Some(&base), &file);
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].code, Code::DuplicateDecl);
        assert!(
            diags[0].message.contains("Pioneer3AT"),
            "{}",
            diags[0].message
        );
        assert_eq!(v.sensors.len(), 4);
        assert_eq!(v.platform, "Pioneer3AT");
    }
}
