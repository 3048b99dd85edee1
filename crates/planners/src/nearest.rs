//! Nearest-neighbour and radius queries over the vertices of a search tree,
//! behind one type ([`NearestIndex`]).
//!
//! The trees here hold hundreds to a few thousand points spread over a
//! bounded floor plan, so a uniform bucket grid (buckets of side λ) is used:
//! inserting is O(1), nothing depends on points having distinct coordinates
//! (kiddo's kd-tree has panicked on many points sharing one coordinate; see
//! its issues #78 and #475), and ties are broken towards the lowest index, so
//! results are deterministic. Measured against kiddo 5.3's `KdTree` (bucket
//! sizes 32 and 8) on an RRT-like workload (uniform queries, steered inserts,
//! trees of 100–2,500 points; callgrind), both cost about 750 instructions
//! per query, so the grid stays and kiddo is not a dependency.
//!
//! Up to [`LINEAR_MAX`] points (on scenario A's far pair RRT-Connect's two
//! trees hold about 265 vertices together, RRT's first solutions about 270),
//! `nearest` does not use the buckets: it scans every point in blocks of
//! [`LANES`], vectorised (AVX2 when the CPU has it), with no data-dependent
//! branch per point. On that pair the bucket search cost about 750
//! instructions per query and mispredicted often; the scan costs about 14
//! instructions per block of 8 with AVX2 (about 35 with SSE2), and
//! RRT-Connect's median plan went from about 188 to 131 µs with it (the
//! README's OMPL table). Larger trees use the buckets (switching at 512
//! points instead gave the same medians for RRT, RRT-Connect and RRT\*).
//!
//! A tree grows from one point while samples land anywhere on the map, so
//! most nearest queries start far from every vertex. A bucket query therefore
//! skips the rings of buckets that miss the points' bounding box; two
//! occupancy words per row and per column (one bit per bucket) let it skip
//! an empty side of a ring with one masked test; a bucket farther than the
//! best point so far is not opened. Buckets are intrusive singly linked
//! lists over the points (one `u32` head per bucket), so resetting and
//! inserting allocate nothing once the arrays have grown.
//!
//! Buckets have a fixed side, so they only suit points spread over the
//! rectangle. When the points crowd into few buckets (a tree filling a
//! sealed room on a large map: every query then scanned a bucket of ever
//! more points, and planning cost grew quadratically with the sample budget,
//! issue #13), more than [`CROWDED`] points per occupied bucket on average,
//! the index moves its points to a [`kd_forest::KdForest`], whose queries
//! cost O(log² n) whatever the distribution. Both answer exactly as a
//! brute-force scan does, so the switch changes no result.
//!
//! `INDOORSIM_FORCE_PORTABLE=1` in the environment (read once per process)
//! makes the linear scan use the portable kernel even on an AVX2 CPU, so the
//! fallback can be tested anywhere.

mod kd_forest;

use std::sync::OnceLock;

use indoorsim_core::{Point, Real};

use kd_forest::KdForest;

/// Marker for the end of a bucket list.
const END: u32 = u32::MAX;

/// Calls `f` with every set bit `i` in `lo..=hi` of `word` (`lo <= hi < 64`),
/// in increasing order.
#[inline(always)]
fn for_each_set(word: u64, lo: usize, hi: usize, mut f: impl FnMut(usize)) {
    let mut m = word & (!0u64 << lo) & (!0u64 >> (63 - hi));
    while m != 0 {
        f(m.trailing_zeros() as usize);
        m &= m - 1;
    }
}

/// Bucket grid over a rectangle; points outside it go to the border buckets
/// (queries stay exact, they just get slower).
#[derive(Debug, Clone, Default)]
pub(crate) struct NearestIndex {
    origin: Point,
    inv_cell: Real,
    cell: Real,
    cols: usize,
    rows: usize,
    /// Per bucket, the most recently inserted point in it (or [`END`]).
    head: Vec<u32>,
    /// Per point, the next (earlier inserted) point of its bucket.
    next: Vec<u32>,
    points: Vec<Point>,
    /// Non-empty buckets: one word per row, bit = column (at most
    /// [`MAX_SIDE`] columns).
    by_row: Vec<u64>,
    /// Non-empty buckets: one word per column, bit = row.
    by_col: Vec<u64>,
    /// Bucket bounding box of the points: columns `c0..=c1`, rows `r0..=r1`
    /// (`c0 > c1` while empty).
    bbox: (isize, isize, isize, isize),
    /// The points' x and y coordinates for the linear scan, padded with
    /// `+∞` to a multiple of [`LANES`] (only while at most [`LINEAR_MAX`]).
    xs: Vec<Real>,
    ys: Vec<Real>,
    /// Non-empty buckets.
    occupied: usize,
    /// Whether the points crowd the buckets: then `forest` holds them all
    /// and answers every query (the buckets are no longer kept).
    crowded: bool,
    forest: KdForest,
    /// [`NearestIndex::within`]'s hits as bits by point index (all zero
    /// between calls), so they come out in index order without a sort.
    found: Vec<u64>,
}

