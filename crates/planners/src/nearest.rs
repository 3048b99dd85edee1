//! Nearest-neighbour and radius queries over the vertices of a search tree,
//! behind one type ([`NearestIndex`]).
//!
//! The trees here hold hundreds to a few thousand points spread over a
//! bounded floor plan, so a uniform bucket grid beats a kd-tree: inserting
//! is O(1), a query visits a few buckets, and nothing depends on points
//! having distinct coordinates (kiddo's kd-tree has panicked on many points
//! sharing one coordinate; see its issues #78 and #475). Ties are broken
//! towards the lowest index, so results are deterministic.

use indoorsim_core::{Point, Real};

/// Bucket grid over a rectangle; points outside it go to the border buckets
/// (queries stay exact, they just get slower).
#[derive(Debug, Clone, Default)]
pub(crate) struct NearestIndex {
    origin: Point,
    inv_cell: Real,
    cell: Real,
    cols: usize,
    rows: usize,
    /// Per bucket, the indices of its points (capacity kept across resets).
    buckets: Vec<Vec<u32>>,
    points: Vec<Point>,
}

/// The most buckets an index allocates, whatever the rectangle.
const MAX_BUCKETS: usize = 1 << 16;

impl NearestIndex {
    /// Empties the index and lays a grid of square buckets of side about
    /// `cell` over `[min, max]`. Keeps allocated memory for reuse.
    pub(crate) fn reset(&mut self, min: Point, max: Point, cell: Real) {
        let (w, h) = ((max.x - min.x).max(1.0), (max.y - min.y).max(1.0));
        let mut cell = if cell.is_finite() && cell > 0.0 { cell } else { w.max(h) };
        while ((w / cell).ceil() * (h / cell).ceil()) as usize > MAX_BUCKETS {
            cell *= 2.0;
        }
        self.origin = min;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.cols = ((w / cell).ceil() as usize).max(1);
        self.rows = ((h / cell).ceil() as usize).max(1);
        let n = self.cols * self.rows;
        self.buckets.truncate(n);
        for b in &mut self.buckets {
            b.clear();
        }
        self.buckets.resize_with(n, Vec::new);
        self.points.clear();
    }

    fn col_of(&self, x: Real) -> usize {
        let c = ((x - self.origin.x) * self.inv_cell).floor();
        if c <= 0.0 { 0 } else { (c as usize).min(self.cols - 1) }
    }

    fn row_of(&self, y: Real) -> usize {
        let r = ((y - self.origin.y) * self.inv_cell).floor();
        if r <= 0.0 { 0 } else { (r as usize).min(self.rows - 1) }
    }

    /// Adds `p`; its index is the number of points inserted before it.
    pub(crate) fn insert(&mut self, p: Point) -> usize {
        let index = self.points.len();
        let b = self.row_of(p.y) * self.cols + self.col_of(p.x);
        self.buckets[b].push(index as u32);
        self.points.push(p);
        index
    }

    /// Index of the point nearest to `q` (lowest index among equals), or
    /// `None` when the index is empty.
    pub(crate) fn nearest(&self, q: Point) -> Option<usize> {
        if self.points.is_empty() {
            return None;
        }
        let (qc, qr) = (self.col_of(q.x) as isize, self.row_of(q.y) as isize);
        let max_ring = self.cols.max(self.rows) as isize;
        let mut best = (Real::INFINITY, u32::MAX);
        for ring in 0..=max_ring {
            // Points in ring `ring` and beyond are at least `(ring - 1) × cell`
            // away; stop once the best is strictly nearer (ties scan on).
            let bound = (ring as Real - 1.0).max(0.0) * self.cell;
            if best.0 < bound * bound {
                break;
            }
            self.scan_ring(qc, qr, ring, q, &mut best);
        }
        Some(best.1 as usize)
    }

