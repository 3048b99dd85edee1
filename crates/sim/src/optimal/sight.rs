//! Which corners a point may see: a shadow-casting sweep over runs of
//! blocked cells, so the visibility-graph search looks only at corners in
//! directions no blocked square hides, instead of at every corner near it.
//!
//! # Sweep
//!
//! The plane around the origin `o` is cut into eight octants. In an octant,
//! `u ≥ 0` is the distance along its primary axis and `v ∈ [0, u]` along the
//! secondary one, and a direction is its slope `t = v / u ∈ [0, 1]`. The sweep
//! walks the grid lines across the primary axis one column of cells at a time
//! and keeps the closed slope intervals whose rays have not yet passed through
//! the *open* interior of a blocked square. A run of blocked cells in a
//! column, spanning `u ∈ [ua, ub]` and `v ∈ (va, vb)`, hides the slopes
//! `(va / ub, vb / ua)`. After each column, the corners on its far grid line
//! whose slopes lie in a surviving interval are candidates.
//!
//! The result is a superset of the corners visible in the exact sense of
//! [`super::VisibilityGraph::is_visible`]: rays that graze a blocked square
//! survive, rays along a face between two blocked squares or through a
//! diagonal pair survive too, and the hidden intervals are shrunk by
//! [`SLACK`] so that rounding never hides a grazing ray. Every candidate is
//! then checked exactly by the caller.
//!
//! Blocked cells are stored as runs per column and per row and corners as
//! sorted lists per grid line, so a column costs a binary search and the runs
//! and corners inside the surviving intervals — not the cells swept. Cells
//! outside the map are blocked, as in the graph.

use indoorsim_core::{Point, Real};

/// How much each hidden slope interval is shrunk at both ends, so a ray that
/// grazes a blocked square is never hidden by rounding.
const SLACK: Real = 1e-9;

/// Lists indexed by line (a grid column or row), stored back to back.
#[derive(Debug, Clone, Default)]
struct Lists<T> {
    /// `items[offsets[i]..offsets[i + 1]]` belong to line `i`.
    offsets: Vec<u32>,
    items: Vec<T>,
}

impl<T> Lists<T> {
    /// Collects the lists of `lines` lines from `(line, item)` pairs given in
    /// line order.
    fn from_sorted(lines: usize, pairs: impl IntoIterator<Item = (usize, T)>) -> Self {
        let mut offsets = Vec::with_capacity(lines + 1);
        let mut items = Vec::new();
        offsets.push(0);
        for (line, item) in pairs {
            while offsets.len() <= line {
                offsets.push(items.len() as u32);
            }
            items.push(item);
        }
        while offsets.len() <= lines {
            offsets.push(items.len() as u32);
        }
        Self { offsets, items }
    }

    fn get(&self, line: usize) -> &[T] {
        &self.items[self.offsets[line] as usize..self.offsets[line + 1] as usize]
    }
}

/// An inclusive run of blocked cells `first..=last` along a line.
type Run = (i32, i32);

/// The blocked runs and the corners of a map, by column and by row.
#[derive(Debug, Clone)]
pub(super) struct Sight {
    /// Columns, rows of the map.
    size: [i64; 2],
    /// `runs[0]`: per column, the runs of blocked rows; `runs[1]`: per row, the
    /// runs of blocked columns. Each list starts and ends with a run reaching
    /// far outside the map (cells outside are blocked).
    runs: [Lists<Run>; 2],
    /// `corners[0]`: per vertex column `x`, `(y, corner id)` sorted by `y`;
    /// `corners[1]`: per vertex row `y`, `(x, corner id)` sorted by `x`.
    corners: [Lists<(i32, u32)>; 2],
}

/// Reused buffers of one sweep.
#[derive(Debug, Clone, Default)]
pub(super) struct SweepScratch {
    intervals: Vec<(Real, Real)>,
    next: Vec<(Real, Real)>,
}

impl Sight {
    /// Indexes a `width × height` map whose blocked cells `blocked(col, row)`
    /// reports, with the corner vertices `corners` (`(x, y)`, listed in
    /// row-major vertex order, index = corner id).
    pub(super) fn new(
        width: usize,
        height: usize,
        blocked: impl Fn(usize, usize) -> bool,
        corners: &[(i64, i64)],
    ) -> Self {
        const FAR: i32 = i32::MAX / 4;
        let line_runs = |lines: usize, along: usize, cell: &dyn Fn(usize, usize) -> bool| {
            let mut pairs = Vec::new();
            for line in 0..lines {
                let mut open: i32 = -FAR;
                for i in 0..along {
                    if !cell(line, i) {
                        if open != i32::MIN {
                            pairs.push((line, (open, i as i32 - 1)));
                            open = i32::MIN;
                        }
                    } else if open == i32::MIN {
                        open = i as i32;
                    }
                }
                if open == i32::MIN {
                    open = along as i32;
                }
                pairs.push((line, (open, FAR)));
            }
            Lists::from_sorted(lines, pairs)
        };
        let by_column = line_runs(width, height, &|col, row| blocked(col, row));
        let by_row = line_runs(height, width, &|row, col| blocked(col, row));
        let mut by_x: Vec<(usize, (i32, u32))> =
            corners.iter().enumerate().map(|(id, &(x, y))| (x as usize, (y as i32, id as u32))).collect();
        by_x.sort_unstable();
        let by_y = corners.iter().enumerate().map(|(id, &(x, y))| (y as usize, (x as i32, id as u32)));
        Self {
            size: [width as i64, height as i64],
            runs: [by_column, by_row],
            corners: [Lists::from_sorted(width + 1, by_x), Lists::from_sorted(height + 1, by_y)],
        }
    }

