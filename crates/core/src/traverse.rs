//! Exact grid traversal (Amanatides–Woo DDA) over **closed** unit squares.
//!
//! A [`CellWalk`] lists, in order of distance along the ray, every cell whose
//! closed square `[col, col + 1] × [row, row + 1]` the ray touches, together
//! with the ray parameter at which it first touches it (its *entry*).
//! The sensor uses it to find the first blocked cell of a beam, and the grid
//! collision checker uses it to decide whether a segment is free, so both
//! agree on the rule "touching an occupied square counts as blocked".
//!
//! # Exact semantics
//!
//! The ray is `p(t) = origin + t · dir` for `t ∈ [t_min, t_max]`; `dir` need
//! not be a unit vector (for a unit `dir`, `t` is a distance in cells; for
//! [`CellWalk::segment`] it is the fraction `0..=1` of the segment).
//! Every crossing time is computed with one formula, never accumulated:
//! the ray meets the grid line `x = X` at `t = (X − origin.x) / dir.x` (the
//! same for `y`). Column `c` is *active* on the closed interval between the
//! crossing times of `x = c` and `x = c + 1` (for all `t` when `dir.x == 0` and
//! `c ≤ origin.x ≤ c + 1`); rows likewise. Cell `(c, r)` is touched when its
//! column and row intervals and `[t_min, t_max]` share a point, and its entry
//! is `max(t_min, column start, row start)` — exactly the slab method on the
//! closed square, so a brute-force slab test over every cell gives the same
//! cells and the same bits.
//!
//! Consequences, all by design:
//! - a ray through a grid corner touches **all four** cells sharing the
//!   corner, the three new ones with the same entry;
//! - a ray running exactly along a grid line touches the cells on **both**
//!   sides of it;
//! - an origin on an edge or corner touches every cell containing it, at
//!   entry `t_min`.
//!
//! **Order and ties:** cells come in increasing entry; cells with the same
//! entry come in row-major order (smaller row first, then smaller column).
//! So "the first blocked cell of the walk" is the blocked cell of smallest
//! entry, ties broken by smallest `(row, col)`.
//!
//! The walk knows nothing about a grid's size: it yields cells outside any
//! map too (negative indices included); callers skip those they do not store
//! and bound the walk with `t_max` (see [`clip_to_box`]). Non-finite input
//! yields an empty walk, never a panic or an endless loop.

use crate::math::{Point, Real, Vector};

/// One cell touched by a ray, with the ray parameter at which the ray first
/// touches the cell's closed square.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellTouch {
    /// Column index (may lie outside a map).
    pub col: i64,
    /// Row index (may lie outside a map).
    pub row: i64,
    /// Entry parameter: the smallest `t ≥ t_min` with `p(t)` in the closed
    /// square (cells along the ray when `dir` is a unit vector).
    pub t: Real,
}

/// The ray parameter at which the ray meets the grid line `boundary` of one
/// axis. The one formula every part of the traversal (and every reference
/// test) uses, so crossing times agree bit for bit.
#[inline(always)]
pub(crate) fn crossing(boundary: i64, origin: Real, dir: Real) -> Real {
    (boundary as Real - origin) / dir
}

/// `v.floor() as i64` without the `floor` call (a library routine on CPUs
/// without SSE4.1): truncate, then step down for negative non-integers.
/// Saturates like `as i64` for values beyond the `i64` range.
#[inline(always)]
fn floor_i64(v: Real) -> i64 {
    let i = v as i64;
    if (i as Real) > v { i.saturating_sub(1) } else { i }
}

/// The walk along one axis.
#[derive(Debug, Clone, Copy)]
struct Axis {
    origin: Real,
    dir: Real,
    /// `+1`, `-1`, or `0` when the ray is parallel to this axis' grid lines.
    step: i64,
    /// The index active just after the current time (for `step == 0` the
    /// larger index of the pair when `pair`).
    cur: i64,
    /// `step == 0` and the origin lies on a grid line: `cur − 1` and `cur`
    /// are both active for every `t`.
    pair: bool,
    /// Crossing time of the next grid line (`+∞` if none).
    next_t: Real,
}

