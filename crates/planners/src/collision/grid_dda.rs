//! The grid traversal checker: an exact closed-square segment walk over an
//! *inflated* occupancy grid, stored as two bit planes.
//!
//! A segment is blocked when it touches (corner included) the closed square
//! of an inflated cell, or when the robot's disc would leave the map's
//! extent. The walk steps along the segment's *minor* axis one strip at a
//! time (Amanatides–Woo with strips instead of single cells): inside a strip
//! `[k, k+1]` the segment covers one interval of the major axis, and all the
//! cells of that interval are tested at once with a word mask on the bit
//! plane whose bits run along the major axis (row-major for shallow
//! segments, column-major for steep ones). A 50-cell segment costs at most
//! ~36 strip steps (|minor extent| + 1), each one or two 64-bit loads.
//! A coarse level (one bit per 4×4 block) is walked the same way: a segment
//! that touches no blocked block is free after ~10 strip steps, and a coarse
//! strip that meets a blocked block has its 4 fine strips walked cell by
//! cell before the coarse walk goes on (stopping at the first blocked cell).
//! (4×4 measured fewer instructions per planner call than 8×8 or 16×16 on
//! scenario A's map: blocked blocks are rarer false alarms.)
//!
//! At radius 0 over the raw grid it is exact: it agrees with
//! [`crate::collision::BruteForceChecker`] at radius 0, ties included for
//! integer and dyadic endpoints (every crossing is computed as
//! `p + ((k − p_u)·dv)/du`, which is exact whenever the true value is an
//! integer). At radius `r > 0` over a grid inflated with the rule of
//! [`inflate_grid`] it is conservative: whenever the exact capsule is blocked,
//! some point `p` of the segment lies within `r` of an occupied square `S`,
//! and the cell containing `p` nearest to `S` is strictly closer than `p`, so
//! it is inflated and the segment touches it.

use indoorsim_core::inflation::inflate_grid;
use indoorsim_core::{Occupancy, Point, Real};

use crate::collision::error::{CollisionError, non_negative};
use crate::collision::{BlockedBits, ChangeLog, CollisionChecker, GridCells, GridRevision};

/// Side of the coarse blocks, cells (a power of two, so scaling is exact;
/// see the module docs for the choice).
const BLOCK: usize = 4;

/// A bit per cell, `lines` lines of `len` bits each.
#[derive(Debug, Clone, PartialEq)]
struct BitPlane {
    words_per_line: usize,
    words: Vec<u64>,
}

impl BitPlane {
    fn new(lines: usize, len: usize) -> Self {
        let words_per_line = len.div_ceil(64);
        Self { words_per_line, words: vec![0; words_per_line * lines] }
    }

    #[inline]
    fn set(&mut self, line: usize, i: usize, value: bool) {
        let word = &mut self.words[line * self.words_per_line + (i >> 6)];
        let bit = 1u64 << (i & 63);
        if value {
            *word |= bit;
        } else {
            *word &= !bit;
        }
    }

    #[inline]
    fn get(&self, line: usize, i: usize) -> bool {
        self.words[line * self.words_per_line + (i >> 6)] >> (i & 63) & 1 == 1
    }

    /// Whether any bit `lo..=hi` of `line` is set (`lo <= hi < len`).
    #[inline(always)]
    fn any(&self, line: usize, lo: usize, hi: usize) -> bool {
        let words = &self.words[line * self.words_per_line..(line + 1) * self.words_per_line];
        let (w0, w1) = (lo >> 6, hi >> 6);
        let first = !0u64 << (lo & 63);
        let last = !0u64 >> (63 - (hi & 63));
        if w0 == w1 {
            return words[w0] & first & last != 0;
        }
        words[w0] & first != 0 || words[w0 + 1..w1].iter().any(|&w| w != 0) || words[w1] & last != 0
    }
}