    /// Appends to `out` the ids of the corners within primary-axis distance
    /// `range` of `origin` (cells) that no blocked square hides from it (a
    /// superset of the exactly visible ones; see the module docs). A corner
    /// on an octant boundary may be listed twice; `origin` itself is never
    /// listed.
    pub(super) fn candidates(&self, origin: Point, range: Real, scratch: &mut SweepScratch, out: &mut Vec<u32>) {
        for axis in 0..2 {
            let (op, oq) = if axis == 0 { (origin.x, origin.y) } else { (origin.y, origin.x) };
            for sp in [1.0, -1.0] {
                for sq in [1.0, -1.0] {
                    self.octant(Octant { axis, op, oq, sp, sq }, range, scratch, out);
                }
            }
        }
    }

    fn octant(&self, o: Octant, range: Real, scratch: &mut SweepScratch, out: &mut Vec<u32>) {
        let SweepScratch { intervals, next } = scratch;
        let runs = &self.runs[o.axis];
        let corners = &self.corners[o.axis];
        let lines = self.size[o.axis];
        // Distance from the origin to the first grid line ahead, and the index
        // of the cell column starting at the origin.
        let (ahead, base) = if o.sp > 0.0 {
            (o.op.ceil() - o.op, o.op.ceil() as i64 - 1)
        } else {
            (o.op - o.op.floor(), o.op.floor() as i64)
        };
        intervals.clear();
        intervals.push((0.0, 1.0));
        let mut k: i64 = if ahead > 0.0 { 0 } else { 1 };
        loop {
            let (ua, ub) = ((ahead + k as Real - 1.0).max(0.0), ahead + k as Real);
            let column = base + o.sp as i64 * k;
            if ua > range || column < 0 || column >= lines {
                break;
            }
            let column_runs = runs.get(column as usize);
            next.clear();
            for &(lo, hi) in intervals.iter() {
                let (wlo, whi) = o.to_world(lo * ua, hi * ub);
                let (cell_lo, cell_hi) = (wlo.floor() as i64 - 1, whi.ceil() as i64 + 1);
                let first = column_runs.partition_point(|run| i64::from(run.1) < cell_lo);
                let last = column_runs.partition_point(|run| i64::from(run.0) <= cell_hi);
                let hiding = column_runs[first..last.max(first)].iter();
                let mut from = lo;
                let mut hide = |&(start, end): &Run| {
                    let (va, vb) = o.to_local(Real::from(start), Real::from(end) + 1.0);
                    if vb <= 0.0 || from > hi {
                        return;
                    }
                    let a = va / ub + SLACK;
                    let b = if ua > 0.0 { vb / ua - SLACK } else { Real::INFINITY };
                    if a > hi {
                        return;
                    }
                    if a >= from {
                        next.push((from, a));
                    }
                    from = from.max(b);
                };
                if o.sq > 0.0 {
                    hiding.for_each(&mut hide)
                } else {
                    hiding.rev().for_each(&mut hide)
                }
                if from <= hi {
                    next.push((from, hi));
                }
            }
            // Corners on the column's far grid line.
            let vertex_line = (o.op + o.sp * ub).round() as i64;
            if (0..=lines).contains(&vertex_line) {
                let line_corners = corners.get(vertex_line as usize);
                for &(lo, hi) in next.iter() {
                    let (wlo, whi) = o.to_world(lo * ub - SLACK, hi * ub + SLACK);
                    let first = line_corners.partition_point(|c| Real::from(c.0) < wlo);
                    for &(at, id) in &line_corners[first..] {
                        if Real::from(at) > whi {
                            break;
                        }
                        out.push(id);
                    }
                }
            }
            std::mem::swap(intervals, next);
            if intervals.is_empty() {
                break;
            }
            k += 1;
        }
    }
}

/// One octant around an origin: `axis` 0 sweeps columns (`u` along `x`), 1
/// rows; `sp`, `sq` are the signs of the primary and secondary directions;
/// `op`, `oq` the origin's primary and secondary coordinates.
#[derive(Debug, Clone, Copy)]
struct Octant {
    axis: usize,
    op: Real,
    oq: Real,
    sp: Real,
    sq: Real,
}

impl Octant {
    /// The secondary-axis world interval of the local interval `[v0, v1]`.
    fn to_world(self, v0: Real, v1: Real) -> (Real, Real) {
        if self.sq > 0.0 { (self.oq + v0, self.oq + v1) } else { (self.oq - v1, self.oq - v0) }
    }

    /// The local interval of the secondary-axis world interval `[w0, w1]`.
    fn to_local(self, w0: Real, w1: Real) -> (Real, Real) {
        if self.sq > 0.0 { (w0 - self.oq, w1 - self.oq) } else { (self.oq - w1, self.oq - w0) }
    }
}