    /// Scans the buckets at Chebyshev distance `ring` from `(qc, qr)`;
    /// `best` is (squared distance, index).
    fn scan_ring(&self, qc: isize, qr: isize, ring: isize, q: Point, best: &mut (Real, u32)) {
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        let r0 = (qr - ring).max(0);
        let r1 = (qr + ring).min(rows - 1);
        for r in r0..=r1 {
            let edge_row = r == qr - ring || r == qr + ring;
            let step = if edge_row || ring == 0 { 1 } else { 2 * ring };
            let mut c = qc - ring;
            while c <= qc + ring {
                if c >= 0 && c < cols {
                    for &i in &self.buckets[(r * cols + c) as usize] {
                        let d2 = (self.points[i as usize] - q).norm_squared();
                        if d2 < best.0 || (d2 == best.0 && i < best.1) {
                            *best = (d2, i);
                        }
                    }
                }
                c += step;
            }
        }
    }

    /// Appends to `out` (after clearing it) the indices of every point within
    /// distance `radius` of `q` (closed ball), in increasing index order.
    pub(crate) fn within(&self, q: Point, radius: Real, out: &mut Vec<u32>) {
        out.clear();
        if self.points.is_empty() || radius.is_nan() || radius < 0.0 {
            return;
        }
        let r2 = radius * radius;
        let (c0, c1) = (self.col_of(q.x - radius), self.col_of(q.x + radius));
        let (r0, r1) = (self.row_of(q.y - radius), self.row_of(q.y + radius));
        for r in r0..=r1 {
            for c in c0..=c1 {
                for &i in &self.buckets[r * self.cols + c] {
                    if (self.points[i as usize] - q).norm_squared() <= r2 {
                        out.push(i);
                    }
                }
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_nearest(points: &[Point], q: Point) -> usize {
        let mut best = 0;
        for (i, p) in points.iter().enumerate() {
            if (p - q).norm_squared() < (points[best] - q).norm_squared() {
                best = i;
            }
        }
        best
    }

    fn build(points: &[Point], cell: Real) -> NearestIndex {
        let mut index = NearestIndex::default();
        index.reset(Point::new(0.0, 0.0), Point::new(100.0, 60.0), cell);
        for &p in points {
            index.insert(p);
        }
        index
    }

    #[test]
    fn nearest_on_empty_index_is_none() {
        let index = build(&[], 10.0);
        assert_eq!(index.nearest(Point::new(1.0, 1.0)), None);
    }

    #[test]
    fn collinear_and_repeated_points_match_brute_force() {
        // Regression for the kd-tree failure mode (kiddo #78, #475): many
        // points on one coordinate, and exact repeats.
        let mut points = Vec::new();
        for i in 0..600 {
            points.push(Point::new(25.0, (i % 60) as Real));
            points.push(Point::new(25.0, 30.0));
            points.push(Point::new((i % 100) as Real, 40.0));
        }
        let index = build(&points, 5.0);
        let mut out = Vec::new();
        for q in [Point::new(25.0, 30.0), Point::new(26.0, 31.5), Point::new(-5.0, 40.0), Point::new(99.0, 0.0)] {
            let got = index.nearest(q).unwrap();
            let want = brute_nearest(&points, q);
            assert_eq!((points[got] - q).norm(), (points[want] - q).norm());
            assert_eq!(got, want, "lowest index among ties");
            index.within(q, 3.0, &mut out);
            let expected: Vec<u32> =
                (0..points.len() as u32).filter(|&i| (points[i as usize] - q).norm() <= 3.0).collect();
            assert_eq!(out, expected);
        }
    }

    proptest! {
        #[test]
        fn queries_match_brute_force(
            raw in proptest::collection::vec((-10.0..110.0f64, -10.0..70.0f64), 1..200),
            qx in -20.0..120.0f64, qy in -20.0..80.0f64,
            radius in 0.0..40.0f64, cell in 1.0..50.0f64,
        ) {
            let points: Vec<Point> = raw.iter().map(|&(x, y)| Point::new(x.round(), y)).collect();
            let index = build(&points, cell);
            let q = Point::new(qx, qy);
            prop_assert_eq!(index.nearest(q), Some(brute_nearest(&points, q)));
            let mut out = Vec::new();
            index.within(q, radius, &mut out);
            let expected: Vec<u32> =
                (0..points.len() as u32).filter(|&i| (points[i as usize] - q).norm() <= radius).collect();
            prop_assert_eq!(out, expected);
        }
    }
}