/// The grid traversal checker (module docs): a disc robot of `radius` cells
/// over an inflated occupancy grid.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::collision::{CollisionChecker, GridDda};
/// let raw = OccupancyGrid::from_ascii("......\n..#...\n......\n......").unwrap();
/// let exact = GridDda::new(&raw, 0.0).unwrap();
/// // Touching the blocked square's corner (3, 2) is blocked.
/// assert!(!exact.segment_free(Point::new(2.0, 3.0), Point::new(4.0, 1.0)));
/// assert!(exact.segment_free(Point::new(0.5, 3.5), Point::new(5.5, 3.5)));
/// // Radius 1: built from the raw grid, inflated inside.
/// let robot = GridDda::from_raw(&raw, 1.0).unwrap();
/// assert!(!robot.segment_free(Point::new(1.5, 3.0), Point::new(4.5, 3.0)));
/// ```
#[derive(Debug, Clone)]
pub struct GridDda {
    width: usize,
    height: usize,
    radius: Real,
    /// Row-major: line = row, bit = column (for shallow segments).
    rows: BitPlane,
    /// Column-major: line = column, bit = row (for steep segments).
    cols: BitPlane,
    /// Coarse level: one bit per `BLOCK × BLOCK` block, set when any of its
    /// cells is; row-major and column-major like the fine planes.
    coarse_rows: BitPlane,
    coarse_cols: BitPlane,
    /// The cells [`GridDda::mark_blocked`] changed, for [`GridCells`].
    changes: ChangeLog,
}

impl PartialEq for GridDda {
    /// The same map and radius (the change log is history, not state).
    fn eq(&self, other: &Self) -> bool {
        (self.width, self.height, self.radius) == (other.width, other.height, other.radius)
            && (&self.rows, &self.cols, &self.coarse_rows, &self.coarse_cols)
                == (&other.rows, &other.cols, &other.coarse_rows, &other.coarse_cols)
    }
}

impl GridDda {
    /// A checker over `inflated` (already inflated by `radius`, e.g. the
    /// local map's inflated view) for a disc of `radius` cells. The radius is
    /// used for the map-extent test.
    ///
    /// Fails when `radius` is negative or not finite.
    pub fn new(inflated: &impl Occupancy, radius: Real) -> Result<Self, CollisionError> {
        let mut checker = Self::empty(inflated.width(), inflated.height(), radius)?;
        for row in 0..checker.height {
            for col in 0..checker.width {
                if inflated.is_blocked(col, row) {
                    checker.set_cell(col, row, true);
                }
            }
        }
        Ok(checker)
    }

    /// A checker over an all-free `width × height` map (a mission's local
    /// map before the first scan) for a disc of `radius` cells, without
    /// reading any cells.
    ///
    /// Fails when `radius` is negative or not finite.
    pub fn empty(width: usize, height: usize, radius: Real) -> Result<Self, CollisionError> {
        let radius = non_negative("robot_radius", radius)?;
        Ok(Self {
            width,
            height,
            radius,
            rows: BitPlane::new(height, width),
            cols: BitPlane::new(width, height),
            coarse_rows: BitPlane::new(height.div_ceil(BLOCK), width.div_ceil(BLOCK)),
            coarse_cols: BitPlane::new(width.div_ceil(BLOCK), height.div_ceil(BLOCK)),
            changes: ChangeLog::new(),
        })
    }

    /// A checker over the raw grid `raw`, inflated here by `radius` with
    /// [`inflate_grid`]'s rule.
    pub fn from_raw(raw: &impl Occupancy, radius: Real) -> Result<Self, CollisionError> {
        let radius = non_negative("robot_radius", radius)?;
        Self::new(&inflate_grid(raw, radius), radius)
    }

    /// The robot radius, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Whether inflated cell `(col, row)` is blocked (cells outside the grid are).
    pub fn is_cell_blocked(&self, col: i64, row: i64) -> bool {
        if col < 0 || row < 0 || col as usize >= self.width || row as usize >= self.height {
            return true;
        }
        self.rows.get(row as usize, col as usize)
    }

    fn set_cell(&mut self, col: usize, row: usize, value: bool) {
        self.rows.set(row, col, value);
        self.cols.set(col, row, value);
        let (bc, br) = (col / BLOCK, row / BLOCK);
        let block = value || {
            let (c0, c1) = (bc * BLOCK, ((bc + 1) * BLOCK).min(self.width) - 1);
            (br * BLOCK..((br + 1) * BLOCK).min(self.height)).any(|r| self.rows.any(r, c0, c1))
        };
        self.coarse_rows.set(br, bc, block);
        self.coarse_cols.set(bc, br, block);
    }