impl Axis {
    /// Axis state at time `t0`, the start of the active interval of `cur`,
    /// and the second index active at `t0` with its start, when `t0` is
    /// exactly a crossing (or the axis is a permanent pair). Each crossing
    /// time is computed once.
    #[inline]
    fn at(origin: Real, dir: Real, t0: Real) -> (Self, Real, Option<(i64, Real)>) {
        if dir == 0.0 {
            let f = origin.floor();
            let (cur, pair) = (f as i64, f == origin);
            let axis = Axis { origin, dir, step: 0, cur, pair, next_t: Real::INFINITY };
            return (axis, Real::NEG_INFINITY, pair.then_some((cur - 1, Real::NEG_INFINITY)));
        }
        let mut g = floor_i64(origin + t0 * dir);
        if dir > 0.0 {
            // want crossing(g) <= t0 < crossing(g + 1)
            let (mut lo, mut hi) = (crossing(g, origin, dir), crossing(g + 1, origin, dir));
            while hi <= t0 {
                g += 1;
                lo = hi;
                hi = crossing(g + 1, origin, dir);
            }
            while lo > t0 {
                g -= 1;
                hi = lo;
                lo = crossing(g, origin, dir);
            }
            let extra = (lo == t0).then(|| (g - 1, crossing(g - 1, origin, dir)));
            (Axis { origin, dir, step: 1, cur: g, pair: false, next_t: hi }, lo, extra)
        } else {
            // want crossing(g + 1) <= t0 < crossing(g)
            let (mut lo, mut hi) = (crossing(g + 1, origin, dir), crossing(g, origin, dir));
            while hi <= t0 {
                g -= 1;
                lo = hi;
                hi = crossing(g, origin, dir);
            }
            while lo > t0 {
                g += 1;
                hi = lo;
                lo = crossing(g + 1, origin, dir);
            }
            let extra = (lo == t0).then(|| (g + 1, crossing(g + 2, origin, dir)));
            (Axis { origin, dir, step: -1, cur: g, pair: false, next_t: hi }, lo, extra)
        }
    }

    /// Crosses the next grid line.
    #[inline(always)]
    fn advance(&mut self) {
        self.cur += self.step;
        let boundary = if self.step > 0 { self.cur + 1 } else { self.cur };
        self.next_t = crossing(boundary, self.origin, self.dir);
    }
}

/// One axis of a ray at time `t0` in the simple case: the ray is not
/// parallel to the axis' grid lines and `t0` is not a crossing, so exactly
/// one index is active. Returns `(index, start of its active interval,
/// next crossing time)` with the values a [`CellWalk`] resumed at `t0`
/// would use; `None` otherwise (the walk handles those cases).
#[inline]
pub(crate) fn simple_axis_at(origin: Real, dir: Real, t0: Real) -> Option<(i64, Real, Real)> {
    if dir == 0.0 {
        return None;
    }
    let (axis, start, extra) = Axis::at(origin, dir, t0);
    extra.is_none().then_some((axis.cur, start, axis.next_t))
}

/// The cells a ray or segment touches, in order (see the [module docs](self)
/// for the exact rule). An [`Iterator`] of [`CellTouch`].
///
/// ```
/// use indoorsim_core::{Point, Vector, traverse::CellWalk};
/// // A diagonal segment from (0.5, 0.5) to (2.5, 2.5) passes through the
/// // corners (1, 1) and (2, 2): it touches all four cells at each corner.
/// let cells: Vec<(i64, i64)> = CellWalk::segment(Point::new(0.5, 0.5), Point::new(2.5, 2.5))
///     .map(|c| (c.col, c.row))
///     .collect();
/// assert_eq!(cells, [(0, 0), (1, 0), (0, 1), (1, 1), (2, 1), (1, 2), (2, 2)]);
/// ```
#[derive(Debug, Clone)]
pub struct CellWalk {
    x: Axis,
    y: Axis,
    t_max: Real,
    /// Time of the latest batch of cells.
    t_now: Real,
    pending: [CellTouch; 4],
    len: u8,
    pos: u8,
    done: bool,
}

const NO_CELL: CellTouch = CellTouch { col: 0, row: 0, t: 0.0 };

impl CellWalk {
    /// The cells touched by `origin + t · dir` for `t ∈ [t_min, t_max]`
    /// (`t_max` may be `+∞`: the walk is then endless). Empty when the input
    /// is not finite, `dir` is zero, or `t_min > t_max`.
    ///
    /// ```
    /// use indoorsim_core::{Point, Vector, traverse::CellWalk};
    /// // Along the grid line y = 1: both rows 0 and 1 are touched.
    /// let walk = CellWalk::new(Point::new(0.5, 1.0), Vector::new(1.0, 0.0), 0.0, 1.25);
    /// let cells: Vec<_> = walk.map(|c| (c.col, c.row, c.t)).collect();
    /// assert_eq!(cells, [(0, 0, 0.0), (0, 1, 0.0), (1, 0, 0.5), (1, 1, 0.5)]);
    /// ```
    pub fn new(origin: Point, dir: Vector, t_min: Real, t_max: Real) -> Self {
        Self::resume(origin, dir, t_min, t_min, t_max)
    }

