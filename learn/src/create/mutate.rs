//! Mutation: a child of a parent rule, made by one operator on its condition
//! or its action, guided by a state from the experience pool.
//!
//! With a guide the parent matches, every child matches it too (narrowing
//! keeps it admitted, an added test or group is one it passes). With a guide
//! the parent misses, widening moves a failing test towards it.

use rand::Rng;
use srm_compiler::ast;
use srm_compiler::check::check_rule;
use srm_compiler::cond::{Conj, Group};
use srm_compiler::vocab::{Feature, Vocabulary};

use super::draft::{Draft, MAX_GROUPS, MAX_TESTS, group};
use super::random::{conj_admitting, needs_group, random_conj, random_rule, test_count};
use super::values::{
    narrow, param_admits, perturb_param, random_param, random_set, set_admitting, testable, widen,
};
use super::{Operator, OperatorRates, StateSample, tracks};

/// How many times an operator is tried on a parent before another is picked.
const ATTEMPTS: usize = 4;
/// How often a group added from a guide with tracks is a `NOT EXIST`.
const NOT_EXIST_RATE: f64 = 0.2;

/// A child of `parent`: one operator applied to its condition or action,
/// each operator equally likely (see [`mutate_with`]).
pub fn mutate<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    parent: &ast::Rule,
    guide: Option<&StateSample>,
    name: &str,
    rng: &mut R,
) -> (ast::Rule, Operator) {
    mutate_with(vocab, parent, guide, name, &OperatorRates::default(), rng)
}

/// A child of `parent`: one operator, picked by `rates` among those that can
/// change this parent, applied to its condition or its action. `guide` is a
/// state from the experience pool (one where the parent was active, to
/// narrow around, or one it missed, to widen towards). The child keeps the
/// parent's strength and is named `name`.
///
/// A parent that does not check against `vocab`, or that no operator can
/// change, gives a random rule instead (reported as [`Operator::Random`]).
pub fn mutate_with<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    parent: &ast::Rule,
    guide: Option<&StateSample>,
    name: &str,
    rates: &OperatorRates,
    rng: &mut R,
) -> (ast::Rule, Operator) {
    let strength = parent.strength.value;
    let Ok(checked) = check_rule(parent, vocab) else {
        return (random_rule(vocab, name, strength, rng), Operator::Random);
    };
    let base = Draft::from_checked(checked);
    let keep = guide.filter(|g| base.matches(vocab, g));
    let ctx = Ctx {
        vocab,
        guide,
        keep: keep.is_some(),
    };
    let mut ops: Vec<(Operator, f64)> = Operator::MUTATIONS
        .iter()
        .map(|&op| (op, rates.rate(op)))
        .filter(|(_, r)| *r > 0.0)
        .collect();
    while !ops.is_empty() {
        let i = pick_weighted(&ops, rng);
        let op = ops.remove(i).0;
        for _ in 0..ATTEMPTS {
            let mut child = base.clone();
            if apply(op, &ctx, &mut child, rng)
                && child.differs(&base)
                && child.is_valid(vocab)
                && keep.is_none_or(|g| child.matches(vocab, g))
            {
                return (child.rule(vocab, name, strength), op);
            }
        }
    }
    (random_rule(vocab, name, strength, rng), Operator::Random)
}

/// The index of an entry of `weighted`, with probability proportional to its weight.
fn pick_weighted<R: Rng + ?Sized>(weighted: &[(Operator, f64)], rng: &mut R) -> usize {
    let total: f64 = weighted.iter().map(|(_, w)| w).sum();
    let mut r = rng.random::<f64>() * total;
    for (i, (_, w)) in weighted.iter().enumerate() {
        if r < *w {
            return i;
        }
        r -= w;
    }
    weighted.len() - 1
}

/// What every operator reads.
struct Ctx<'a, 's> {
    vocab: &'a Vocabulary,
    guide: Option<&'a StateSample<'s>>,
    /// Whether the parent matches the guide (so the child must too).
    keep: bool,
}

/// Where a test lives: among the own tests or in group `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    Own,
    Group(usize),
}

/// A test: its place and its index in that conjunction.
#[derive(Clone, Copy, Debug)]
struct Site {
    place: Place,
    test: usize,
}

impl Ctx<'_, '_> {
    fn features(&self, place: Place) -> &[Feature] {
        match place {
            Place::Own => &self.vocab.sensors,
            Place::Group(_) => &self.vocab.tracks,
        }
    }

    /// A guide track that passes every test of `g` except that of `feature`, at random.
    fn track_passing<R: Rng + ?Sized>(
        &self,
        g: &Group,
        except: Option<usize>,
        rng: &mut R,
    ) -> Option<&[f64]> {
        let guide = self.guide?;
        let fits: Vec<&[f64]> = tracks(self.vocab, guide)
            .filter(|t| {
                g.conj
                    .tests
                    .iter()
                    .all(|x| Some(x.feature) == except || x.set.contains(t[x.feature]))
            })
            .collect();
        (!fits.is_empty()).then(|| fits[rng.random_range(0..fits.len())])
    }