    /// Incremental update from an inflated view maintained elsewhere: the
    /// cells `(col, row)` of `inflated_cells` became blocked there (the
    /// local map lists them after each sensing step). Cells outside the grid
    /// are ignored. Cells that were free are recorded for
    /// [`GridCells::changes_since`].
    pub fn mark_blocked(&mut self, inflated_cells: &[(usize, usize)]) {
        for &(col, row) in inflated_cells {
            if col < self.width && row < self.height && !self.rows.get(row, col) {
                self.set_cell(col, row, true);
                self.changes.record(col, row);
            }
        }
    }

    /// Incremental update in both directions (a log-odds local map frees
    /// cells too): each cell `(col, row)` of `cells` takes its state in
    /// `inflated`. Cells outside the grid are ignored; cells whose state
    /// changed are recorded for [`GridCells::changes_since`].
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// use indoorsim_planners::collision::{CollisionChecker, GridDda};
    /// let mut grid = OccupancyGrid::from_ascii("......\n..#...\n......").unwrap();
    /// let mut checker = GridDda::new(&grid, 0.0).unwrap();
    /// let (a, b) = (Point::new(0.5, 1.5), Point::new(5.5, 1.5));
    /// assert!(!checker.segment_free(a, b));
    /// grid.cells_mut()[6 + 2] = 0;
    /// checker.sync_cells(&[(2, 1)], &grid);
    /// assert!(checker.segment_free(a, b));
    /// ```
    pub fn sync_cells(&mut self, cells: &[(usize, usize)], inflated: &impl Occupancy) {
        for &(col, row) in cells {
            if col < self.width && row < self.height {
                let blocked = inflated.is_blocked(col, row);
                if blocked != self.rows.get(row, col) {
                    self.set_cell(col, row, blocked);
                    self.changes.record(col, row);
                }
            }
        }
    }

    /// Whether the disc of `radius` centred anywhere on `a → b` stays inside
    /// `[0, width] × [0, height]` (NaN is outside).
    #[inline]
    fn inside(&self, p: Point) -> bool {
        let r = self.radius;
        p.x - r >= 0.0 && p.y - r >= 0.0 && p.x + r <= self.width as Real && p.y + r <= self.height as Real
    }
}

/// `floor(x)` for a finite `x` of magnitude below 2⁶³, without a libm call
/// (baseline x86-64 has no rounding instruction; truncation is one).
#[inline]
fn floor_i64(x: Real) -> i64 {
    let t = x as i64;
    if (t as Real) > x { t - 1 } else { t }
}

/// `ceil(x)` for a finite `x` of magnitude below 2⁶³ (see [`floor_i64`]).
#[inline]
fn ceil_i64(x: Real) -> i64 {
    let t = x as i64;
    if (t as Real) < x { t + 1 } else { t }
}