    /// The cells touched by the closed segment `a → b`; entries are fractions
    /// of the segment in `[0, 1]`. The end point is exact: a segment ending
    /// on a grid line touches the cells beyond it.
    ///
    /// ```
    /// use indoorsim_core::{Point, traverse::CellWalk};
    /// let n = CellWalk::segment(Point::new(0.5, 0.5), Point::new(2.0, 0.5)).count();
    /// assert_eq!(n, 3); // columns 0, 1 and (touched at its edge) 2
    /// ```
    pub fn segment(a: Point, b: Point) -> Self {
        if a == b {
            return Self::new(a, Vector::new(1.0, 0.0), 0.0, 0.0);
        }
        Self::new(a, b - a, 0.0, 1.0)
    }

    /// Like [`CellWalk::new`] over `[t_floor, t_max]`, but starting at
    /// `t_at ≥ t_floor`: cells touched only before `t_at` are skipped, the
    /// cells active at `t_at` come first with their true entries
    /// `max(t_floor, column start, row start)`. Resuming a walk this way after
    /// skipping cells known to be free yields exactly the cells and entries
    /// the full walk would have yielded from then on (the sensor's
    /// distance-field fast path relies on this).
    ///
    /// ```
    /// use indoorsim_core::{Point, Vector, traverse::CellWalk};
    /// let (o, d) = (Point::new(0.25, 0.5), Vector::new(1.0, 0.0));
    /// let full: Vec<_> = CellWalk::new(o, d, 0.0, 5.0).filter(|c| c.col >= 3).collect();
    /// let resumed: Vec<_> = CellWalk::resume(o, d, 0.0, 3.1, 5.0).collect();
    /// assert_eq!(full, resumed);
    /// ```
    #[inline]
    pub fn resume(origin: Point, dir: Vector, t_floor: Real, t_at: Real, t_max: Real) -> Self {
        let mut walk = CellWalk {
            x: Axis { origin: 0.0, dir: 1.0, step: 1, cur: 0, pair: false, next_t: Real::INFINITY },
            y: Axis { origin: 0.0, dir: 1.0, step: 1, cur: 0, pair: false, next_t: Real::INFINITY },
            t_max,
            t_now: t_at,
            pending: [NO_CELL; 4],
            len: 0,
            pos: 0,
            done: true,
        };
        let finite = origin.x.is_finite()
            && origin.y.is_finite()
            && dir.x.is_finite()
            && dir.y.is_finite()
            && t_floor.is_finite()
            && t_at.is_finite()
            && !t_max.is_nan();
        if !finite || (dir.x == 0.0 && dir.y == 0.0) || t_at < t_floor || t_at > t_max {
            return walk;
        }
        walk.done = false;
        walk.jump_to(origin, dir, t_floor, t_at);
        walk
    }

    /// Re-initialises the walk at `t_at` (see [`CellWalk::resume`]).
    #[inline]
    fn jump_to(&mut self, origin: Point, dir: Vector, t_floor: Real, t_at: Real) {
        let (x, x_start, x_extra) = Axis::at(origin.x, dir.x, t_at);
        let (y, y_start, y_extra) = Axis::at(origin.y, dir.y, t_at);
        self.x = x;
        self.y = y;
        self.t_now = t_at;
        self.len = 0;
        self.pos = 0;
        // `+ 0.0` turns a `-0.0` crossing (origin on a line, negative
        // direction) into `0.0`.
        let entry = |c_start: Real, r_start: Real| t_floor.max(c_start).max(r_start) + 0.0;
        if x_extra.is_none() && y_extra.is_none() {
            // The usual case: `t_at` is on no grid line, one cell is active.
            self.push(CellTouch { col: x.cur, row: y.cur, t: entry(x_start, y_start) });
            return;
        }
        let cols = [Some((x.cur, x_start)), x_extra];
        let rows = [Some((y.cur, y_start)), y_extra];
        for &(r, r_start) in rows.iter().flatten() {
            for &(c, c_start) in cols.iter().flatten() {
                self.push(CellTouch { col: c, row: r, t: entry(c_start, r_start) });
            }
        }
        self.sort_pending();
    }