    /// The guide's value for `feature` at `place`, from a track passing the
    /// rest of the group (and the whole group unless `except`), if any. A
    /// `NOT EXIST` group has no such value.
    fn guide_value<R: Rng + ?Sized>(
        &self,
        draft: &Draft,
        place: Place,
        feature: usize,
        except: bool,
        rng: &mut R,
    ) -> Option<f64> {
        match place {
            Place::Own => self.guide.map(|g| g.sensors[feature]),
            Place::Group(i) => {
                let g = &draft.condition.groups[i];
                if g.negated {
                    return None;
                }
                self.track_passing(g, except.then_some(feature), rng)
                    .map(|t| t[feature])
            }
        }
    }
}

fn conj(draft: &Draft, place: Place) -> &Conj {
    match place {
        Place::Own => &draft.condition.own,
        Place::Group(i) => &draft.condition.groups[i].conj,
    }
}

fn conj_mut(draft: &mut Draft, place: Place) -> &mut Conj {
    match place {
        Place::Own => &mut draft.condition.own,
        Place::Group(i) => &mut draft.condition.groups[i].conj,
    }
}

/// Every place: the own tests, then each group.
fn places(draft: &Draft) -> impl Iterator<Item = Place> {
    std::iter::once(Place::Own).chain((0..draft.condition.groups.len()).map(Place::Group))
}

/// Every test of the draft.
fn sites(draft: &Draft) -> Vec<Site> {
    places(draft)
        .flat_map(|place| (0..conj(draft, place).tests.len()).map(move |test| Site { place, test }))
        .collect()
}

fn choose<T: Copy, R: Rng + ?Sized>(items: &[T], rng: &mut R) -> Option<T> {
    (!items.is_empty()).then(|| items[rng.random_range(0..items.len())])
}

/// Applies `op` to `draft`; false if it found nothing to change.
fn apply<R: Rng + ?Sized>(op: Operator, ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> bool {
    let done = match op {
        Operator::WidenInterval => widen_interval(ctx, draft, rng),
        Operator::NarrowInterval => narrow_interval(ctx, draft, rng),
        Operator::AddPredicate => add_predicate(ctx, draft, rng),
        Operator::DropPredicate => drop_predicate(draft, rng),
        Operator::AddExist => add_exist(ctx, draft, rng),
        Operator::DropExist => drop_exist(draft, rng),
        Operator::ChangeAction => change_action(ctx, draft, rng),
        Operator::MutateParams => mutate_params(ctx, draft, rng),
        Operator::Apriori | Operator::Random | Operator::Cover | Operator::Require => None,
    };
    done.is_some()
}

/// Widens one test's interval (or enum set). Given a guide the parent
/// misses, a test the guide fails is widened until it passes.
fn widen_interval<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    let all = sites(draft);
    let toward = |s: &Site, rng: &mut R| {
        let t = &conj(draft, s.place).tests[s.test];
        ctx.guide_value(draft, s.place, t.feature, true, rng)
            .filter(|v| !t.set.contains(*v))
    };
    let failing: Vec<(Site, f64)> = if ctx.guide.is_some() && !ctx.keep {
        all.iter()
            .filter_map(|s| toward(s, rng).map(|v| (*s, v)))
            .collect()
    } else {
        Vec::new()
    };
    let (site, v) = match choose(&failing, rng) {
        Some((s, v)) => (s, Some(v)),
        None => (choose(&all, rng)?, None),
    };
    let t = &conj(draft, site.place).tests[site.test];
    let set = widen(&ctx.features(site.place)[t.feature].ty, &t.set, v, rng)?;
    conj_mut(draft, site.place).tests[site.test].set = set;
    Some(())
}

/// Narrows one test's interval (or enum set), keeping the guide admitted.
fn narrow_interval<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    let site = choose(&sites(draft), rng)?;
    let t = &conj(draft, site.place).tests[site.test];
    let keep = ctx.guide_value(draft, site.place, t.feature, false, rng);
    let set = narrow(&ctx.features(site.place)[t.feature].ty, &t.set, keep, rng)?;
    conj_mut(draft, site.place).tests[site.test].set = set;
    Some(())
}

/// Adds a test of an untested feature to the own tests or a group: one the
/// guide (or a guide track passing the group) passes, if there is a guide.
fn add_predicate<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    let open: Vec<Place> = places(draft)
        .filter(|&p| {
            let c = conj(draft, p);
            c.tests.len() < MAX_TESTS
                && ctx
                    .features(p)
                    .iter()
                    .enumerate()
                    .any(|(f, x)| testable(&x.ty) && c.test(f).is_none())
        })
        .collect();
    let place = choose(&open, rng)?;
    let features = ctx.features(place);
    let c = conj(draft, place);
    let free: Vec<usize> = (0..features.len())
        .filter(|&f| testable(&features[f].ty) && c.test(f).is_none())
        .collect();
    let f = choose(&free, rng)?;
    let ty = &features[f].ty;
    let set = match ctx.guide_value(draft, place, f, false, rng) {
        Some(v) => set_admitting(ty, v, rng)?,
        None => random_set(ty, rng)?,
    };
    conj_mut(draft, place).add(srm_compiler::cond::Test {
        feature: f,
        set,
        span: 0..0,
    });
    Some(())
}