/// Points the arrays hold before their first reallocation (as the tree's:
/// small first allocations, see `tree.rs`).
const INITIAL_CAPACITY: usize = 64;

/// Points per block of the linear scan (a multiple of the SIMD width).
const LANES: usize = 8;

/// Up to this many points `nearest` scans them all in blocks of [`LANES`]
/// (vectorised, a few instructions per point) instead of searching the
/// buckets, whose set-up and ring walk cost more on small trees.
const LINEAR_MAX: usize = 256;

/// More points than this per occupied bucket on average (and at least
/// [`CROWDED_MIN`] points) move the index to its kd-forest.
const CROWDED: usize = 32;

/// The fewest points for which the index moves to its kd-forest.
const CROWDED_MIN: usize = 4096;

/// Whether the linear scan runs its AVX2 build: the CPU has AVX2 and
/// `INDOORSIM_FORCE_PORTABLE` is not `1` (read once).
#[cfg(target_arch = "x86_64")]
fn use_avx2() -> bool {
    static AVX2: OnceLock<bool> = OnceLock::new();
    *AVX2.get_or_init(|| std::arch::is_x86_feature_detected!("avx2") && !force_portable())
}

/// Whether `INDOORSIM_FORCE_PORTABLE=1` is set (core's one reading of it,
/// shared with the sensor's jump kernels; cached here).
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
fn force_portable() -> bool {
    static FORCED: OnceLock<bool> = OnceLock::new();
    *FORCED.get_or_init(indoorsim_core::sensor::jump_simd::portable_forced)
}

/// The most buckets an index lays along either side, whatever the
/// rectangle (one 64-bit occupancy word per row and per column).
const MAX_SIDE: Real = 64.0;

impl NearestIndex {
    /// Empties the index and lays a grid of square buckets of side about
    /// `cell` over `[min, max]`. Keeps allocated memory for reuse.
    pub(crate) fn reset(&mut self, min: Point, max: Point, cell: Real) {
        let (w, h) = ((max.x - min.x).max(1.0), (max.y - min.y).max(1.0));
        let mut cell = if cell.is_finite() && cell > 0.0 { cell } else { w.max(h) };
        while (w / cell).ceil() > MAX_SIDE || (h / cell).ceil() > MAX_SIDE {
            cell *= 2.0;
        }
        self.origin = min;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.cols = ((w / cell).ceil() as usize).max(1);
        self.rows = ((h / cell).ceil() as usize).max(1);
        self.head.clear();
        self.head.resize(self.cols * self.rows, END);
        self.by_row.clear();
        self.by_row.resize(self.rows, 0);
        self.by_col.clear();
        self.by_col.resize(self.cols, 0);
        self.next.clear();
        self.points.clear();
        self.next.reserve(INITIAL_CAPACITY);
        self.points.reserve(INITIAL_CAPACITY);
        self.bbox = (isize::MAX, isize::MIN, isize::MAX, isize::MIN);
        self.xs.clear();
        self.ys.clear();
        self.xs.reserve(INITIAL_CAPACITY);
        self.ys.reserve(INITIAL_CAPACITY);
        self.occupied = 0;
        self.crowded = false;
        self.forest.clear();
    }

    /// Bucket coordinate of `t` (cells from the origin, scaled): `floor`,
    /// clamped to `0..n` (NaN → 0). For `t > 0`, truncation is `floor`.
    #[inline]
    fn bucket_of(t: Real, n: usize) -> usize {
        if t > 0.0 { (t as usize).min(n - 1) } else { 0 }
    }

    #[inline]
    fn col_of(&self, x: Real) -> usize {
        Self::bucket_of((x - self.origin.x) * self.inv_cell, self.cols)
    }

    #[inline]
    fn row_of(&self, y: Real) -> usize {
        Self::bucket_of((y - self.origin.y) * self.inv_cell, self.rows)
    }

