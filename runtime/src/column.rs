//! One column of the decision table: the cells one feature's value can fall
//! in, and for each cell the bit set of the rules (or track groups) that a
//! value in that cell satisfies.
//!
//! A number column keeps the sorted distinct end points `p0 < p1 < ... <
//! pk-1` of every test of its feature; its cells are, in order, the values
//! below `p0`, the point `p0`, the open interval `(p0, p1)`, the point `p1`,
//! ..., the values above `pk-1`, and last a cell for NaN. Open and closed
//! ends are therefore exact: `Range < 2.5` and `Range <= 2.5` differ in cell
//! `{2.5}` only. A bool or enum column has a cell per value and a last cell
//! for anything that is not a value index. An untested feature has no
//! column; a rule (or group) that does not test a column's feature has its
//! bit set in every cell, the last one included.

use alloc::{vec, vec::Vec};
use core::hint::select_unpredictable;

use serde::{Deserialize, Serialize};

use crate::build::Set;

/// What the cells of a column are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) enum Kind {
    /// A number: the sorted distinct end points (no NaN; may hold infinities).
    Points(Vec<f64>),
    /// A bool or enum with this many values.
    Values(u32),
}

/// One cell of a column, for building and printing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Cell {
    /// The values below the first end point.
    Below,
    /// One end point.
    Point(f64),
    /// The open interval between two consecutive end points.
    Between(f64, f64),
    /// The values above the last end point.
    Above,
    /// One bool or enum value index.
    Value(usize),
    /// NaN, or a number that is no value index: no test admits it.
    Invalid,
}

/// A column of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Column {
    /// The sensor id (own columns) or track attribute id (track columns).
    pub feature: u32,
    pub kind: Kind,
    /// `n_cells` bit sets of equal width, cell after cell.
    pub cells: Vec<u64>,
    /// Words per cell; derived when the program is validated.
    #[serde(skip)]
    pub width: usize,
    /// The index that finds a number's cell; derived when validated.
    #[serde(skip)]
    pub buckets: Buckets,
    /// The number of values of a bool or enum column (0 for numbers);
    /// derived when validated.
    #[serde(skip)]
    pub values: usize,
}

impl Kind {
    /// The number of cells.
    pub fn n_cells(&self) -> usize {
        match self {
            Kind::Points(p) => 2 * p.len() + 2,
            Kind::Values(n) => *n as usize + 1,
        }
    }

    /// The values of cells `first..=last` of a number column, as one range.
    fn run(&self, first: usize, last: usize) -> Set {
        let (lo, lo_closed) = match self.cell(first) {
            Cell::Point(p) => (p, true),
            Cell::Between(a, _) => (a, false),
            _ => (f64::NEG_INFINITY, true),
        };
        let (hi, hi_closed) = match self.cell(last) {
            Cell::Point(p) => (p, true),
            Cell::Between(_, b) => (b, false),
            _ => (f64::INFINITY, true),
        };
        Set::Range {
            lo,
            lo_closed,
            hi,
            hi_closed,
        }
    }

    /// Cell `i`, for `i < n_cells()`.
    pub fn cell(&self, i: usize) -> Cell {
        match self {
            Kind::Points(p) => {
                let k = p.len();
                match i {
                    _ if i == 2 * k + 1 => Cell::Invalid,
                    _ if i == 2 * k => Cell::Above,
                    0 => Cell::Below,
                    _ if i % 2 == 1 => Cell::Point(p[i / 2]),
                    _ => Cell::Between(p[i / 2 - 1], p[i / 2]),
                }
            }
            Kind::Values(n) if i == *n as usize => Cell::Invalid,
            Kind::Values(_) => Cell::Value(i),
        }
    }
}