/// Removes one test (never a group's last one).
fn drop_predicate<R: Rng + ?Sized>(draft: &mut Draft, rng: &mut R) -> Option<()> {
    let droppable: Vec<Site> = sites(draft)
        .into_iter()
        .filter(|s| s.place == Place::Own || conj(draft, s.place).tests.len() >= 2)
        .collect();
    let site = choose(&droppable, rng)?;
    conj_mut(draft, site.place).tests.remove(site.test);
    Some(())
}

/// Adds a group: an `EXIST` drawn from one of the guide's tracks (its
/// identity, range, bearing, ...), or a `NOT EXIST` that none of them
/// passes; random without a guide.
fn add_exist<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    if draft.condition.groups.len() >= MAX_GROUPS
        || !ctx.vocab.tracks.iter().any(|f| testable(&f.ty))
    {
        return None;
    }
    let features = &ctx.vocab.tracks;
    let rows: Vec<&[f64]> = ctx
        .guide
        .map(|g| tracks(ctx.vocab, g).collect())
        .unwrap_or_default();
    let new = match ctx.guide {
        Some(_) if !rows.is_empty() && !rng.random_bool(NOT_EXIST_RATE) => {
            let track = choose(&rows, rng)?;
            group(
                false,
                conj_admitting(features, track, &Conj::default(), test_count(rng), rng),
            )
        }
        Some(_) => {
            let body = random_conj(features, &Conj::default(), test_count(rng), rng);
            if rows.iter().any(|t| body.matches(t)) {
                return None;
            }
            group(true, body)
        }
        None => group(
            rng.random_bool(NOT_EXIST_RATE),
            random_conj(features, &Conj::default(), test_count(rng), rng),
        ),
    };
    // A group an existing one already implies says nothing new.
    let redundant = draft.condition.groups.iter().any(|g| {
        g.negated == new.negated
            && if new.negated {
                new.conj.implies(&g.conj)
            } else {
                g.conj.implies(&new.conj)
            }
    });
    if new.conj.tests.is_empty() || redundant {
        return None;
    }
    draft.condition.groups.push(new);
    Some(())
}

/// Removes one group (validation keeps the one the action `NEEDS`).
fn drop_exist<R: Rng + ?Sized>(draft: &mut Draft, rng: &mut R) -> Option<()> {
    let n = draft.condition.groups.len();
    (n > 0).then_some(())?;
    draft.condition.groups.remove(rng.random_range(0..n));
    Some(())
}

/// Another action. A parameter it shares (by name and valid value) with the
/// old action keeps its value, the others are drawn; if the new action
/// `NEEDS` a group the condition lacks, one is added, from a guide track
/// that meets the `NEEDS` if there is one.
fn change_action<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    let actions = &ctx.vocab.actions;
    let others: Vec<usize> = (0..actions.len()).filter(|&a| a != draft.action).collect();
    let action = choose(&others, rng)?;
    let (old, new) = (&actions[draft.action], &actions[action]);
    draft.params = new
        .params
        .iter()
        .map(|p| {
            let kept = old
                .params
                .iter()
                .position(|q| q.name == p.name)
                .map(|i| draft.params[i]);
            kept.filter(|&v| param_admits(&p.ty, v))
                .unwrap_or_else(|| random_param(&p.ty, rng))
        })
        .collect();
    draft.action = action;
    if let Some(needs) = &new.needs
        && !draft.needs_met(ctx.vocab)
    {
        let fits: Vec<&[f64]> = ctx
            .guide
            .map(|g| tracks(ctx.vocab, g).filter(|t| needs.matches(t)).collect())
            .unwrap_or_default();
        let source = choose(&fits, rng);
        draft
            .condition
            .groups
            .push(needs_group(ctx.vocab, needs, source, rng));
    }
    Some(())
}

/// Moves one parameter (sometimes more) to a nearby value within its range.
fn mutate_params<R: Rng + ?Sized>(ctx: &Ctx, draft: &mut Draft, rng: &mut R) -> Option<()> {
    let params = &ctx.vocab.actions[draft.action].params;
    let movable: Vec<usize> = (0..params.len())
        .filter(|&i| testable(&params[i].ty))
        .collect();
    let first = choose(&movable, rng)?;
    for i in movable {
        if i == first || rng.random_bool(0.3) {
            draft.params[i] = perturb_param(&params[i].ty, draft.params[i], rng)?;
        }
    }
    Some(())
}