    /// Adds `p`; its index is the number of points inserted before it.
    pub(crate) fn insert(&mut self, p: Point) -> usize {
        let index = self.points.len();
        self.points.push(p);
        if self.crowded {
            self.forest.insert(index as u32, &self.points);
            return index;
        }
        let (c, r) = (self.col_of(p.x), self.row_of(p.y));
        let b = r * self.cols + c;
        self.occupied += usize::from(self.head[b] == END);
        self.next.push(self.head[b]);
        self.head[b] = index as u32;
        self.by_row[r] |= 1 << c;
        self.by_col[c] |= 1 << r;
        let (c, r) = (c as isize, r as isize);
        let b = &mut self.bbox;
        *b = (b.0.min(c), b.1.max(c), b.2.min(r), b.3.max(r));
        if self.points.len() >= CROWDED_MIN && self.points.len() > CROWDED * self.occupied {
            self.crowded = true;
            for i in 0..self.points.len() {
                self.forest.insert(i as u32, &self.points);
            }
        }
        if index < LINEAR_MAX {
            if index.is_multiple_of(LANES) {
                self.xs.resize(index + LANES, Real::INFINITY);
                self.ys.resize(index + LANES, Real::INFINITY);
            }
            self.xs[index] = p.x;
            self.ys[index] = p.y;
        }
        index
    }

    /// [`NearestIndex::nearest`] by a linear scan (at most [`LINEAR_MAX`]
    /// points): the minimum squared distance of each block of [`LANES`]
    /// points, the first block holding the overall minimum, then the first
    /// point of that block at it. The same squared distances as the bucket
    /// search, so the same answer (the lowest index among equals) for a
    /// finite query; 0 when no distance is below `+∞` (a NaN query).
    ///
    /// Runs the scan compiled for AVX2 when the CPU has it (detected at run
    /// time; four lanes instead of SSE2's two) and `INDOORSIM_FORCE_PORTABLE`
    /// is not `1`, else for the baseline target; the same operations in the
    /// same order, so the same bits.
    fn nearest_linear(&self, q: Point) -> usize {
        #[cfg(target_arch = "x86_64")]
        if use_avx2() {
            // SAFETY: the CPU has AVX2 (`use_avx2` detected it).
            return unsafe { self.nearest_linear_avx2(q) };
        }
        self.nearest_linear_kernel(q)
    }