/// What one owner of a column (a rule, or a track group) admits, read back
/// from the cells whose bit it sets.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Admitted {
    /// Every cell: the owner does not test the feature.
    All,
    /// A bool or enum: bit `i` admits value index `i` (the cell of
    /// non-values aside).
    Members(u64),
    /// A number: the maximal runs of admitted cells, ascending, each as a
    /// [`Set::Range`] (the cell below the first point reaches down to -∞,
    /// the one above the last up to +∞, both included); NaN's cell aside.
    Ranges(Vec<Set>),
}

impl Column {
    /// A column with empty cells of `width` words each, ready to be indexed.
    pub fn new(feature: u32, kind: Kind, width: usize) -> Column {
        let cells = vec![0; kind.n_cells() * width];
        let mut c = Column {
            feature,
            kind,
            cells,
            width,
            buckets: Buckets::default(),
            values: 0,
        };
        c.index(width);
        c
    }

    /// Builds the derived fields for cells `width` words wide.
    pub fn index(&mut self, width: usize) {
        self.width = width;
        match &self.kind {
            Kind::Points(p) => self.buckets = Buckets::new(p),
            Kind::Values(n) => self.values = *n as usize,
        }
    }

    /// The bit set of cell `i`.
    pub fn cell_bits(&self, i: usize) -> &[u64] {
        &self.cells[i * self.width..(i + 1) * self.width]
    }

    /// The bit set of cell `i`, to fill it.
    pub fn cell_bits_mut(&mut self, i: usize) -> &mut [u64] {
        &mut self.cells[i * self.width..(i + 1) * self.width]
    }

    /// What owner `bit` admits ([`Admitted`]).
    pub fn admitted(&self, bit: usize) -> Admitted {
        let admits = |i: usize| crate::bitset::contains(self.cell_bits(i), bit);
        let n = self.kind.n_cells();
        if (0..n).all(admits) {
            return Admitted::All;
        }
        // The last cell is NaN's (or the non-values').
        let values = 0..n - 1;
        match &self.kind {
            Kind::Values(_) => Admitted::Members(
                values
                    .filter(|&i| admits(i))
                    .fold(0, |m, i| m | 1u64.checked_shl(i as u32).unwrap_or(0)),
            ),
            Kind::Points(_) => {
                let mut runs = Vec::new();
                let mut i = 0;
                while i < n - 1 {
                    if !admits(i) {
                        i += 1;
                        continue;
                    }
                    let first = i;
                    while i + 1 < n - 1 && admits(i + 1) {
                        i += 1;
                    }
                    runs.push(self.kind.run(first, i));
                    i += 1;
                }
                Admitted::Ranges(runs)
            }
        }
    }

    /// The bits that some cell lacks: the owners (rules or groups) whose
    /// test of this feature can fail. `width` words.
    pub fn tested(&self, width: usize) -> Vec<u64> {
        let mut all = vec![u64::MAX; width];
        for cell in self.cells.chunks_exact(width.max(1)) {
            crate::bitset::and_assign(&mut all, cell);
        }
        all.iter().map(|w| !w).collect()
    }

    /// The index of the cell holding value `v`.
    #[inline(always)]
    pub fn locate(&self, v: f64) -> usize {
        match self.kind {
            Kind::Values(_) => self.locate_value(v),
            Kind::Points(_) => self.locate_number(v),
        }
    }

    /// [`Column::locate`] in a bool or enum column.
    #[inline(always)]
    pub fn locate_value(&self, v: f64) -> usize {
        // Rounds `v` into the low bits (see `ROUND`); the exact
        // comparison sends fractions, negatives, NaN and huge values to
        // the last cell.
        let i = (v + ROUND).to_bits() as u32;
        let valid = (i as usize) < self.values && f64::from(i) == v;
        select_unpredictable(valid, i as usize, self.values)
    }

    /// [`Column::locate`] in a number column.
    #[inline(always)]
    pub fn locate_number(&self, v: f64) -> usize {
        self.buckets.finder().locate(v)
    }