/// Walks the strips `[k, k+1]` of the minor axis `u` that the segment
/// `(au, av) → (bu, bv)` crosses, for `k` in `lines_in` only, and calls
/// `hit(k, c0, c1)` with the interval `c0..=c1` of major-axis cells the
/// segment covers in strip `k` (closed squares: touching counts). Stops and
/// returns `true` at the first call that returns `true`. Both ends lie in
/// `[0, lines] × [0, len]`.
#[inline(always)]
fn walk_strips(
    lines: usize,
    len: usize,
    a: (Real, Real),
    b: (Real, Real),
    lines_in: (usize, usize),
    mut hit: impl FnMut(usize, usize, usize) -> bool,
) -> bool {
    // Selects rather than branches throughout: the direction of a segment
    // and which strip is its last are data-dependent, and mispredicted
    // branches cost more here than the arithmetic of both sides.
    let swap = b.0 < a.0;
    let (pu, pv) = (if swap { b.0 } else { a.0 }, if swap { b.1 } else { a.1 });
    let (qu, qv) = (if swap { a.0 } else { b.0 }, if swap { a.1 } else { b.1 });
    let (du, dv) = (qu - pu, qv - pv);
    let first = ((ceil_i64(pu) - 1).max(0) as usize).max(lines_in.0);
    let last = (floor_i64(qu).max(0) as usize).min(lines - 1).min(lines_in.1);
    let max_cell = len as i64 - 1;
    // The crossing computed at the top of one strip is the bottom of the
    // next: carry it instead of dividing again (same formula, same bits).
    let mut carried = (Real::NAN, 0.0);
    for line in first..=last {
        let lo = (line as Real).max(pu);
        let hi = ((line + 1) as Real).min(qu);
        let v0 = if lo <= pu {
            pv
        } else if lo == carried.0 {
            carried.1
        } else {
            pv + ((lo - pu) * dv) / du
        };
        let at_end = hi >= qu;
        let crossing = pv + ((hi - pu) * dv) / du;
        let v1 = if at_end { qv } else { crossing };
        carried = (if at_end { Real::NAN } else { hi }, v1);
        // `minsd`/`maxsd` (operands never NaN: the ends are checked finite).
        let vlo = if v1 < v0 { v1 } else { v0 };
        let vhi = if v0 < v1 { v1 } else { v0 };
        let c0 = (ceil_i64(vlo) - 1).max(0);
        let c1 = floor_i64(vhi).min(max_cell);
        if c0 <= c1 && hit(line, c0 as usize, c1 as usize) {
            return true;
        }
    }
    false
}

/// Whether the segment `a → b` (coordinates `(u, v)`, `u` the minor axis)
/// touches a set bit of `fine` (`lines × len` cells), walking `coarse`
/// (`BLOCK`-times smaller, same orientation) first and descending into the
/// fine strips of each coarse strip that meets a blocked block. Exact: the
/// cells a fine strip touches lie in blocks its coarse strip touches, and
/// scaling by a power of two keeps every crossing's bits.
#[inline]
fn blocked(fine: &BitPlane, coarse: &BitPlane, lines: usize, len: usize, a: (Real, Real), b: (Real, Real)) -> bool {
    let s = BLOCK as Real;
    let (ca, cb) = ((a.0 / s, a.1 / s), (b.0 / s, b.1 / s));
    let (coarse_lines, coarse_len) = (lines.div_ceil(BLOCK), len.div_ceil(BLOCK));
    walk_strips(coarse_lines, coarse_len, ca, cb, (0, usize::MAX), |j, b0, b1| {
        coarse.any(j, b0, b1)
            && walk_strips(lines, len, a, b, (j * BLOCK, j * BLOCK + BLOCK - 1), |k, c0, c1| fine.any(k, c0, c1))
    })
}

impl GridCells for GridDda {
    fn width(&self) -> usize {
        self.width
    }

    fn height(&self) -> usize {
        self.height
    }

    /// The inflated cell, or a centre whose disc leaves the map: then the
    /// segments between free centres that [`GridCells`] promises are free
    /// here (they touch only the closed squares of their free cells, and
    /// the extent is convex).
    fn cell_blocked(&self, col: usize, row: usize) -> bool {
        col >= self.width
            || row >= self.height
            || self.rows.get(row, col)
            || !self.inside(Point::new(col as Real + 0.5, row as Real + 0.5))
    }

    fn revision(&self) -> GridRevision {
        self.changes.revision()
    }

    /// The row-major plane, with the extent rule as the column and row
    /// ranges whose centres keep the disc on the map (the test is separable).
    fn blocked_bits(&self) -> Option<BlockedBits<'_>> {
        let r = self.radius;
        // `inside`'s test on one axis, at the centre of cell `i`.
        let span = |n: usize| {
            let ok = |i: usize| {
                let x = i as Real + 0.5;
                x - r >= 0.0 && x + r <= n as Real
            };
            let lo = (0..n).find(|&i| ok(i)).unwrap_or(n);
            lo..(lo..n).rev().find(|&i| ok(i)).map_or(lo, |hi| hi + 1)
        };
        let (cols, rows) = (span(self.width), span(self.height));
        Some(BlockedBits { words: &self.rows.words, words_per_row: self.rows.words_per_line, cols, rows })
    }

    fn changes_since(&self, since: GridRevision, changed: &mut dyn FnMut(usize, usize)) -> bool {
        self.changes.changes_since(since, 0, changed)
    }
}