    /// [`NearestIndex::nearest_linear_kernel`] in AVX2 intrinsics: the same
    /// squared distances (same operations in the same order, no fused
    /// multiply-add), each block's minimum over two vectors of four (the
    /// minimum of non-negative numbers does not depend on the order), the
    /// same last step.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn nearest_linear_avx2(&self, q: Point) -> usize {
        use std::arch::x86_64::*;
        let (qx, qy) = (_mm256_set1_pd(q.x), _mm256_set1_pd(q.y));
        let (mut best, mut best_block) = (Real::INFINITY, 0);
        // Squared distances of the four points of the block from `start`.
        let distances = |start: usize| {
            let (xs, ys) = (&self.xs[start..start + 4], &self.ys[start..start + 4]);
            // SAFETY: both slices hold four values; unaligned loads.
            let (x, y) = unsafe { (_mm256_loadu_pd(xs.as_ptr()), _mm256_loadu_pd(ys.as_ptr())) };
            let (dx, dy) = (_mm256_sub_pd(x, qx), _mm256_sub_pd(y, qy));
            _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy))
        };
        for k in 0..self.xs.len() / LANES {
            let m4 = _mm256_min_pd(distances(k * LANES), distances(k * LANES + 4));
            let m2 = _mm_min_pd(_mm256_castpd256_pd128(m4), _mm256_extractf128_pd::<1>(m4));
            let m = _mm_cvtsd_f64(_mm_min_sd(m2, _mm_unpackhi_pd(m2, m2)));
            let better = m < best;
            best_block = if better { k } else { best_block };
            best = if better { m } else { best };
        }
        let base = best_block * LANES;
        let target = _mm256_set1_pd(best);
        let lanes = |start: usize| _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(distances(start), target)) as u32;
        let at_best = lanes(base) | lanes(base + 4) << 4;
        if at_best == 0 { 0 } else { base + at_best.trailing_zeros() as usize }
    }

    /// The scan of [`NearestIndex::nearest_linear`], for any target.
    #[inline(always)]
    fn nearest_linear_kernel(&self, q: Point) -> usize {
        let (mut best, mut best_block) = (Real::INFINITY, 0);
        for (k, (xs, ys)) in self.xs.chunks_exact(LANES).zip(self.ys.chunks_exact(LANES)).enumerate() {
            let mut d = [0.0; LANES];
            for j in 0..LANES {
                let (dx, dy) = (xs[j] - q.x, ys[j] - q.y);
                d[j] = dx * dx + dy * dy;
            }
            // Pairwise minimum (no NaN for a finite query: padding gives +∞).
            let mut width = LANES / 2;
            while width > 0 {
                for j in 0..width {
                    d[j] = if d[j + width] < d[j] { d[j + width] } else { d[j] };
                }
                width /= 2;
            }
            // Selects, not a branch: which block improves is data-dependent.
            let better = d[0] < best;
            best_block = if better { k } else { best_block };
            best = if better { d[0] } else { best };
        }
        self.first_at(q, best_block, best)
    }

    /// The first point of block `block` at squared distance `best` from `q`
    /// (from a lane mask, no data-dependent branch), or 0 if none is.
    #[inline(always)]
    fn first_at(&self, q: Point, block: usize, best: Real) -> usize {
        let base = block * LANES;
        let mut at_best = 0u32;
        for j in 0..LANES {
            let (dx, dy) = (self.xs[base + j] - q.x, self.ys[base + j] - q.y);
            at_best |= u32::from(dx * dx + dy * dy == best) << j;
        }
        if at_best == 0 { 0 } else { base + at_best.trailing_zeros() as usize }
    }

    /// Index of the point nearest to `q` (lowest index among equals), or
    /// `None` when the index is empty.
    pub(crate) fn nearest(&self, q: Point) -> Option<usize> {
        if self.points.is_empty() {
            return None;
        }
        Some(if self.points.len() <= LINEAR_MAX {
            self.nearest_linear(q)
        } else if self.crowded {
            let mut best = (Real::INFINITY, u32::MAX);
            self.forest.nearest(q, &self.points, &mut best);
            best.1 as usize
        } else {
            self.nearest_buckets(q)
        })
    }

    /// [`NearestIndex::nearest`] through the buckets (a non-empty index).
    fn nearest_buckets(&self, q: Point) -> usize {
        let (qc, qr) = (self.col_of(q.x) as isize, self.row_of(q.y) as isize);
        // Rings that miss the points' bounding box are empty: start at the
        // first ring that meets it, stop after the last.
        let (c0, c1, r0, r1) = self.bbox;
        let first = (c0 - qc).max(qc - c1).max(r0 - qr).max(qr - r1).max(0);
        let last = (qc - c0).max(c1 - qc).max(qr - r0).max(r1 - qr);
        // How far `q` is from the sides of its own bucket (0 when outside it).
        let fx = q.x - (self.origin.x + qc as Real * self.cell);
        let fy = q.y - (self.origin.y + qr as Real * self.cell);
        let margin = fx.min(self.cell - fx).min(fy).min(self.cell - fy).max(0.0);
        let mut best = (Real::INFINITY, u32::MAX);
        for ring in first..last + 1 {
            // Points in ring `ring ≥ 1` and beyond are at least
            // `(ring - 1) × cell + margin` away; stop once the best is
            // strictly nearer (ties scan on).
            let bound = if ring == 0 { 0.0 } else { (ring - 1) as Real * self.cell + margin };
            if best.0 < bound * bound {
                break;
            }
            self.scan_ring(qc, qr, ring, q, &mut best);
        }
        best.1 as usize
    }

    /// Distance from `t` to bucket interval `k` of `n` on one axis
    /// (`origin` its start); the border buckets extend to infinity, since
    /// points outside the rectangle are filed there.
    #[inline]
    fn gap(&self, t: Real, k: usize, n: usize, origin: Real) -> Real {
        let lo = origin + k as Real * self.cell;
        if t < lo && k > 0 {
            lo - t
        } else if t > lo + self.cell && k + 1 < n {
            t - (lo + self.cell)
        } else {
            0.0
        }
    }

    /// Scans the points of bucket `(c, r)` unless the bucket is farther
    /// than the best so far; `best` is (squared distance, index).
    #[inline]
    fn scan_bucket(&self, c: usize, r: usize, q: Point, best: &mut (Real, u32)) {
        let (dx, dy) = (self.gap(q.x, c, self.cols, self.origin.x), self.gap(q.y, r, self.rows, self.origin.y));
        if dx * dx + dy * dy > best.0 {
            return;
        }
        let mut i = self.head[r * self.cols + c];
        while i != END {
            let d2 = (self.points[i as usize] - q).norm_squared();
            if d2 < best.0 || (d2 == best.0 && i < best.1) {
                *best = (d2, i);
            }
            i = self.next[i as usize];
        }
    }

    /// Scans the non-empty buckets at Chebyshev distance `ring` from
    /// `(qc, qr)`: the top and bottom rows through the row bit set, the left
    /// and right columns (corners excluded) through the column bit set.
    fn scan_ring(&self, qc: isize, qr: isize, ring: isize, q: Point, best: &mut (Real, u32)) {
        if ring == 0 {
            self.scan_bucket(qc as usize, qr as usize, q, best);
            return;
        }
        // Clipped to the bounding box (inside the grid): nothing lies outside it.
        let (bc0, bc1, br0, br1) = self.bbox;
        let (c0, c1) = ((qc - ring).max(bc0), (qc + ring).min(bc1));
        if c0 <= c1 {
            for r in [qr - ring, qr + ring] {
                if br0 <= r && r <= br1 {
                    let r = r as usize;
                    for_each_set(self.by_row[r], c0 as usize, c1 as usize, |c| self.scan_bucket(c, r, q, best));
                }
            }
        }
        let (r0, r1) = ((qr - ring + 1).max(br0), (qr + ring - 1).min(br1));
        if r0 > r1 {
            return;
        }
        for c in [qc - ring, qc + ring] {
            if bc0 <= c && c <= bc1 {
                let c = c as usize;
                for_each_set(self.by_col[c], r0 as usize, r1 as usize, |r| self.scan_bucket(c, r, q, best));
            }
        }
    }

    /// Appends to `out` (after clearing it) the indices of every point within
    /// distance `radius` of `q` (closed ball), in increasing index order.
    pub(crate) fn within(&mut self, q: Point, radius: Real, out: &mut Vec<u32>) {
        out.clear();
        if self.points.is_empty() || radius.is_nan() || radius < 0.0 {
            return;
        }
        if self.crowded {
            self.forest.within(q, radius, &self.points, out);
            out.sort_unstable();
            return;
        }
        let r2 = radius * radius;
        let (c0, c1) = (self.col_of(q.x - radius), self.col_of(q.x + radius));
        let (r0, r1) = (self.row_of(q.y - radius), self.row_of(q.y + radius));
        self.found.resize(self.points.len().div_ceil(64), 0);
        let (found, mut first, mut last) = (&mut self.found, usize::MAX, 0);
        for r in r0..r1 + 1 {
            for_each_set(self.by_row[r], c0, c1, |c| {
                let mut i = self.head[r * self.cols + c];
                while i != END {
                    if (self.points[i as usize] - q).norm_squared() <= r2 {
                        let word = i as usize >> 6;
                        found[word] |= 1 << (i & 63);
                        (first, last) = (first.min(word), last.max(word));
                    }
                    i = self.next[i as usize];
                }
            });
        }
        for (w, word) in found.iter_mut().enumerate().take(last + 1).skip(first) {
            for_each_set(*word, 0, 63, |bit| out.push((w << 6 | bit) as u32));
            *word = 0;
        }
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
        let mut index = build(&points, 5.0);
        let small = build(&points[..LINEAR_MAX], 5.0);
        let mut out = Vec::new();
        for q in [Point::new(25.0, 30.0), Point::new(26.0, 31.5), Point::new(-5.0, 40.0), Point::new(99.0, 0.0)] {
            let got = index.nearest(q).unwrap();
            let want = brute_nearest(&points, q);
            assert_eq!((points[got] - q).norm(), (points[want] - q).norm());
            assert_eq!(got, want, "lowest index among ties");
            assert_eq!(small.nearest(q), Some(brute_nearest(&points[..LINEAR_MAX], q)), "linear scan");
            index.within(q, 3.0, &mut out);
            let expected: Vec<u32> =
                (0..points.len() as u32).filter(|&i| (points[i as usize] - q).norm() <= 3.0).collect();
            assert_eq!(out, expected);
        }
    }

    /// Which build of the linear scan this process runs, said on stderr so a
    /// run on a CPU without AVX2 (or with `INDOORSIM_FORCE_PORTABLE=1`) does
    /// not pass for a test of the AVX2 path.
    #[test]
    #[allow(clippy::print_stderr)]
    fn linear_scan_builds_agree_and_say_which_ran() {
        #[cfg(target_arch = "x86_64")]
        let avx2 = use_avx2();
        #[cfg(not(target_arch = "x86_64"))]
        let avx2 = false;
        let path = if avx2 { "AVX2" } else { "portable (no AVX2, or INDOORSIM_FORCE_PORTABLE=1)" };
        eprintln!("nearest::nearest_linear runs the {path} kernel");
        let points: Vec<Point> =
            (0..LINEAR_MAX).map(|i| Point::new((i * 37 % 100) as Real, (i * 11 % 60) as Real)).collect();
        let index = build(&points, 10.0);
        for k in 0..500 {
            let q = Point::new((k * 7 % 120) as Real - 10.0, (k * 13 % 80) as Real * 0.9 - 10.0);
            let want = brute_nearest(&points, q);
            assert_eq!(index.nearest_linear(q), want, "dispatching scan ({path})");
            assert_eq!(index.nearest_linear_kernel(q), want, "portable kernel");
        }
        assert_eq!(force_portable(), std::env::var_os("INDOORSIM_FORCE_PORTABLE").is_some_and(|v| v == "1"));
        if force_portable() {
            assert!(!avx2, "INDOORSIM_FORCE_PORTABLE=1 must select the portable kernel");
        }
    }

    /// Issue #13: points crowding a few buckets (a tree filling a sealed
    /// room) move to the kd-forest, which answers exactly as brute force.
    #[test]
    fn issue_13_crowded_points_use_the_forest_and_match_brute_force() {
        // 6,000 points in a 12 × 12 corner of a 100 × 60 index: 1 or 2
        // buckets of side 10. Rounded coordinates give ties and repeats.
        let points: Vec<Point> = (0..6_000u64)
            .map(|i| {
                let h = i.wrapping_mul(0x9e37_79b9_7f4a_7c15);
                Point::new(((h >> 40) % 480) as Real * 0.025, ((h >> 16) % 480) as Real * 0.025)
            })
            .collect();
        let mut index = build(&points, 10.0);
        assert!(index.crowded, "6,000 points in a few buckets should crowd the index");
        let mut out = Vec::new();
        for k in 0..300u64 {
            let h = k.wrapping_mul(0xd1b5_4a32_d192_ed03);
            let q = if k % 3 == 0 {
                Point::new((h % 1200) as Real * 0.1 - 10.0, ((h >> 20) % 800) as Real * 0.1 - 10.0)
            } else {
                points[(h % 6_000) as usize] + indoorsim_core::Vector::new(0.0125, -0.025 * (k % 2) as Real)
            };
            assert_eq!(index.nearest(q), Some(brute_nearest(&points, q)), "query {q:?}");
            let radius = (k % 7) as Real * 0.1;
            index.within(q, radius, &mut out);
            let expected: Vec<u32> =
                (0..points.len() as u32).filter(|&i| (points[i as usize] - q).norm() <= radius).collect();
            assert_eq!(out, expected, "within {radius} of {q:?}");
        }
        // As many points spread one per bucket do not crowd it.
        let spread: Vec<Point> =
            (0..6_000).map(|i| Point::new((i % 100) as Real + 0.5, (i / 100) as Real + 0.25)).collect();
        assert!(!build(&spread, 1.0).crowded);
    }

    proptest! {
        #[test]
        fn queries_match_brute_force(
            raw in proptest::collection::vec((-10.0..110.0f64, -10.0..70.0f64), 1..2 * LINEAR_MAX),
            qx in -20.0..120.0f64, qy in -20.0..80.0f64,
            radius in 0.0..40.0f64, cell in 1.0..50.0f64,
        ) {
            // Rounded x: many ties on one coordinate and repeated points.
            let points: Vec<Point> = raw.iter().map(|&(x, y)| Point::new(x.round(), (y * 0.5).round())).collect();
            let mut index = build(&points, cell);
            let q = Point::new(qx.round(), qy);
            let want = brute_nearest(&points, q);
            prop_assert_eq!(index.nearest(q), Some(want));
            // Both strategies, whichever `nearest` picked for this size.
            prop_assert_eq!(index.nearest_buckets(q), want);
            if points.len() <= LINEAR_MAX {
                prop_assert_eq!(index.nearest_linear(q), want);
                prop_assert_eq!(index.nearest_linear_kernel(q), want, "baseline build of the scan");
            }
            let mut out = Vec::new();
            index.within(q, radius, &mut out);
            let expected: Vec<u32> =
                (0..points.len() as u32).filter(|&i| (points[i as usize] - q).norm() <= radius).collect();
            prop_assert_eq!(out, expected);
        }
    }
}
