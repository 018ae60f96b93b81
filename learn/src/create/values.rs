//! Values and tests inside a feature's declared domain, on a grid of round
//! numbers, so that created rules read well: a range bound to 0.1 m, a
//! bearing to 5 degrees, a speed to 0.05 m/s.
//!
//! Every set made here is in the checker's normal form: numeric intervals
//! are clamped to the domain (a missing bound is the domain's end, closed),
//! ints have closed integral bounds, and no test admits the whole domain.

use rand::Rng;
use srm_compiler::cond::ValueSet;
use srm_compiler::unparse::{Bound, Bounds, Domain, all_members};
use srm_compiler::vocab::FeatureType;

/// Roughly how many grid steps a tested feature's domain is cut into.
const TEST_DIVISIONS: f64 = 30.0;
/// Roughly how many grid steps an action parameter's domain is cut into.
const PARAM_DIVISIONS: f64 = 14.0;
/// The most grid steps a bound moves, or a drawn bound lies from a value.
const MAX_STEPS: usize = 4;

/// The round numbers of a domain, ascending, from `first` to `last`.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    pub domain: Domain,
    points: Vec<f64>,
}

impl Grid {
    /// The grid for tests of a feature.
    pub fn for_test(ty: &FeatureType) -> Option<Grid> {
        Domain::of(ty).map(|d| Grid::new(d, TEST_DIVISIONS))
    }

    /// The grid for values of an action parameter.
    pub fn for_param(ty: &FeatureType) -> Option<Grid> {
        Domain::of(ty).map(|d| Grid::new(d, PARAM_DIVISIONS))
    }