    /// Jumps forward to `t_at` (same origin and direction; `t_floor` is the
    /// walk's lower bound), skipping the cells touched only in between.
    #[inline]
    pub(crate) fn skip_to(&mut self, t_floor: Real, t_at: Real) {
        if t_at > self.t_max {
            self.done = true;
            self.len = 0;
            self.pos = 0;
            return;
        }
        let origin = Point::new(self.x.origin, self.y.origin);
        let dir = Vector::new(self.x.dir, self.y.dir);
        self.jump_to(origin, dir, t_floor, t_at);
    }

    #[inline(always)]
    fn push(&mut self, cell: CellTouch) {
        self.pending[self.len as usize] = cell;
        self.len += 1;
    }

    /// Sorts the (at most four) pending cells by `(t, row, col)`.
    #[inline(always)]
    fn sort_pending(&mut self) {
        let n = self.len as usize;
        for i in 1..n {
            let mut j = i;
            while j > 0 && key(&self.pending[j]) < key(&self.pending[j - 1]) {
                self.pending.swap(j, j - 1);
                j -= 1;
            }
        }
    }

    /// The parameter of the latest batch of cells (the crossing just made, or
    /// the start).
    pub fn time(&self) -> Real {
        self.t_now
    }

    /// The cell the ray is in just after [`CellWalk::time`] (one of the
    /// cells active then; for a ray along a grid line, the one on the
    /// larger-index side).
    pub fn current_cell(&self) -> (i64, i64) {
        (self.x.cur, self.y.cur)
    }

    /// Takes the next cell of the current batch, if any.
    #[inline(always)]
    pub(crate) fn next_pending(&mut self) -> Option<CellTouch> {
        if self.pos < self.len {
            let cell = self.pending[self.pos as usize];
            self.pos += 1;
            Some(cell)
        } else {
            None
        }
    }

    /// Makes the next grid-line crossing and queues the cells it enters.
    /// Returns `false` once the walk has passed `t_max`.
    #[inline]
    pub(crate) fn advance(&mut self) -> bool {
        if self.done {
            return false;
        }
        let (tx, ty) = (self.x.next_t, self.y.next_t);
        let t = tx.min(ty);
        if t.is_nan() || t > self.t_max {
            self.done = true;
            self.len = 0;
            self.pos = 0;
            return false;
        }
        self.t_now = t;
        self.len = 0;
        self.pos = 0;
        if tx < ty {
            self.x.advance();
            let c = self.x.cur;
            if self.y.pair {
                self.push(CellTouch { col: c, row: self.y.cur - 1, t });
            }
            self.push(CellTouch { col: c, row: self.y.cur, t });
        } else if ty < tx {
            self.y.advance();
            let r = self.y.cur;
            if self.x.pair {
                self.push(CellTouch { col: self.x.cur - 1, row: r, t });
            }
            self.push(CellTouch { col: self.x.cur, row: r, t });
        } else {
            // Through a grid corner: three new cells at the same entry.
            let (c0, r0) = (self.x.cur, self.y.cur);
            self.x.advance();
            self.y.advance();
            let (c1, r1) = (self.x.cur, self.y.cur);
            self.push(CellTouch { col: c1, row: r0, t });
            self.push(CellTouch { col: c0, row: r1, t });
            self.push(CellTouch { col: c1, row: r1, t });
            self.sort_pending();
        }
        true
    }
}

#[inline(always)]
fn key(c: &CellTouch) -> (Real, i64, i64) {
    (c.t, c.row, c.col)
}

impl Iterator for CellWalk {
    type Item = CellTouch;

    #[inline]
    fn next(&mut self) -> Option<CellTouch> {
        loop {
            if let Some(cell) = self.next_pending() {
                return Some(cell);
            }
            if !self.advance() {
                return None;
            }
        }
    }
}