    /// The bit set of the cell holding value `v`.
    #[inline]
    pub fn bits_for(&self, v: f64) -> &[u64] {
        self.cell_bits(self.locate(v))
    }
}

/// Finds a number's cell among sorted end points `p0 < ... < pk-1` in
/// constant time, without a data-dependent branch. A monotone function cuts
/// the line into buckets, fine enough that no bucket holds two points: the
/// value plus a power of two `P` at least twice the points' magnitude (so
/// that the points land in one or two binades, where the float's bits grow
/// linearly with it), read as an integer and shifted right; -∞ falls alone in
/// the first bucket, the lowest finite point in the next, and the function is
/// clamped at the last point's bucket. `starts[b]` counts the points of the
/// buckets below `b`, so for a value `v` of bucket `b` and `j = starts[b]`,
/// every point before `pj` is below `v`, every point after it above, and the
/// cell is `2j + [v >= pj] + [v > pj]` (after the last point the list holds
/// +∞, which no finite value reaches); NaN is selected apart. When points
/// cluster too tightly for that within `MAX_BUCKETS` (closer than the
/// float resolution at `P`), or there are none, a binary search in the
/// bucket takes over.
#[derive(Clone, Debug, Default)]
pub(crate) struct Buckets {
    /// `P`, added to values.
    lift: f64,
    shift: u32,
    /// What the shifted bits of the lowest finite point exceed by 1.
    base: i64,
    /// The last bucket.
    last: i64,
    /// One entry per bucket, and one more.
    starts: Vec<u32>,
    /// The points, then +∞.
    padded: Vec<f64>,
    /// Whether no bucket holds two points.
    narrow: bool,
    /// The least and greatest sums `v + lift` of bucket 0 and of the last
    /// bucket, when they are positive floats: a narrow look-up then clamps
    /// the sum between them (two instructions) rather than the bucket.
    sums: Option<(f64, f64)>,
}

/// Buckets are derived from the points, which the columns compare.
impl PartialEq for Buckets {
    fn eq(&self, _: &Buckets) -> bool {
        true
    }
}

/// The most buckets a column gets.
const MAX_BUCKETS: usize = 1 << 14;
/// Adding 2^52 to a float in `[0, 2^31]` rounds it to an integer held in the
/// low bits of the sum: a float-to-integer conversion without the range
/// fix-ups of `as`.
const ROUND: f64 = 4_503_599_627_370_496.0;

/// The least power of two at least `x`, for a positive normal `x`.
fn power_of_two_above(x: f64) -> f64 {
    const MANTISSA: u64 = (1 << 52) - 1;
    f64::from_bits((x.to_bits() + MANTISSA) & !MANTISSA)
}

impl Buckets {
    fn new(points: &[f64]) -> Buckets {
        let mut finite = points.iter().copied().filter(|p| p.is_finite());
        let (lo, hi) = match (finite.next(), finite.next_back()) {
            (Some(lo), hi) => (lo, hi.unwrap_or(lo)),
            _ => (0.0, 0.0),
        };
        let magnitude = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
        if magnitude > f64::MAX / 4.0 {
            // No room above the points: buckets by sign only (adding 0
            // turns -0 into +0), searched.
            return Buckets::with(0.0, 63, points);
        }
        let lift = power_of_two_above(2.0 * magnitude);
        // About 2 buckets per point over the finite span, then finer until
        // no bucket holds two points.
        let span = (hi + lift).to_bits() - (lo + lift).to_bits();
        let wanted = (2 * points.len()).next_power_of_two() as u64;
        let mut shift = (span / wanted).max(1).ilog2().max(1);
        let mut best = Buckets::with(lift, shift, points);
        while !best.narrow && shift > 1 {
            shift -= 1;
            let finer = Buckets::with(lift, shift, points);
            if finer.starts.len() > MAX_BUCKETS {
                break;
            }
            best = finer;
        }
        best
    }

