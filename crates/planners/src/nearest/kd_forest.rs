//! Nearest and radius queries for crowded indexes: the logarithmic method
//! of J. L. Bentley and J. B. Saxe ("Decomposable searching problems I:
//! static-to-dynamic transformation", J. Algorithms 1980) over static
//! kd-trees. Points go to a buffer of [`BLOCK`]; a full buffer and the
//! levels `0..k` merge into level `k` (`BLOCK · 2^k` points) like a binary
//! counter carries, so every point is rebuilt O(log n) times and a query
//! visits O(log n) trees: O(n log² n) for n inserts and queries in all,
//! whatever the points' distribution.
//!
//! A level is a balanced kd-tree laid out implicitly in one array: the
//! node of a range is its middle element, split on the axis of the range's
//! larger extent (`select_nth_unstable` puts smaller coordinates left,
//! larger right; equal ones may go either side, which the pruning allows);
//! ranges of at most [`LEAF`] points are scanned.
//!
//! Answers are those of a brute-force scan: the same squared distances
//! (`(p − q).norm_squared()`), the lowest index among equally near points,
//! and the closed ball for radius queries. A subtree is skipped only when
//! the squared distance along the split axis, which no point beyond the
//! split can undercut (rounding is monotone), already exceeds the best
//! squared distance (nearest) or `radius²` (within).

use indoorsim_core::{Point, Real};

/// Points in the buffer before it becomes a level.
const BLOCK: usize = 64;

/// Ranges of at most this many points are scanned, not split.
const LEAF: usize = 8;

/// Static kd-trees of `BLOCK · 2^k` points plus a buffer (module docs).
#[derive(Debug, Clone, Default)]
pub(super) struct KdForest {
    /// Indices of points not yet in a level.
    buffer: Vec<u32>,
    /// Level `k` (empty or `BLOCK · 2^k` points).
    levels: Vec<Level>,
}

/// One static kd-tree: point indices in kd order and each node's split axis.
#[derive(Debug, Clone, Default)]
struct Level {
    order: Vec<u32>,
    /// Split axis (0 = x, 1 = y) of the node at each position.
    axis: Vec<u8>,
}

/// The coordinate of `p` on `axis`.
#[inline]
fn coord(p: Point, axis: u8) -> Real {
    if axis == 0 { p.x } else { p.y }
}

impl KdForest {
    /// Empties the forest, keeping its memory.
    pub(super) fn clear(&mut self) {
        self.buffer.clear();
        self.levels.iter_mut().for_each(|l| {
            l.order.clear();
            l.axis.clear();
        });
    }

    /// Adds point `index` (of `points`, which must already hold it).
    pub(super) fn insert(&mut self, index: u32, points: &[Point]) {
        self.buffer.push(index);
        if self.buffer.len() < BLOCK {
            return;
        }
        let mut k = 0;
        while self.levels.get(k).is_some_and(|l| !l.order.is_empty()) {
            k += 1;
        }
        if k == self.levels.len() {
            self.levels.push(Level::default());
        }
        // Carry: the buffer and levels 0..k become level k.
        let mut order = std::mem::take(&mut self.levels[k].order);
        order.append(&mut self.buffer);
        for level in &mut self.levels[..k] {
            order.append(&mut level.order);
            level.axis.clear();
        }
        let level = &mut self.levels[k];
        level.axis.clear();
        level.axis.resize(order.len(), 0);
        build(&mut order, &mut level.axis, points);
        level.order = order;
    }

    /// Updates `best` (squared distance, index) with the nearest point to `q`
    /// (the lowest index among equals).
    pub(super) fn nearest(&self, q: Point, points: &[Point], best: &mut (Real, u32)) {
        for &i in &self.buffer {
            consider(i, q, points, best);
        }
        for level in self.levels.iter().filter(|l| !l.order.is_empty()) {
            level.nearest(0, level.order.len(), q, points, best);
        }
    }

    /// Appends to `out` the indices of the points within `radius` of `q`
    /// (closed ball), in no particular order.
    pub(super) fn within(&self, q: Point, radius: Real, points: &[Point], out: &mut Vec<u32>) {
        let r2 = radius * radius;
        out.extend(self.buffer.iter().copied().filter(|&i| (points[i as usize] - q).norm_squared() <= r2));
        for level in self.levels.iter().filter(|l| !l.order.is_empty()) {
            level.within(0, level.order.len(), q, r2, points, out);
        }
    }
}

/// Whether point `i` improves `best` for `q` (nearer, or as near with a
/// lower index).
#[inline]
fn consider(i: u32, q: Point, points: &[Point], best: &mut (Real, u32)) {
    let d2 = (points[i as usize] - q).norm_squared();
    if d2 < best.0 || (d2 == best.0 && i < best.1) {
        *best = (d2, i);
    }
}

/// Arranges `order` as a kd-tree (module docs), filling `axis`.
fn build(order: &mut [u32], axis: &mut [u8], points: &[Point]) {
    if order.len() <= LEAF {
        return;
    }
    let (mut lo, mut hi) = (Point::new(Real::INFINITY, Real::INFINITY), Point::new(-Real::INFINITY, -Real::INFINITY));
    for &i in order.iter() {
        let p = points[i as usize];
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let a = u8::from(hi.y - lo.y > hi.x - lo.x);
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&i, &j| {
        coord(points[i as usize], a).total_cmp(&coord(points[j as usize], a)).then(i.cmp(&j))
    });
    axis[mid] = a;
    let (left, rest) = order.split_at_mut(mid);
    let (left_axis, rest_axis) = axis.split_at_mut(mid);
    build(left, left_axis, points);
    build(&mut rest[1..], &mut rest_axis[1..], points);
}

impl Level {
    fn nearest(&self, lo: usize, hi: usize, q: Point, points: &[Point], best: &mut (Real, u32)) {
        if hi - lo <= LEAF {
            for &i in &self.order[lo..hi] {
                consider(i, q, points, best);
            }
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let node = self.order[mid];
        consider(node, q, points, best);
        let diff = coord(q, self.axis[mid]) - coord(points[node as usize], self.axis[mid]);
        let (near, far) = if diff < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
        self.nearest(near.0, near.1, q, points, best);
        if diff * diff <= best.0 {
            self.nearest(far.0, far.1, q, points, best);
        }
    }

    fn within(&self, lo: usize, hi: usize, q: Point, r2: Real, points: &[Point], out: &mut Vec<u32>) {
        if hi - lo <= LEAF {
            out.extend(self.order[lo..hi].iter().copied().filter(|&i| (points[i as usize] - q).norm_squared() <= r2));
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let node = self.order[mid];
        if (points[node as usize] - q).norm_squared() <= r2 {
            out.push(node);
        }
        let diff = coord(q, self.axis[mid]) - coord(points[node as usize], self.axis[mid]);
        let (near, far) = if diff < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
        self.within(near.0, near.1, q, r2, points, out);
        if diff * diff <= r2 {
            self.within(far.0, far.1, q, r2, points, out);
        }
    }
}