/// The parameter interval `[t_in, t_out]` over which `origin + t · dir`
/// lies in the closed box `[0, width] × [0, height]`, intersected with
/// `[0, t_max]`; `None` when empty. Uses the traversal's crossing formula,
/// so a walk over the returned interval sees every cell of the box the ray
/// touches, with the same entries as an unclipped walk.
///
/// ```
/// use indoorsim_core::{Point, Vector, traverse::clip_to_box};
/// let d = Vector::new(1.0, 0.0);
/// assert_eq!(clip_to_box(Point::new(-2.0, 1.5), d, 10.0, 4, 3), Some((2.0, 6.0)));
/// assert_eq!(clip_to_box(Point::new(-2.0, 5.0), d, 10.0, 4, 3), None);
/// ```
pub fn clip_to_box(origin: Point, dir: Vector, t_max: Real, width: usize, height: usize) -> Option<(Real, Real)> {
    let (xi, xo) = slab(origin.x, dir.x, width as i64)?;
    let (yi, yo) = slab(origin.y, dir.y, height as i64)?;
    let t_in = xi.max(yi).max(0.0);
    let t_out = xo.min(yo).min(t_max);
    (t_in <= t_out).then_some((t_in, t_out))
}

/// Parameter interval over which one coordinate lies in `[0, size]`.
fn slab(origin: Real, dir: Real, size: i64) -> Option<(Real, Real)> {
    if !(origin.is_finite() && dir.is_finite()) {
        return None;
    }
    if dir == 0.0 {
        return (origin >= 0.0 && origin <= size as Real).then_some((Real::NEG_INFINITY, Real::INFINITY));
    }
    let a = crossing(0, origin, dir);
    let b = crossing(size, origin, dir);
    Some(if dir > 0.0 { (a, b) } else { (b, a) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Independent reference: slab test of the ray against the closed square
    /// of cell `(c, r)`; entry parameter or `None`.
    fn slab_entry(o: Point, d: Vector, t_min: Real, t_max: Real, c: i64, r: i64) -> Option<Real> {
        let axis = |o: Real, d: Real, lo: i64| -> Option<(Real, Real)> {
            if d == 0.0 {
                return (o >= lo as Real && o <= (lo + 1) as Real).then_some((Real::NEG_INFINITY, Real::INFINITY));
            }
            let a = (lo as Real - o) / d;
            let b = ((lo + 1) as Real - o) / d;
            Some((a.min(b), a.max(b)))
        };
        let (x0, x1) = axis(o.x, d.x, c)?;
        let (y0, y1) = axis(o.y, d.y, r)?;
        let t_in = x0.max(y0).max(t_min) + 0.0;
        let t_out = x1.min(y1).min(t_max);
        (t_in <= t_out).then_some(t_in)
    }

    /// Every cell in a window touched per the slab reference, sorted by
    /// `(t, row, col)`.
    fn reference(o: Point, d: Vector, t_min: Real, t_max: Real) -> Vec<(i64, i64, Real)> {
        let mut out = Vec::new();
        for r in -50..70 {
            for c in -50..70 {
                if let Some(t) = slab_entry(o, d, t_min, t_max, c, r) {
                    out.push((c, r, t));
                }
            }
        }
        out.sort_by(|a, b| a.2.partial_cmp(&b.2).unwrap().then(a.1.cmp(&b.1)).then(a.0.cmp(&b.0)));
        out
    }

    fn walk(o: Point, d: Vector, t_min: Real, t_max: Real) -> Vec<(i64, i64, Real)> {
        CellWalk::new(o, d, t_min, t_max).map(|c| (c.col, c.row, c.t)).collect()
    }

    #[test]
    fn walk_through_corner_touches_all_four_cells() {
        let got = walk(Point::new(0.0, 0.0), Vector::new(1.0, 1.0), 0.0, 1.0);
        assert_eq!(
            got,
            [(-1, -1, 0.0), (0, -1, 0.0), (-1, 0, 0.0), (0, 0, 0.0), (1, 0, 1.0), (0, 1, 1.0), (1, 1, 1.0)]
        );
    }

    #[test]
    fn walk_negative_direction_enters_cells_at_their_far_edge() {
        let got = walk(Point::new(2.5, 0.5), Vector::new(-1.0, 0.0), 0.0, 2.0);
        assert_eq!(got, [(2, 0, 0.0), (1, 0, 0.5), (0, 0, 1.5)]);
    }

    #[test]
    fn walk_vertical_along_grid_line_touches_both_columns() {
        let got = walk(Point::new(3.0, 0.5), Vector::new(0.0, 1.0), 0.0, 0.5);
        assert_eq!(got, [(2, 0, 0.0), (3, 0, 0.0), (2, 1, 0.5), (3, 1, 0.5)]);
    }

    #[test]
    fn walk_non_finite_or_zero_direction_is_empty() {
        assert_eq!(CellWalk::new(Point::new(Real::NAN, 0.0), Vector::new(1.0, 0.0), 0.0, 5.0).count(), 0);
        assert_eq!(CellWalk::new(Point::new(0.0, 0.0), Vector::new(0.0, Real::INFINITY), 0.0, 5.0).count(), 0);
        assert_eq!(CellWalk::new(Point::new(0.0, 0.0), Vector::new(0.0, 0.0), 0.0, 5.0).count(), 0);
        assert_eq!(CellWalk::new(Point::new(0.5, 0.5), Vector::new(1.0, 0.0), 2.0, 1.0).count(), 0);
    }

    #[test]
    fn segment_zero_length_touches_the_cells_containing_the_point() {
        let got: Vec<_> =
            CellWalk::segment(Point::new(1.0, 2.5), Point::new(1.0, 2.5)).map(|c| (c.col, c.row)).collect();
        assert_eq!(got, [(0, 2), (1, 2)]);
    }

    #[test]
    fn clip_to_box_parallel_outside_is_none_and_inside_is_whole_range() {
        assert_eq!(clip_to_box(Point::new(-1.0, 1.0), Vector::new(0.0, 1.0), 5.0, 3, 3), None);
        assert_eq!(clip_to_box(Point::new(1.0, 1.0), Vector::new(0.0, 1.0), 5.0, 3, 3), Some((0.0, 2.0)));
        assert_eq!(clip_to_box(Point::new(1.0, 1.0), Vector::new(0.0, 1.0), 1.5, 3, 3), Some((0.0, 1.5)));
    }

    fn coord() -> impl Strategy<Value = Real> {
        prop_oneof![(0i32..20).prop_map(Real::from), (0i32..40).prop_map(|v| Real::from(v) * 0.5), 0.0..20.0f64,]
    }

    fn direction() -> impl Strategy<Value = Vector> {
        prop_oneof![
            prop::sample::select(vec![
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, 1.0),
                (1.0, -1.0),
                (-1.0, -1.0),
                (2.0, 1.0),
                (-1.0, 3.0),
            ])
            .prop_map(|(x, y)| Vector::new(x, y)),
            (0u32..360).prop_map(|deg| {
                let a = Real::from(deg).to_radians();
                Vector::new(a.cos(), a.sin())
            }),
            (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y)| Vector::new(x, y)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        #[test]
        fn walk_matches_slab_reference_bit_for_bit(
            ox in coord(), oy in coord(), d in direction(), t_min in prop_oneof![Just(0.0), 0.0..3.0f64],
            len in prop_oneof![Just(4.0), Just(7.5), 0.0..12.0f64],
        ) {
            prop_assume!(d.x != 0.0 || d.y != 0.0);
            let o = Point::new(ox, oy);
            let t_max = t_min + len;
            prop_assert_eq!(walk(o, d, t_min, t_max), reference(o, d, t_min, t_max));
        }

        #[test]
        fn resume_equals_the_tail_of_the_full_walk(
            ox in coord(), oy in coord(), d in direction(), frac in 0.0..1.0f64,
        ) {
            prop_assume!(d.x != 0.0 || d.y != 0.0);
            let o = Point::new(ox, oy);
            let t_max = 6.0;
            let t_at = frac * t_max;
            let full = walk(o, d, 0.0, t_max);
            // Cells active at t_at plus every later one; check against the
            // reference definition: cells whose active interval reaches t_at.
            let resumed: Vec<_> = CellWalk::resume(o, d, 0.0, t_at, t_max).map(|c| (c.col, c.row, c.t)).collect();
            let expected: Vec<_> = full
                .iter()
                .copied()
                .filter(|&(c, r, _)| slab_entry(o, d, t_at, t_max, c, r).is_some())
                .collect();
            let mut resumed_sorted = resumed.clone();
            resumed_sorted.sort_by(|a, b| a.2.partial_cmp(&b.2).unwrap().then(a.1.cmp(&b.1)).then(a.0.cmp(&b.0)));
            prop_assert_eq!(&resumed, &resumed_sorted);
            prop_assert_eq!(resumed, expected);
        }

        #[test]
        fn segment_cells_match_slab_reference(ax in coord(), ay in coord(), bx in coord(), by in coord()) {
            let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
            prop_assume!(a != b);
            let got: Vec<_> = CellWalk::segment(a, b).map(|c| (c.col, c.row, c.t)).collect();
            prop_assert_eq!(got, reference(a, b - a, 0.0, 1.0));
        }
    }
}