impl CollisionChecker for GridDda {
    fn is_free(&self, p: Point) -> bool {
        self.segment_free(p, p)
    }

    fn grid_cells(&self) -> Option<&dyn GridCells> {
        Some(self)
    }

    fn resolution(&self) -> Real {
        1.0
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        if !self.inside(a) || !self.inside(b) || self.width == 0 || self.height == 0 {
            return false;
        }
        let shallow = (b.x - a.x).abs() >= (b.y - a.y).abs();
        if shallow {
            !blocked(&self.rows, &self.coarse_rows, self.height, self.width, (a.y, a.x), (b.y, b.x))
        } else {
            !blocked(&self.cols, &self.coarse_cols, self.width, self.height, (a.x, a.y), (b.x, b.y))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use indoorsim_core::OccupancyGrid;
    use proptest::prelude::*;

    fn grid() -> OccupancyGrid {
        OccupancyGrid::from_ascii(
            "......
             ..#...
             ......
             ......",
        )
        .unwrap()
    }

    #[test]
    fn segment_touching_corner_is_blocked() {
        let checker = GridDda::new(&grid(), 0.0).unwrap();
        assert!(!checker.segment_free(Point::new(2.0, 3.0), Point::new(4.0, 1.0)));
        assert!(checker.segment_free(Point::new(2.0, 3.5), Point::new(4.5, 1.0)));
        // Along the square's bottom edge and ending on its top-left corner.
        assert!(!checker.segment_free(Point::new(0.5, 2.0), Point::new(5.5, 2.0)));
        assert!(!checker.segment_free(Point::new(0.0, 0.0), Point::new(2.0, 1.0)));
        assert!(checker.segment_free(Point::new(0.0, 0.0), Point::new(1.99, 1.0)));
    }

    #[test]
    fn map_border_is_free_at_radius_zero_and_outside_is_blocked() {
        let checker = GridDda::new(&grid(), 0.0).unwrap();
        assert!(checker.segment_free(Point::new(0.0, 0.0), Point::new(0.0, 4.0)));
        assert!(checker.segment_free(Point::new(0.0, 4.0), Point::new(6.0, 4.0)));
        assert!(!checker.segment_free(Point::new(-0.1, 3.0), Point::new(1.0, 3.0)));
        assert!(!checker.is_free(Point::new(6.5, 3.0)));
        assert!(!checker.is_free(Point::new(Real::NAN, 3.0)));
    }

    #[test]
    fn radius_keeps_the_disc_inside_the_map() {
        let checker = GridDda::from_raw(&OccupancyGrid::new_free(10, 10), 1.5).unwrap();
        assert!(checker.is_free(Point::new(1.5, 1.5)));
        assert!(!checker.is_free(Point::new(1.4, 5.0)));
        assert!(!checker.segment_free(Point::new(5.0, 5.0), Point::new(5.0, 8.6)));
    }

    #[test]
    fn negative_or_nan_radius_is_an_error() {
        assert!(matches!(GridDda::new(&grid(), -1.0), Err(CollisionError::InvalidParameter { .. })));
        assert!(GridDda::from_raw(&grid(), Real::NAN).is_err());
    }

    #[test]
    fn incremental_update_matches_full_build() {
        let raw = grid();
        let inflated = inflate_grid(&raw, 1.0);
        let newly_inflated: Vec<(usize, usize)> =
            (0..6).flat_map(|c| (0..4).map(move |r| (c, r))).filter(|&(c, r)| inflated.is_blocked(c, r)).collect();
        let mut incremental = GridDda::empty(6, 4, 1.0).unwrap();
        incremental.mark_blocked(&newly_inflated);
        incremental.mark_blocked(&[(99, 0)]);
        assert_eq!(incremental, GridDda::from_raw(&raw, 1.0).unwrap());
    }

    #[test]
    fn blocked_bits_answer_as_cell_blocked_and_logged_changes_are_new_cells() {
        for radius in [0.0, 0.5, 1.0, 2.5] {
            let mut checker = GridDda::from_raw(&grid(), radius).unwrap();
            let mark = checker.revision();
            checker.mark_blocked(&[(0, 0), (0, 0), (5, 3), (40, 1)]);
            let bits = checker.blocked_bits().unwrap();
            for (c, r) in (0..8).flat_map(|c| (0..6).map(move |r| (c, r))) {
                assert_eq!(bits.is_blocked(c, r), checker.cell_blocked(c, r), "r {radius} cell ({c}, {r})");
            }
            let mut changed = Vec::new();
            assert!(checker.changes_since(mark, &mut |c, r| changed.push((c, r))));
            let fresh: Vec<_> = [(0, 0), (5, 3)]
                .into_iter()
                .filter(|&(c, r)| !inflate_grid(&grid(), radius).is_blocked(c, r))
                .collect();
            assert_eq!(changed, fresh, "r {radius}");
        }
    }

    #[test]
    fn bit_plane_range_queries_cross_words() {
        let mut plane = BitPlane::new(2, 200);
        plane.set(1, 130, true);
        assert!(plane.any(1, 0, 199));
        assert!(plane.any(1, 130, 130));
        assert!(!plane.any(1, 0, 129));
        assert!(!plane.any(1, 131, 199));
        assert!(!plane.any(0, 0, 199));
        assert!(plane.any(1, 64, 191));
    }

    /// A random grid (about `density` occupied) with its size.
    fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
        (3usize..14, 3usize..14, 0.05f64..0.4).prop_flat_map(|(w, h, density)| {
            proptest::collection::vec(proptest::bool::weighted(density), w * h).prop_map(move |cells| {
                OccupancyGrid::from_cells(w, h, cells.into_iter().map(u8::from).collect()).unwrap()
            })
        })
    }

    /// Segment end points favouring the tie cases: integer, axis-aligned,
    /// through lattice corners, and generic; some leave the map.
    fn segment(w: usize, h: usize) -> impl Strategy<Value = (Point, Point)> {
        let (wf, hf) = (w as Real, h as Real);
        let int = move || (0..=w as i64 + 1, 0..=h as i64 + 1).prop_map(|(x, y)| Point::new(x as Real, y as Real));
        prop_oneof![
            (int(), int()),
            (int(), 0..=w as i64).prop_map(|(a, x)| (a, Point::new(x as Real, a.y))),
            (int(), 0..=h as i64).prop_map(|(a, y)| (a, Point::new(a.x, y as Real))),
            // Through a lattice corner, symmetric quarter-integer offsets.
            (int(), -8i64..=8, -8i64..=8).prop_map(|(k, dx, dy)| {
                let d = Point::new(dx as Real * 0.25, dy as Real * 0.25);
                (Point::new(k.x - d.x, k.y - d.y), Point::new(k.x + d.x, k.y + d.y))
            }),
            (-0.5..wf + 0.5, -0.5..hf + 0.5, -0.5..wf + 0.5, -0.5..hf + 0.5)
                .prop_map(|(ax, ay, bx, by)| (Point::new(ax, ay), Point::new(bx, by))),
        ]
    }

    fn case() -> impl Strategy<Value = (OccupancyGrid, Point, Point)> {
        random_grid().prop_flat_map(|g| {
            let (w, h) = (g.width(), g.height());
            (Just(g), segment(w, h)).prop_map(|(g, (a, b))| (g, a, b))
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        #[test]
        fn radius_zero_agrees_with_brute_force((grid, a, b) in case()) {
            let fast = GridDda::new(&grid, 0.0).unwrap();
            let reference = BruteForceChecker::new(grid, 0.0);
            prop_assert_eq!(fast.segment_free(a, b), reference.segment_free(a, b), "{:?} -> {:?}", a, b);
            prop_assert_eq!(fast.is_free(a), reference.is_free(a));
        }

        #[test]
        fn positive_radius_is_conservative((grid, a, b) in case(), radius in prop_oneof![Just(1.0), Just(3.0), 0.1f64..3.5]) {
            let fast = GridDda::from_raw(&grid, radius).unwrap();
            let reference = BruteForceChecker::new(grid, radius);
            if fast.segment_free(a, b) {
                prop_assert!(reference.segment_free(a, b), "free in the grid, blocked exactly: {:?} -> {:?} r {}", a, b, radius);
            }
        }
    }
}
