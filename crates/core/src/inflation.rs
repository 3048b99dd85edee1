//! The inflation rule of SPEC §12, in one place: a cell is *inflated* for a
//! robot radius `r` when its closed square lies within distance `< r` of an
//! occupied square (every cell inflates itself, so `r = 0` inflates nothing
//! else). The local map's inflated view, the planners' grid checker and the
//! optimal-path yardstick all use this stencil.
//!
//! Two unit squares `dc` columns and `dr` rows apart have per-axis gaps
//! `max(0, |dc| − 1)` and `max(0, |dr| − 1)`; their distance is the hypot of
//! the gaps, compared squared (exact for integer gaps).
//!
//! **Why strict `<` is still conservative.** A point check against the closed
//! squares of the inflated view must never miss a pose where the robot's disc
//! touches an occupied square `S`, i.e. `dist(p, S) ≤ r`. Take such a `p`
//! outside `S`, with per-axis gaps `gx, gy` to `S` (`gx² + gy² ≤ r²`, not
//! both 0). In every axis with a positive gap, `p` lies in (or on the border
//! of) a cell one step nearer to `S`, whose gap in that axis is strictly less
//! than `p`'s (for an integer coordinate, take the cell on the `S` side of
//! the shared border; the closed squares both contain `p`). In an axis with
//! zero gap, some cell containing `p` overlaps `S`'s range. That closed cell
//! contains `p` and lies at a distance `< dist(p, S) ≤ r` from `S`, so it is
//! inflated and the point check reports `p` blocked. With `≤ r` instead, a
//! ring of cells exactly `r` away would be blocked needlessly (for `r = 1`,
//! every cell two steps from a wall).

use crate::grid::{CellState, Occupancy, OccupancyGrid};
use crate::math::Real;

/// The cells an occupied cell inflates, as row spans around it.
///
/// ```
/// use indoorsim_core::inflation::InflationStencil;
/// // r = 1: the 3 × 3 block (cells two steps away are exactly 1 away, not < 1).
/// assert_eq!(InflationStencil::new(1.0, 100).spans(), &[(-1, 1), (0, 1), (1, 1)]);
/// assert_eq!(InflationStencil::new(0.0, 100).spans(), &[(0, 0)]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InflationStencil {
    /// Per row offset `dr`, the half width `k` of the column offsets `-k..=k`.
    spans: Vec<(isize, isize)>,
}

impl InflationStencil {
    /// The stencil for `radius` cells, offsets capped at `max_extent` cells
    /// (nothing farther fits in a map of that size). A negative or NaN
    /// radius inflates nothing but the cell itself.
    pub fn new(radius: Real, max_extent: usize) -> Self {
        let radius = if radius > 0.0 { radius } else { 0.0 };
        let gap = |k: isize| (k.abs() - 1).max(0) as Real;
        let r2 = radius * radius;
        let extent = (radius.ceil() + 1.0).min(max_extent as Real) as isize;
        let mut spans = Vec::new();
        for dr in -extent..=extent {
            let gy = gap(dr);
            if gy * gy >= r2 && dr != 0 {
                continue;
            }
            let mut half = 0;
            while half < extent && gap(half + 1).powi(2) + gy * gy < r2 {
                half += 1;
            }
            spans.push((dr, half));
        }
        Self { spans }
    }

    /// Row spans `(dr, k)`: the cells `(col + dc, row + dr)` for
    /// `dc in -k..=k` are inflated by the cell `(col, row)`. Sorted by `dr`.
    pub fn spans(&self) -> &[(isize, isize)] {
        &self.spans
    }

    /// Calls `f(row, cols)` for every row span that the cell `(col, row)`
    /// inflates inside a `width × height` grid, `cols` clipped to the grid.
    #[inline]
    pub fn for_each_span(
        &self,
        col: usize,
        row: usize,
        width: usize,
        height: usize,
        mut f: impl FnMut(usize, std::ops::RangeInclusive<usize>),
    ) {
        let (width, height) = (width as isize, height as isize);
        for &(dr, half) in &self.spans {
            let r = row as isize + dr;
            if r < 0 || r >= height {
                continue;
            }
            let lo = (col as isize - half).max(0) as usize;
            let hi = (col as isize + half).min(width - 1) as usize;
            f(r as usize, lo..=hi);
        }
    }
}

