//! A uniform grid of buckets over the floor: which items are near a point.
//!
//! Items are kept in per-bucket linked lists (`head` per bucket, `next` per
//! item), so rebuilding costs O(items) with no allocation, and a query costs
//! what lies in the buckets it covers: it grows with how crowded the
//! neighbourhood is, not with how many items or walls there are.

use crate::geometry::Point;

const NONE: u32 = u32::MAX;

/// Buckets of side `size` over a `width` x `height` area.
#[derive(Clone, Debug)]
pub struct Buckets {
    /// One over the bucket side.
    inv: f64,
    cols: usize,
    rows: usize,
    head: Vec<u32>,
    next: Vec<u32>,
}

impl Buckets {
    /// Room for `items` items over the area, in buckets of side `size`.
    pub fn new(width: f64, height: f64, size: f64, items: usize) -> Self {
        let cols = (width / size).ceil().max(1.0) as usize;
        let rows = (height / size).ceil().max(1.0) as usize;
        Buckets {
            inv: size.recip(),
            cols,
            rows,
            head: vec![NONE; cols * rows],
            next: vec![NONE; items],
        }
    }

    fn bucket(&self, p: Point) -> (usize, usize) {
        // `as usize` saturates negatives (and NaN) to 0 and truncates the
        // rest, which for non-negative values is the floor.
        let i = ((p.x * self.inv) as usize).min(self.cols - 1);
        let j = ((p.y * self.inv) as usize).min(self.rows - 1);
        (i, j)
    }

    /// Empties every bucket.
    pub fn clear(&mut self) {
        self.head.fill(NONE);
    }

    /// Files item `id` (below the capacity given to [`Buckets::new`]) at `p`.
    pub fn insert(&mut self, id: usize, p: Point) {
        let (i, j) = self.bucket(p);
        let b = j * self.cols + i;
        self.next[id] = self.head[b];
        self.head[b] = id as u32;
    }

    /// Calls `f` with every item filed in a bucket that meets the square of
    /// half-side `r` around `p` (a superset of the items within `r`).
    pub fn for_each_near(&self, p: Point, r: f64, mut f: impl FnMut(usize)) {
        let (i0, j0) = self.bucket(Point::new(p.x - r, p.y - r));
        let (i1, j1) = self.bucket(Point::new(p.x + r, p.y + r));
        for j in j0..=j1 {
            for i in i0..=i1 {
                let mut id = self.head[j * self.cols + i];
                while id != NONE {
                    f(id as usize);
                    id = self.next[id as usize];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queries_return_every_item_within_range() {
        let mut b = Buckets::new(10.0, 6.0, 2.0, 4);
        let pts = [
            Point::new(0.5, 0.5),
            Point::new(2.5, 0.5),
            Point::new(9.9, 5.9),
            Point::new(4.1, 4.1),
        ];
        for (k, p) in pts.iter().enumerate() {
            b.insert(k, *p);
        }
        fn near(b: &Buckets, p: Point, r: f64) -> Vec<usize> {
            let mut v = Vec::new();
            b.for_each_near(p, r, |id| v.push(id));
            v.sort();
            v
        }
        assert_eq!(near(&b, Point::new(0.9, 0.9), 1.0), vec![0]);
        assert_eq!(near(&b, Point::new(1.0, 1.0), 2.0), vec![0, 1]);
        assert_eq!(near(&b, Point::new(9.0, 5.0), 1.0), vec![2]);
        assert_eq!(near(&b, Point::new(5.0, 3.0), 20.0), vec![0, 1, 2, 3]);
        b.clear();
        assert_eq!(near(&b, Point::new(5.0, 3.0), 20.0), Vec::<usize>::new());
    }
}
