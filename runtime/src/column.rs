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

use serde::{Deserialize, Serialize};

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
}

impl Kind {
    /// The number of cells.
    pub fn n_cells(&self) -> usize {
        match self {
            Kind::Points(p) => 2 * p.len() + 2,
            Kind::Values(n) => *n as usize + 1,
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
        };
        c.index(width);
        c
    }

    /// Builds the derived fields for cells `width` words wide.
    pub fn index(&mut self, width: usize) {
        self.width = width;
        if let Kind::Points(p) = &self.kind {
            self.buckets = Buckets::new(p);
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
        match &self.kind {
            Kind::Values(n) => {
                let n = *n as usize;
                // `as` saturates and maps NaN to 0; the comparison sends
                // fractions, negatives, NaN and huge values to the last cell.
                let i = v as usize;
                if i < n && i as f64 == v { i } else { n }
            }
            Kind::Points(points) => {
                if v.is_nan() {
                    return 2 * points.len() + 1;
                }
                let i = self.buckets.below(v);
                2 * i + usize::from(self.buckets.padded[i] == v)
            }
        }
    }

    /// The bit set of the cell holding value `v`.
    #[inline]
    pub fn bits_for(&self, v: f64) -> &[u64] {
        self.cell_bits(self.locate(v))
    }
}

/// Finds a number's place among sorted end points in constant time, without
/// a data-dependent branch: the finite span of the points is cut into equal
/// buckets, and `starts[b]` counts the points whose bucket is below `b`.
/// The bucket function is monotone, so every point before `starts[b]` is
/// below any value in bucket `b` and every point of a later bucket above it;
/// the value is compared with the `WINDOW` points from `starts[b]` on (the
/// point list is padded with NaN, which compares false). The buckets are
/// made fine enough that none holds more than `WINDOW` points; when points
/// cluster too tightly for that, a binary search in the bucket takes over.
#[derive(Clone, Debug, Default)]
pub(crate) struct Buckets {
    base: f64,
    scale: f64,
    last: usize,
    starts: Vec<u32>,
    /// The points, then `WINDOW` NaNs.
    padded: Vec<f64>,
    /// Whether every bucket holds at most `WINDOW` points.
    narrow: bool,
}

/// Buckets are derived from the points, which the columns compare.
impl PartialEq for Buckets {
    fn eq(&self, _: &Buckets) -> bool {
        true
    }
}

const WINDOW: usize = 4;
/// The most buckets a column gets.
const MAX_BUCKETS: usize = 1 << 14;

impl Buckets {
    fn new(points: &[f64]) -> Buckets {
        let mut finite = points.iter().copied().filter(|p| p.is_finite());
        let span = match (finite.next(), finite.next_back()) {
            (Some(lo), hi) => (lo, hi.unwrap_or(lo)),
            _ => (0.0, 0.0),
        };
        let mut padded = points.to_vec();
        padded.extend([f64::NAN; WINDOW]);
        let mut n = (2 * points.len()).next_power_of_two();
        loop {
            let b = Buckets::with(span, n, points, padded.clone());
            if b.narrow || n >= MAX_BUCKETS {
                return b;
            }
            n *= 2;
        }
    }

    fn with((lo, hi): (f64, f64), n: usize, points: &[f64], padded: Vec<f64>) -> Buckets {
        // A zero or overflowing span gives an infinite or zero scale: the
        // bucket function stays monotone, only coarser.
        let scale = if hi > lo { n as f64 / (hi - lo) } else { 0.0 };
        let mut b = Buckets {
            base: lo,
            scale,
            last: n - 1,
            starts: vec![0; n + 1],
            padded,
            narrow: true,
        };
        for &p in points {
            let i = b.bucket(p) + 1;
            b.starts[i] += 1;
        }
        for i in 1..=n {
            b.narrow &= b.starts[i] as usize <= WINDOW;
            b.starts[i] += b.starts[i - 1];
        }
        b
    }

    /// The bucket of a non-NaN value: monotone non-decreasing in `v`.
    #[inline(always)]
    fn bucket(&self, v: f64) -> usize {
        // `as` saturates (negative to 0, +inf to usize::MAX) and sends the
        // NaN of `0 * inf` to 0, which keeps the function monotone.
        (((v - self.base) * self.scale) as usize).min(self.last)
    }

    /// The number of points below the non-NaN value `v`.
    #[inline(always)]
    fn below(&self, v: f64) -> usize {
        let b = self.bucket(v);
        let start = self.starts[b] as usize;
        if self.narrow {
            let w = &self.padded[start..start + WINDOW];
            start + w.iter().map(|&p| usize::from(p < v)).sum::<usize>()
        } else {
            let end = self.starts[b + 1] as usize;
            start + self.padded[start..end].partition_point(|&p| p < v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        check(&[-1e308, 1e308], &probes);
        check(&[0.0, 1e-310, 5e-310], &probes);
        check(&[3.0], &probes);
        check(&[], &probes);
        let dense: Vec<f64> = (0..100)
            .map(|i| 1.0 + f64::from(i) * 1e-12)
            .chain([50.0])
            .collect();
        check(&dense, &[1.0 + 3.5e-12, 1.0 + 99e-12, 25.0, 50.0]);
    }

    #[test]
    fn enum_values_outside_the_type_are_invalid() {
        let c = Column::new(0, Kind::Values(4), 1);
        assert_eq!(c.locate(0.0), 0);
        assert_eq!(c.locate(-0.0), 0);
        assert_eq!(c.locate(3.0), 3);
        for v in [4.0, 1.5, -1.0, f64::NAN, f64::INFINITY, 1e30] {
            assert_eq!(c.locate(v), 4, "{v}");
        }
    }
}