    fn new(domain: Domain, divisions: f64) -> Grid {
        let width = (domain.last - domain.first) / divisions;
        if !width.is_normal() {
            // A domain too narrow or too wide for a decimal grid: its ends.
            return Grid {
                domain,
                points: vec![domain.first, domain.last],
            };
        }
        let (mut mantissa, mut exponent) = nice_step(width);
        if domain.integral && exponent < 0 {
            (mantissa, exponent) = (1.0, 0);
        }
        let step = point(1.0, mantissa, exponent);
        let k_first = (domain.first / step - 1e-9).ceil();
        let k_last = (domain.last / step + 1e-9).floor();
        let mut points = vec![domain.first];
        let mut k = k_first;
        while k <= k_last {
            let p = point(k, mantissa, exponent);
            if p > domain.first && p < domain.last {
                points.push(p);
            }
            k += 1.0;
        }
        points.push(domain.last);
        Grid { domain, points }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// The index of the last point.
    pub fn last(&self) -> usize {
        self.points.len() - 1
    }

    /// Point `i`.
    pub fn at(&self, i: usize) -> f64 {
        self.points[i]
    }

    /// The index of the first point `>= v` (`> v` if `strict`).
    pub fn up(&self, v: f64, strict: bool) -> Option<usize> {
        let i = self
            .points
            .partition_point(|&p| if strict { p <= v } else { p < v });
        (i < self.points.len()).then_some(i)
    }

    /// The index of the last point `<= v` (`< v` if `strict`).
    pub fn down(&self, v: f64, strict: bool) -> Option<usize> {
        let i = self
            .points
            .partition_point(|&p| if strict { p < v } else { p <= v });
        i.checked_sub(1)
    }

    /// The index of the point nearest `v`.
    pub fn nearest(&self, v: f64) -> usize {
        let i = self.points.partition_point(|&p| p < v).min(self.last());
        if i > 0 && (v - self.points[i - 1]).abs() <= (self.points[i] - v).abs() {
            i - 1
        } else {
            i
        }
    }
}

/// `k * mantissa * 10^exponent`, as the nearest f64 to that decimal (so that
/// `0.3` is the literal `0.3`, not `0.30000000000000004`).
fn point(k: f64, mantissa: f64, exponent: i32) -> f64 {
    let scaled = k * mantissa;
    if exponent >= 0 {
        scaled * 10f64.powi(exponent)
    } else {
        scaled / 10f64.powi(-exponent)
    }
}

/// The step of 1, 2 or 5 times a power of ten nearest `x` (on a log scale),
/// as `(mantissa, exponent)`.
fn nice_step(x: f64) -> (f64, i32) {
    let exponent = x.log10().floor();
    let m = x / 10f64.powf(exponent);
    let best = [1.0f64, 2.0, 5.0, 10.0]
        .into_iter()
        .min_by(|a, b| (m.ln() - a.ln()).abs().total_cmp(&(m.ln() - b.ln()).abs()))
        .expect("candidates are not empty");
    if best == 10.0 {
        (1.0, exponent as i32 + 1)
    } else {
        (best, exponent as i32)
    }
}

/// The index of a bool or enum value `v`, if it is one of the `n` values.
fn member_index(v: f64, n: usize) -> Option<usize> {
    (v >= 0.0 && v.fract() == 0.0 && v < n as f64).then_some(v as usize)
}

/// Whether a feature can be tested at all without the test always holding.
pub(crate) fn testable(ty: &FeatureType) -> bool {
    match ty.cardinality() {
        Some(n) => n >= 2,
        None => Domain::of(ty).is_some(),
    }
}

/// How many values a random bound lies beyond the one it must admit.
fn slack<R: Rng + ?Sized>(rng: &mut R) -> usize {
    rng.random_range(0..MAX_STEPS)
}

/// A random, non-trivial test of a feature, or `None` if it cannot be tested.
pub(crate) fn random_set<R: Rng + ?Sized>(ty: &FeatureType, rng: &mut R) -> Option<ValueSet> {
    if let Some(n) = ty.cardinality() {
        return (n >= 2).then(|| {
            let first = rng.random_range(0..n);
            let mut mask = 1u64 << first;
            if n >= 3 && rng.random_bool(0.25) {
                mask |= 1u64 << ((first + rng.random_range(1..n)) % n);
            }
            ValueSet::Members(mask)
        });
    }
    let g = Grid::for_test(ty)?;
    let v = g.at(rng.random_range(0..g.len()));
    set_admitting(ty, v, rng)
}

/// A random, non-trivial test of a feature that the value `v` passes, or
/// `None` if there is none (`v` out of the domain, not a value of the enum).
pub(crate) fn set_admitting<R: Rng + ?Sized>(
    ty: &FeatureType,
    v: f64,
    rng: &mut R,
) -> Option<ValueSet> {
    if let Some(n) = ty.cardinality() {
        let i = member_index(v, n)?;
        let mut mask = 1u64 << i;
        if n >= 3 && rng.random_bool(0.25) {
            mask |= 1u64 << ((i + rng.random_range(1..n)) % n);
        }
        return (n >= 2).then_some(ValueSet::Members(mask));
    }
    let g = Grid::for_test(ty)?;
    let d = g.domain;
    if v.is_nan() {
        return None;
    }
    // Lowest index an upper threshold may take, highest a lower one may: a
    // one-sided real test stops one step short of the domain's end, an int
    // test may sit at it (`No_of_tracks > 0`).
    let inner = usize::from(!d.integral);
    let below = g
        .up(v, true)
        .map(|j| (j + slack(rng)).min(g.last() - inner))
        .filter(|&j| j >= 1 && g.at(j) > v)
        .map(|j| Bounds {
            lo: None,
            hi: Some(Bound {
                value: g.at(j),
                closed: false,
            }),
        });
    let above = g
        .down(v, true)
        .map(|j| j.saturating_sub(slack(rng)).max(inner))
        .filter(|&j| j < g.last() && g.at(j) < v)
        .map(|j| Bounds {
            lo: Some(Bound {
                value: g.at(j),
                closed: false,
            }),
            hi: None,
        });
    let between = match (g.down(v, false), g.up(v, false)) {
        (Some(i), Some(j)) => {
            let i = i.saturating_sub(slack(rng));
            let mut j = (j + slack(rng)).min(g.last());
            if !d.integral && i == j {
                j = if j < g.last() { j + 1 } else { j };
            }
            let i = if !d.integral && i == j { i - 1 } else { i };
            ((i, j) != (0, g.last())).then_some(Bounds {
                lo: Some(Bound {
                    value: g.at(i),
                    closed: true,
                }),
                hi: Some(Bound {
                    value: g.at(j),
                    closed: true,
                }),
            })
        }
        _ => None,
    };
    let options: Vec<Bounds> = [below, above, between].into_iter().flatten().collect();
    if options.is_empty() {
        return None;
    }
    options[rng.random_range(0..options.len())].set(ty)
}

/// A strictly wider test than `set` (of a feature of type `ty`) that admits
/// `toward` if given; `None` if there is none that does not always hold.
pub(crate) fn widen<R: Rng + ?Sized>(
    ty: &FeatureType,
    set: &ValueSet,
    toward: Option<f64>,
    rng: &mut R,
) -> Option<ValueSet> {
    let toward = toward.filter(|v| !set.contains(*v));
    match *set {
        ValueSet::Members(mask) => {
            let all = all_members(ty.cardinality()?);
            let added = match toward {
                Some(v) => 1u64 << member_index(v, ty.cardinality()?)?,
                None => random_bit(all & !mask, rng)?,
            };
            (mask | added != all).then_some(ValueSet::Members(mask | added))
        }
        ValueSet::Range(iv) => {
            let g = Grid::for_test(ty)?;
            let mut b = Bounds::of(&iv, &g.domain);
            let (lower, target) = match toward {
                Some(v) if b.lo.is_some_and(|lo| v <= lo.value) => (true, Some(v)),
                Some(v) if b.hi.is_some_and(|hi| v >= hi.value) => (false, Some(v)),
                Some(_) => return None,
                None => match (b.lo, b.hi) {
                    (Some(_), Some(_)) => (rng.random_bool(0.5), None),
                    (lo, _) => (lo.is_some(), None),
                },
            };
            // The moved bound stays strict or not, as it was, unless a strict
            // one would just miss the guide.
            if lower {
                let lo = b.lo?;
                let i = match target {
                    Some(v) => g.down(v, false),
                    None => g.down(lo.value, true).map(|i| i.saturating_sub(slack(rng))),
                };
                b.lo = i.filter(|&i| i > 0).map(|i| Bound {
                    value: g.at(i),
                    closed: lo.closed || target == Some(g.at(i)),
                });
            } else {
                let hi = b.hi?;
                let i = match target {
                    Some(v) => g.up(v, false),
                    None => g.up(hi.value, true).map(|i| (i + slack(rng)).min(g.last())),
                };
                b.hi = i.filter(|&i| i < g.last()).map(|i| Bound {
                    value: g.at(i),
                    closed: hi.closed || target == Some(g.at(i)),
                });
            }
            b.set(ty)
        }
    }
}

/// A strictly narrower, non-empty test than `set` that still admits `keep`
/// if `set` does; `None` if there is none.
pub(crate) fn narrow<R: Rng + ?Sized>(
    ty: &FeatureType,
    set: &ValueSet,
    keep: Option<f64>,
    rng: &mut R,
) -> Option<ValueSet> {
    let keep = keep.filter(|v| set.contains(*v));
    match *set {
        ValueSet::Members(mask) => {
            let kept = keep.map_or(0, |v| 1u64 << v as u32);
            (mask.count_ones() >= 2).then_some(())?;
            let removed = random_bit(mask & !kept, rng)?;
            Some(ValueSet::Members(mask & !removed))
        }
        ValueSet::Range(iv) => {
            let g = Grid::for_test(ty)?;
            let d = g.domain;
            let b = Bounds::of(&iv, &d);
            let raise_lo = || {
                let (j0, closed) = match b.lo {
                    Some(lo) => (g.up(lo.value, true)?, lo.closed),
                    None => (1, true),
                };
                let mut jmax = match b.hi {
                    Some(hi) => g.down(hi.value, !d.integral)?,
                    None => g.last() - usize::from(!d.integral),
                };
                if let Some(v) = keep {
                    jmax = jmax.min(g.down(v, !closed)?);
                }
                (j0 <= jmax).then_some((j0, jmax, closed))
            };
            let lower_hi = || {
                let (j0, closed) = match b.hi {
                    Some(hi) => (g.down(hi.value, true)?, hi.closed),
                    None => (g.last() - 1, true),
                };
                let mut jmin = match b.lo {
                    Some(lo) => g.up(lo.value, !d.integral)?,
                    None => usize::from(!d.integral),
                };
                if let Some(v) = keep {
                    jmin = jmin.max(g.up(v, !closed)?);
                }
                (jmin <= j0).then_some((jmin, j0, closed))
            };
            let (lo_move, hi_move) = (raise_lo(), lower_hi());
            // Move a bound the test has before adding one it lacks.
            let lo_first = match (
                lo_move.is_some() && b.lo.is_some(),
                hi_move.is_some() && b.hi.is_some(),
            ) {
                (true, true) => rng.random_bool(0.5),
                (true, false) => true,
                (false, true) => false,
                (false, false) => lo_move.is_some() && (hi_move.is_none() || rng.random_bool(0.5)),
            };
            let mut out = b;
            if lo_first {
                let (j0, jmax, closed) = lo_move?;
                let j = j0 + rng.random_range(0..=(jmax - j0).min(MAX_STEPS - 1));
                out.lo = Some(Bound {
                    value: g.at(j),
                    closed,
                });
            } else {
                let (jmin, j0, closed) = hi_move?;
                let j = j0 - rng.random_range(0..=(j0 - jmin).min(MAX_STEPS - 1));
                out.hi = Some(Bound {
                    value: g.at(j),
                    closed,
                });
            }
            if let (Some(lo), Some(hi), false) = (out.lo, out.hi, d.integral) {
                // `Bearing > 10 AND Bearing <= 80` reads better as `Bearing = [15, 80]`.
                let inward = |p: f64| {
                    Some(Bound {
                        value: p,
                        closed: true,
                    })
                };
                if !lo.closed && hi.closed {
                    let p = g.up(lo.value, true).map(|i| g.at(i));
                    if let Some(p) = p.filter(|&p| p < hi.value && keep.is_none_or(|v| p <= v)) {
                        out.lo = inward(p);
                    }
                } else if lo.closed && !hi.closed {
                    let p = g.down(hi.value, true).map(|i| g.at(i));
                    if let Some(p) = p.filter(|&p| p > lo.value && keep.is_none_or(|v| p >= v)) {
                        out.hi = inward(p);
                    }
                }
            }
            out.set(ty)
        }
    }
}

/// One of the set bits of `mask`, at random.
fn random_bit<R: Rng + ?Sized>(mask: u64, rng: &mut R) -> Option<u64> {
    let n = mask.count_ones();
    (n > 0).then(|| {
        let pick = rng.random_range(0..n);
        let mut m = mask;
        for _ in 0..pick {
            m &= m - 1;
        }
        m & m.wrapping_neg()
    })
}

/// A random value of an action parameter: a grid point of a number, or the
/// index of a bool or enum value.
pub(crate) fn random_param<R: Rng + ?Sized>(ty: &FeatureType, rng: &mut R) -> f64 {
    if let Some(n) = ty.cardinality() {
        return rng.random_range(0..n.max(1)) as f64;
    }
    match Grid::for_param(ty) {
        Some(g) => g.at(rng.random_range(0..g.len())),
        // A domain of one value (or a malformed one the checker rejects).
        None => ty.range().map_or(0.0, |(lo, _)| lo),
    }
}

/// A random value of an action parameter of type `ty` that `set` admits:
/// a grid point if one is, else an end or the middle of the set; `None`
/// when the parameter can take no such value.
pub(crate) fn random_param_in<R: Rng + ?Sized>(
    ty: &FeatureType,
    set: &ValueSet,
    rng: &mut R,
) -> Option<f64> {
    let mut values: Vec<f64> = match (ty.cardinality(), Grid::for_param(ty)) {
        (Some(n), _) => (0..n).map(|v| v as f64).collect(),
        (None, Some(g)) => (0..g.len()).map(|i| g.at(i)).collect(),
        (None, None) => ty.range().map(|(lo, _)| lo).into_iter().collect(),
    };
    values.retain(|&v| set.contains(v));
    if values.is_empty()
        && let ValueSet::Range(i) = set
    {
        let middle = i.lo + (i.hi - i.lo) / 2.0;
        values = [i.lo, i.hi, middle, middle.round()]
            .into_iter()
            .filter(|&v| set.contains(v) && param_admits(ty, v))
            .collect();
    }
    (!values.is_empty()).then(|| values[rng.random_range(0..values.len())])
}

/// Whether `v` is a value an action parameter of type `ty` may take.
pub(crate) fn param_admits(ty: &FeatureType, v: f64) -> bool {
    match (ty.cardinality(), Domain::of(ty)) {
        (Some(n), _) => member_index(v, n).is_some(),
        (None, Some(d)) => v >= d.first && v <= d.last && (!d.integral || v.fract() == 0.0),
        (None, None) => ty.range().is_some_and(|(lo, _)| v == lo),
    }
}

/// A different value of an action parameter near `value`, or `None` if the
/// parameter can take only one value.
pub(crate) fn perturb_param<R: Rng + ?Sized>(
    ty: &FeatureType,
    value: f64,
    rng: &mut R,
) -> Option<f64> {
    if let Some(n) = ty.cardinality() {
        let others: Vec<usize> = (0..n).filter(|&i| i as f64 != value).collect();
        return (!others.is_empty()).then(|| others[rng.random_range(0..others.len())] as f64);
    }
    let g = Grid::for_param(ty)?;
    let i = g.nearest(value);
    let steps = rng.random_range(1..=MAX_STEPS.min(g.last()));
    let up = match (i + steps <= g.last(), i >= steps) {
        (true, true) => rng.random_bool(0.5),
        (up, _) => up,
    };
    let j = if up {
        (i + steps).min(g.last())
    } else {
        i.saturating_sub(steps)
    };
    let p = g.at(j);
    Some(if p != value {
        p
    } else {
        g.at(if j > 0 { j - 1 } else { 1 })
    })
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use srm_compiler::cond::Interval;

    use super::*;

    const RANGE: FeatureType = FeatureType::Real { lo: 0.0, hi: 4.0 };
    const BEARING: FeatureType = FeatureType::Real {
        lo: -90.0,
        hi: 90.0,
    };
    const SPEED: FeatureType = FeatureType::Real { lo: 0.0, hi: 0.7 };
    const COUNT: FeatureType = FeatureType::Int { lo: 0.0, hi: 32.0 };

    fn identity() -> FeatureType {
        FeatureType::Enum(
            ["Robot", "Target", "Obstacle", "Opening"]
                .map(String::from)
                .to_vec(),
        )
    }

    fn points(g: &Grid) -> Vec<f64> {
        (0..g.len()).map(|i| g.at(i)).collect()
    }

    #[test]
    fn grids_are_round_numbers() {
        let range = Grid::for_test(&RANGE).unwrap();
        assert_eq!(range.len(), 41);
        assert_eq!(&points(&range)[..4], &[0.0, 0.1, 0.2, 0.3]);
        let bearing = Grid::for_test(&BEARING).unwrap();
        assert_eq!(
            points(&bearing),
            (-18..=18).map(|k| k as f64 * 5.0).collect::<Vec<_>>()
        );
        let speed = Grid::for_param(&SPEED).unwrap();
        assert_eq!(&points(&speed)[..3], &[0.0, 0.05, 0.1]);
        assert_eq!(speed.at(speed.last()), 0.7);
        assert_eq!(
            points(&Grid::for_test(&COUNT).unwrap()),
            (0..=32).map(f64::from).collect::<Vec<_>>()
        );
        // A domain whose ends are not round keeps them as the grid's ends.
        let odd = Grid::for_test(&FeatureType::Real { lo: 0.03, hi: 2.97 }).unwrap();
        assert_eq!(
            (
                odd.at(0),
                odd.at(1),
                odd.at(odd.last() - 1),
                odd.at(odd.last())
            ),
            (0.03, 0.1, 2.9, 2.97)
        );
        assert!(Grid::for_test(&FeatureType::Int { lo: 3.0, hi: 3.0 }).is_none());
        for (lo, hi) in [(0.0, 5e-324), (-f64::MAX, f64::MAX)] {
            assert_eq!(
                Grid::for_test(&FeatureType::Real { lo, hi }).unwrap().len(),
                2
            );
        }
        let huge = Grid::for_test(&FeatureType::Int { lo: 0.0, hi: 1e15 }).unwrap();
        assert_eq!((huge.len(), huge.at(1)), (21, 5e13));
    }

    #[test]
    fn grid_lookups() {
        let g = Grid::for_test(&RANGE).unwrap();
        assert_eq!(g.up(1.23, false), Some(13));
        assert_eq!(g.up(1.3, false), Some(13));
        assert_eq!(g.up(1.3, true), Some(14));
        assert_eq!(g.down(1.3, true), Some(12));
        assert_eq!(g.down(-1.0, false), None);
        assert_eq!(g.up(4.5, false), None);
        assert_eq!(g.nearest(1.26), 13);
    }

    /// Runs `each` 2000 times on one random stream.
    fn for_many(mut each: impl FnMut(&mut ChaCha8Rng)) {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..2000 {
            each(&mut rng);
        }
    }

    fn whole(ty: &FeatureType) -> ValueSet {
        match Domain::of(ty) {
            Some(d) => ValueSet::Range(Interval::closed(d.first, d.last)),
            None => ValueSet::Members(all_members(ty.cardinality().unwrap())),
        }
    }

    #[test]
    fn admitting_sets_admit_and_never_always_hold() {
        for_many(|rng| {
            for ty in [RANGE, BEARING, COUNT, FeatureType::Bool, identity()] {
                let v = match Domain::of(&ty) {
                    Some(d) => rng.random_range(d.first..=d.last),
                    None => rng.random_range(0..ty.cardinality().unwrap()) as f64,
                };
                let v = if ty == COUNT { v.round() } else { v };
                let set =
                    set_admitting(&ty, v, rng).expect("a value in the domain can be admitted");
                assert!(set.contains(v), "{set:?} misses {v}");
                assert!(!whole(&ty).is_subset(&set), "{set:?} always holds");
                assert!(!set.is_empty());
            }
        });
        assert_eq!(
            set_admitting(&identity(), 7.0, &mut ChaCha8Rng::seed_from_u64(0)),
            None
        );
        assert_eq!(
            set_admitting(&RANGE, f64::NAN, &mut ChaCha8Rng::seed_from_u64(0)),
            None
        );
    }

    #[test]
    fn widening_and_narrowing_move_the_right_way() {
        for_many(|rng| {
            for ty in [RANGE, BEARING, COUNT, identity()] {
                let set = random_set(&ty, rng).unwrap();
                let v = match Domain::of(&ty) {
                    Some(d) => rng.random_range(d.first..=d.last),
                    None => rng.random_range(0..4) as f64,
                };
                let v = rng
                    .random_bool(0.7)
                    .then_some(if ty == COUNT { v.round() } else { v });
                if let Some(w) = widen(&ty, &set, v, rng) {
                    assert!(
                        set.is_subset(&w) && !w.is_subset(&set),
                        "{set:?} widened to {w:?}"
                    );
                    assert!(!whole(&ty).is_subset(&w), "{w:?} always holds");
                    if let Some(v) = v {
                        // Guided widening admits a guide the test missed.
                        assert!(
                            w.contains(v) || set.contains(v),
                            "{set:?} widened to {w:?} misses {v}"
                        );
                    }
                }
                if let Some(n) = narrow(&ty, &set, v, rng) {
                    assert!(
                        n.is_subset(&set) && !set.is_subset(&n),
                        "{set:?} narrowed to {n:?}"
                    );
                    assert!(!n.is_empty());
                    if let Some(v) = v.filter(|v| set.contains(*v)) {
                        assert!(n.contains(v), "{set:?} narrowed to {n:?} lost {v}");
                    }
                }
            }
        });
    }

    #[test]
    fn guided_widening_reaches_the_guide() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let below_one = ValueSet::Range(Interval {
            lo: 0.0,
            lo_closed: true,
            hi: 1.0,
            hi_closed: false,
        });
        let w = widen(&RANGE, &below_one, Some(2.34), &mut rng).unwrap();
        // `Range < 1` becomes `Range < 2.4`: still strict, and 2.34 passes.
        assert_eq!(
            w,
            ValueSet::Range(Interval {
                lo: 0.0,
                lo_closed: true,
                hi: 2.4,
                hi_closed: false
            })
        );
        // A strict bound that would land on the guide itself is closed.
        let w = widen(&RANGE, &below_one, Some(2.3), &mut rng).unwrap();
        assert_eq!(w, ValueSet::Range(Interval::closed(0.0, 2.3)));
        // Reaching the end of the domain would make the test always hold.
        assert_eq!(widen(&RANGE, &below_one, Some(4.0), &mut rng), None);
        let robot = ValueSet::Members(0b0001);
        assert_eq!(
            widen(&identity(), &robot, Some(1.0), &mut rng),
            Some(ValueSet::Members(0b0011))
        );
    }

    #[test]
    fn parameters_stay_in_range_and_move() {
        for_many(|rng| {
            let v = random_param(&SPEED, rng);
            assert!((0.0..=0.7).contains(&v) && param_admits(&SPEED, v));
            let w = perturb_param(&SPEED, v, rng).unwrap();
            assert!(w != v && param_admits(&SPEED, w));
        });
        assert!(!param_admits(&COUNT, 2.5));
        assert_eq!(
            perturb_param(
                &FeatureType::Int { lo: 1.0, hi: 1.0 },
                1.0,
                &mut ChaCha8Rng::seed_from_u64(0)
            ),
            None
        );
    }
}