/// Inflates the blocked cells of `raw` (occupied or unknown) by `radius`
/// cells with the rule of this module: the result is occupied where a cell
/// is blocked in `raw` or within `< radius` of a blocked square, free
/// elsewhere. A negative or NaN radius inflates nothing.
///
/// ```
/// use indoorsim_core::{Occupancy, OccupancyGrid};
/// use indoorsim_core::inflation::inflate_grid;
/// let raw = OccupancyGrid::from_ascii(".....\n.....\n..#..\n.....\n.....").unwrap();
/// let inflated = inflate_grid(&raw, 1.0);
/// assert!(inflated.is_blocked(1, 1)); // diagonal neighbour: distance 0 (shared corner)
/// assert!(!inflated.is_blocked(0, 2)); // two columns away: distance 1, not < 1
/// ```
pub fn inflate_grid(raw: &impl Occupancy, radius: Real) -> OccupancyGrid {
    let (w, h) = (raw.width(), raw.height());
    let stencil = InflationStencil::new(radius, w.max(h));
    let mut out = OccupancyGrid::new_free(w, h);
    let cells = out.cells_mut();
    for row in 0..h {
        for col in 0..w {
            if raw.is_blocked(col, row) {
                stencil.for_each_span(col, row, w, h, |r, cols| {
                    cells[r * w + cols.start()..=r * w + cols.end()].fill(CellState::Occupied as u8);
                });
            }
        }
    }
    out
}

/// Squared distance between the closed squares of cells `a` and `b`, as a
/// general box–box distance (independent of the stencil's gap formula, for
/// tests). Squared so the comparison with `r²` is exact for integer gaps
/// (`hypot` rounds `√2` to exactly `SQRT_2`, although the true `√2` is below it).
#[cfg(test)]
pub(crate) fn square_distance_squared(a: (usize, usize), b: (usize, usize)) -> Real {
    let (ax0, ay0, bx0, by0) = (a.0 as Real, a.1 as Real, b.0 as Real, b.1 as Real);
    let dx = (bx0 - (ax0 + 1.0)).max(ax0 - (bx0 + 1.0)).max(0.0);
    let dy = (by0 - (ay0 + 1.0)).max(ay0 - (by0 + 1.0)).max(0.0);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
        (1usize..14, 1usize..14).prop_flat_map(|(w, h)| {
            prop::collection::vec(prop_oneof![6 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8)], w * h)
                .prop_map(move |cells| OccupancyGrid::from_cells(w, h, cells).unwrap())
        })
    }

    proptest! {
        #[test]
        fn inflate_grid_matches_the_box_distance_rule(
            grid in random_grid(),
            r in prop_oneof![Just(0.0), Just(1.0), Just(2.0), Just(3.0), Just(std::f64::consts::SQRT_2), 0.0f64..4.0],
        ) {
            let inflated = inflate_grid(&grid, r);
            for row in 0..grid.height() {
                for col in 0..grid.width() {
                    let expected = (0..grid.height()).any(|br| (0..grid.width()).any(|bc| {
                        grid.is_blocked(bc, br)
                            && ((bc, br) == (col, row) || square_distance_squared((bc, br), (col, row)) < r * r)
                    }));
                    prop_assert_eq!(inflated.is_blocked(col, row), expected, "cell ({}, {}) r {}", col, row, r);
                }
            }
        }
    }

    #[test]
    fn stencil_is_capped_and_handles_bad_radii() {
        assert_eq!(InflationStencil::new(1e12, 3).spans().len(), 7);
        assert_eq!(InflationStencil::new(-1.0, 10).spans(), &[(0, 0)]);
        assert_eq!(InflationStencil::new(Real::NAN, 10).spans(), &[(0, 0)]);
        // A hair over 1 adds the cells two steps away along the axes (and
        // their neighbours at gaps (0, 1)), not the diagonals at gap (1, 1).
        assert_eq!(InflationStencil::new(1.0001, 10).spans(), &[(-2, 1), (-1, 2), (0, 2), (1, 2), (2, 1)]);
    }

    #[test]
    fn spans_are_clipped_to_the_grid() {
        let mut seen = Vec::new();
        InflationStencil::new(1.0, 10).for_each_span(0, 0, 4, 3, |r, cols| seen.push((r, cols)));
        assert_eq!(seen, vec![(0, 0..=1), (1, 0..=1)]);
    }
}
