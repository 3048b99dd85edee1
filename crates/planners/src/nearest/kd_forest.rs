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
//! and the closed ball for radius queries. A subtree is skipped only when a
//! lower bound of its points' squared distances exceeds the best so far
//! (nearest) or `radius²` (within). The bound is the squared distance to the
//! subtree's region (the level's bounding box cut by the splits above it),
//! computed as `dx² + dy²` from per-axis gaps that no point of the region
//! undercuts, so with rounding being monotone no point's computed squared
//! distance is below it: ties are never skipped.

use indoorsim_core::{Point, Real};

/// Points in the buffer before it becomes a level.
const BLOCK: usize = 32;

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

/// One static kd-tree: point indices in kd order, each node's split axis,
/// and the points' bounding box.
#[derive(Debug, Clone, Default)]
struct Level {
    order: Vec<u32>,
    /// Split axis (0 = x, 1 = y) of the node at each position.
    axis: Vec<u8>,
    /// Smallest and largest corner of the points.
    lo: Point,
    hi: Point,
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
        (level.lo, level.hi) = bounding_box(&order, points);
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
            let gap = |t: Real, lo: Real, hi: Real| (lo - t).max(t - hi).max(0.0);
            let offsets = [gap(q.x, level.lo.x, level.hi.x), gap(q.y, level.lo.y, level.hi.y)];
            level.nearest(0, level.order.len(), q, offsets, points, best);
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

/// The smallest and largest corner of the points `order` names.
fn bounding_box(order: &[u32], points: &[Point]) -> (Point, Point) {
    let (mut lo, mut hi) = (Point::new(Real::INFINITY, Real::INFINITY), Point::new(-Real::INFINITY, -Real::INFINITY));
    for &i in order {
        let p = points[i as usize];
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

/// Arranges `order` as a kd-tree (module docs), filling `axis`.
fn build(order: &mut [u32], axis: &mut [u8], points: &[Point]) {
    if order.len() <= LEAF {
        return;
    }
    let (lo, hi) = bounding_box(order, points);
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
    /// Nearest search in the subtree of `lo..hi`, whose region lies at
    /// least `offsets` (per axis, ≥ 0) from `q`: skipped when that bound —
    /// computed as a squared distance is, so never above one — exceeds the
    /// best (Arya & Mount's incremental distance, recomputed per node).
    fn nearest(&self, lo: usize, hi: usize, q: Point, offsets: [Real; 2], points: &[Point], best: &mut (Real, u32)) {
        if offsets[0] * offsets[0] + offsets[1] * offsets[1] > best.0 {
            return;
        }
        if hi - lo <= LEAF {
            for &i in &self.order[lo..hi] {
                consider(i, q, points, best);
            }
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let node = self.order[mid];
        consider(node, q, points, best);
        let a = self.axis[mid];
        let diff = coord(q, a) - coord(points[node as usize], a);
        let (near, far) = if diff < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
        self.nearest(near.0, near.1, q, offsets, points, best);
        let mut far_offsets = offsets;
        far_offsets[usize::from(a)] = diff.abs();
        self.nearest(far.0, far.1, q, far_offsets, points, best);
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