    /// Buckets for `((v + lift).to_bits() >> shift) - base`, clamped.
    fn with(lift: f64, shift: u32, points: &[f64]) -> Buckets {
        let lo = points
            .iter()
            .copied()
            .find(|p| p.is_finite())
            .unwrap_or(0.0);
        let mut b = Buckets {
            lift,
            shift,
            base: ((lo + lift).to_bits() as i64 >> shift) - 1,
            last: i64::MAX,
            starts: Vec::new(),
            padded: points.iter().copied().chain([f64::INFINITY]).collect(),
            narrow: false,
            sums: None,
        };
        // The last bucket is the last point's; +∞ goes one beyond the
        // finite points.
        let last = match points {
            [] => 0,
            [.., p] if *p < f64::INFINITY => b.bucket(*p),
            [rest @ .., _] => rest.last().map_or(1, |&p| b.bucket(p) + 1),
        };
        b.last = last as i64;
        b.starts = vec![0; last + 2];
        for &p in points {
            let i = b.bucket(p) + 1;
            b.starts[i] += 1;
        }
        b.narrow = !points.is_empty();
        for i in 1..b.starts.len() {
            b.narrow &= b.starts[i] <= 1;
            b.starts[i] += b.starts[i - 1];
        }
        b.sums = b.sum_bounds();
        b
    }

    /// The least sum of bucket 0 and the greatest of the last bucket (at
    /// most +∞), if bucket 0 holds positive sums: between them, a sum's
    /// bucket needs no clamp, and below or above them its clamped bucket is
    /// theirs.
    fn sum_bounds(&self) -> Option<(f64, f64)> {
        let base = u64::try_from(self.base).ok()?;
        let end = (u128::from(base) + self.last as u128 + 1) << self.shift;
        let greatest = (end - 1).min(u128::from(f64::INFINITY.to_bits()));
        Some((
            f64::from_bits(base << self.shift),
            f64::from_bits(greatest as u64),
        ))
    }

    /// The look-up, its fields copied out.
    #[inline(always)]
    pub fn finder(&self) -> Finder<'_> {
        Finder {
            lift: self.lift,
            shift: self.shift,
            base: self.base,
            last: self.last,
            k: self.padded.len() - 1,
            starts: &self.starts,
            padded: &self.padded,
            narrow: self.narrow,
            sums: self.sums,
        }
    }

    /// The bucket of `v` (see [`Finder::bucket`]).
    fn bucket(&self, v: f64) -> usize {
        self.finder().bucket(v)
    }
}

/// A number column's look-up as plain values: what the engine keeps in
/// registers while it looks up many values in the same column.
#[derive(Clone, Copy)]
pub(crate) struct Finder<'a> {
    lift: f64,
    shift: u32,
    base: i64,
    last: i64,
    /// The number of points.
    k: usize,
    starts: &'a [u32],
    padded: &'a [f64],
    narrow: bool,
    sums: Option<(f64, f64)>,
}

impl Finder<'_> {
    /// The bucket of `v`: monotone non-decreasing on numbers, -∞ in bucket
    /// 0, the lowest finite point in 1 (NaN anywhere).
    #[inline(always)]
    fn bucket(&self, v: f64) -> usize {
        // The bits of a float read as an integer grow with it when it is
        // positive; a negative one (or -0) has the sign bit set and reads
        // as negative, below every positive one, and is clamped to 0.
        let x = ((v + self.lift).to_bits() as i64 >> self.shift) - self.base;
        // `x.clamp(0, last)` by arithmetic: LLVM makes a select here a
        // branch, even an unpredictable one, which these data mispredict.
        let x = x & !(x >> 63);
        let over = x - self.last;
        (self.last + (over & (over >> 63))) as usize
    }

    /// The cell of `v` (see [`Buckets`]).
    #[inline(always)]
    pub fn locate(&self, v: f64) -> usize {
        match (self.narrow, self.sums) {
            (true, Some(sums)) => self.locate_clamped(v, sums),
            (true, None) => self.locate_narrow(v),
            (false, _) => self.locate_searched(v),
        }
    }

    /// The bounds of the sums for [`Finder::locate_clamped`], when no bucket
    /// holds two points and bucket 0 holds positive sums.
    #[inline(always)]
    pub fn clamped(&self) -> Option<(f64, f64)> {
        self.sums.filter(|_| self.narrow)
    }

    /// [`Finder::locate`] with the bounds of [`Finder::clamped`]: the same
    /// cell, the sum clamped as a float (`maxsd`, `minsd`) instead of the
    /// bucket as an integer.
    #[inline(always)]
    pub fn locate_clamped(&self, v: f64, (least, greatest): (f64, f64)) -> usize {
        let sum = v + self.lift;
        // NaN compares false and takes `least`; its cell is selected apart.
        let sum = if sum > least { sum } else { least };
        let sum = if sum < greatest { sum } else { greatest };
        let bucket = (sum.to_bits() >> self.shift) as i64 - self.base;
        self.narrow_cell(v, bucket as usize)
    }

    /// [`Finder::locate`] when no bucket holds two points: no search.
    #[inline(always)]
    fn locate_narrow(&self, v: f64) -> usize {
        self.narrow_cell(v, self.bucket(v))
    }

    /// The cell of `v` in `bucket`, its bucket, when no bucket holds two
    /// points.
    #[inline(always)]
    fn narrow_cell(&self, v: f64, bucket: usize) -> usize {
        let j = self.starts[bucket] as usize;
        let p = self.padded[j];
        let cell = 2 * j + usize::from(v >= p) + usize::from(v > p);
        select_unpredictable(v.is_nan(), 2 * self.k + 1, cell)
    }

    /// [`Finder::locate`] by a binary search in the bucket.
    #[inline(always)]
    fn locate_searched(&self, v: f64) -> usize {
        let b = self.bucket(v);
        let (start, end) = (self.starts[b] as usize, self.starts[b + 1] as usize);
        let i = start + self.padded[start..end].partition_point(|&p| p < v);
        let cell = 2 * i + usize::from(i < self.k && self.padded[i] == v);
        select_unpredictable(v.is_nan(), 2 * self.k + 1, cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The cell of `v` by a plain linear scan of the points.
    fn slow_locate(points: &[f64], v: f64) -> usize {
        if v.is_nan() {
            return 2 * points.len() + 1;
        }
        let i = points.iter().filter(|&&p| p < v).count();
        if points.get(i) == Some(&v) {
            2 * i + 1
        } else {
            2 * i
        }
    }

    fn check(points: &[f64], probes: &[f64]) {
        let c = Column::new(0, Kind::Points(points.to_vec()), 1);
        for &v in probes.iter().chain(points) {
            assert_eq!(
                c.locate(v),
                slow_locate(points, v),
                "points {points:?}, value {v}"
            );
        }
    }

    #[test]
    fn numbers_land_in_their_cell_ends_exactly() {
        let pts = [-15.0, 0.0, 2.5, 15.0];
        let c = Column::new(0, Kind::Points(pts.to_vec()), 1);
        assert_eq!(c.locate(-20.0), 0);
        assert_eq!(c.locate(-15.0), 1);
        assert_eq!(c.locate(-1.0), 2);
        assert_eq!(c.locate(2.5), 5);
        assert_eq!(c.locate(f64::from_bits(2.5f64.to_bits() + 1)), 6);
        assert_eq!(c.locate(99.0), 8);
        assert_eq!(c.locate(f64::NAN), 9);
        check(
            &pts,
            &[f64::NEG_INFINITY, f64::INFINITY, 1e-300, -0.0, 14.999_999],
        );
    }

    #[test]
    fn infinite_clustered_and_degenerate_points_stay_exact() {
        let probes = [
            f64::NEG_INFINITY,
            -1e308,
            -1.0,
            0.0,
            1e-310,
            1.0,
            1e308,
            f64::INFINITY,
        ];
        check(&[f64::NEG_INFINITY, 2.5, f64::INFINITY], &probes);
        check(&[f64::NEG_INFINITY, f64::INFINITY], &probes);
        check(&[f64::NEG_INFINITY], &probes);
        check(&[f64::INFINITY], &probes);
        check(&[-1e308, 1e308], &probes);
        check(&[-1e308, 0.0], &[-0.0, 0.0, -1e308]);
        check(&[0.0, 1e-310, 5e-310], &probes);
        check(&[3.0], &probes);
        check(&[], &probes);
        let dense: Vec<f64> = (0..100)
            .map(|i| 1.0 + f64::from(i) * 1e-12)
            .chain([50.0])
            .collect();
        check(&dense, &[1.0 + 3.5e-12, 1.0 + 99e-12, 25.0, 50.0]);
    }

    /// Sorted distinct points: on a coarse grid, anywhere, clustered, or
    /// with infinite ends.
    fn points() -> impl Strategy<Value = Vec<f64>> {
        let point = prop_oneof![
            (-16..16i32).prop_map(|i| f64::from(i) / 4.0),
            -1e3..1e3f64,
            (0..8u32).prop_map(|i| 1.0 + f64::from(i) * f64::EPSILON),
            any::<f64>().prop_filter("a number", |p| !p.is_nan()),
            Just(f64::NEG_INFINITY),
            Just(f64::INFINITY),
        ];
        prop::collection::vec(point, 0..40).prop_map(|mut ps| {
            ps.sort_by(f64::total_cmp);
            ps.dedup_by(|a, b| a == b);
            ps
        })
    }

    proptest! {
        #[test]
        fn every_value_lands_in_its_cell(points in points(), others in prop::collection::vec(any::<f64>(), 8)) {
            let mut probes = others;
            for &p in &points {
                probes.extend([p, p.next_up(), p.next_down(), p + 0.1, p - 0.1]);
            }
            probes.extend([f64::NAN, f64::NEG_INFINITY, f64::INFINITY, f64::MAX, f64::MIN, 0.0, -0.0]);
            check(&points, &probes);
        }
    }

    #[test]
    fn grid_points_get_the_branch_free_path() {
        let quarters: Vec<f64> = (0..=1440).map(|i| -180.0 + f64::from(i) / 4.0).collect();
        let with_ends: Vec<f64> = [f64::NEG_INFINITY]
            .into_iter()
            .chain(quarters.iter().step_by(37).copied())
            .chain([f64::INFINITY])
            .collect();
        for points in [&quarters[..], &with_ends, &[2.5], &[f64::NEG_INFINITY, 0.0]] {
            let b = Buckets::new(points);
            assert!(b.narrow, "{points:?}");
            // And the sum is clamped as a float: the path the scan takes.
            assert!(b.finder().clamped().is_some(), "{points:?}");
        }
        assert!(!Buckets::new(&[]).narrow);
        assert!(!Buckets::new(&[1.0, 1.0 + f64::EPSILON, 1e9]).narrow);
    }

    #[test]
    fn enum_values_outside_the_type_are_invalid() {
        let c = Column::new(0, Kind::Values(4), 1);
        assert_eq!(c.locate(0.0), 0);
        assert_eq!(c.locate(-0.0), 0);
        assert_eq!(c.locate(3.0), 3);
        let far = [
            2.5,
            f64::MIN_POSITIVE,
            4_294_967_297.0,
            -4_294_967_296.0,
            4_503_599_627_370_497.0,
            9_007_199_254_740_994.0,
            -f64::NAN,
            f64::NEG_INFINITY,
        ];
        for v in [4.0, 1.5, -1.0, f64::NAN, f64::INFINITY, 1e30]
            .into_iter()
            .chain(far)
        {
            assert_eq!(c.locate(v), 4, "{v}");
        }
    }
}
