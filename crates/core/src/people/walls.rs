//! The walls people keep away from: per cell, the nearest blocked square of
//! the ground truth, computed once per map, so the wall repulsion of the
//! social force model costs nine square distances per person and step.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::grid::Occupancy;
use crate::math::{Point, Real};

/// No blocked square within the cutoff.
const NONE: u32 = u32::MAX;

/// Nearest blocked squares of a static grid, up to a cutoff distance.
///
/// Each cell stores the blocked cell whose centre is nearest to its own
/// centre (a multi-source Dijkstra over the 8-neighbourhood, as in
/// Danielsson's vector propagation). A query at a point compares the stored
/// squares of its cell and the 8 neighbours and returns the exact nearest
/// point among them.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point, people::WallField};
/// let grid = OccupancyGrid::from_ascii("#.....\n......").unwrap();
/// let walls = WallField::new(&grid, 10.0);
/// assert_eq!(walls.nearest(Point::new(3.5, 0.5)), Some(Point::new(1.0, 0.5)));
/// assert_eq!(walls.nearest(Point::new(3.5, 1.8)), Some(Point::new(1.0, 1.0)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WallField {
    width: usize,
    height: usize,
    /// Per cell (row-major), the index of the nearest blocked cell or [`NONE`].
    site: Vec<u32>,
    /// Per cell (row-major), whether it or one of its 8 neighbours stores a
    /// blocked cell: elsewhere a query finds nothing with one look-up.
    near: Vec<bool>,
}

impl WallField {
    /// Indexes the blocked cells of `grid` for points within `cutoff` cells
    /// (farther cells store nothing).
    pub fn new<O: Occupancy + ?Sized>(grid: &O, cutoff: Real) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut site = vec![NONE; w * h];
        let mut best = vec![u64::MAX; w * h];
        let mut queue = BinaryHeap::new();
        for r in 0..h {
            for c in 0..w {
                if grid.is_blocked(c, r) {
                    let i = r * w + c;
                    site[i] = i as u32;
                    best[i] = 0;
                    queue.push(Reverse((0u64, i)));
                }
            }
        }
        let reach = (cutoff.max(0.0) + 2.0).min(1e6);
        let limit = (reach * reach).ceil() as u64;
        while let Some(Reverse((d, i))) = queue.pop() {
            if d > best[i] {
                continue;
            }
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            let s = site[i] as usize;
            let (sc, sr) = ((s % w) as i64, (s / w) as i64);
            for (dc, dr) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= w as i64 || nr >= h as i64 {
                    continue;
                }
                let n = nr as usize * w + nc as usize;
                let nd = ((nc - sc).pow(2) + (nr - sr).pow(2)) as u64;
                if nd < best[n] && nd <= limit {
                    best[n] = nd;
                    site[n] = s as u32;
                    queue.push(Reverse((nd, n)));
                }
            }
        }
        let mut near = vec![false; w * h];
        for r in 0..h {
            for c in 0..w {
                if site[r * w + c] != NONE {
                    for nr in r.saturating_sub(1)..(r + 2).min(h) {
                        near[nr * w + c.saturating_sub(1)..nr * w + (c + 2).min(w)].fill(true);
                    }
                }
            }
        }
        Self { width: w, height: h, site, near }
    }

    /// The nearest point of a blocked square to `p` (cells), or `None` when
    /// `p` is outside the map or no blocked square is within the cutoff.
    pub fn nearest(&self, p: Point) -> Option<Point> {
        if !(p.x >= 0.0 && p.y >= 0.0) {
            return None;
        }
        let (c, r) = (p.x as usize, p.y as usize);
        if c >= self.width || r >= self.height || !self.near[r * self.width + c] {
            return None;
        }
        let mut best: Option<(Real, Point)> = None;
        for nr in r.saturating_sub(1)..(r + 2).min(self.height) {
            for nc in c.saturating_sub(1)..(c + 2).min(self.width) {
                let s = self.site[nr * self.width + nc];
                if s == NONE {
                    continue;
                }
                let (sc, sr) = ((s as usize % self.width) as Real, (s as usize / self.width) as Real);
                let q = Point::new(p.x.clamp(sc, sc + 1.0), p.y.clamp(sr, sr + 1.0));
                let d = (p - q).norm_squared();
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, q));
                }
            }
        }
        best.map(|(_, q)| q)
    }

    /// Whether a disc of `radius` at `p` lies inside the map and clear of
    /// every blocked square (for a `radius` within the field's cutoff).
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Point, people::WallField};
    /// let walls = WallField::new(&OccupancyGrid::from_ascii("#.....\n......").unwrap(), 10.0);
    /// assert!(walls.disc_clear(Point::new(3.0, 1.0), 0.9));
    /// assert!(!walls.disc_clear(Point::new(1.5, 1.0), 0.9)); // touches the wall
    /// assert!(!walls.disc_clear(Point::new(5.5, 1.0), 0.9)); // crosses the map's edge
    /// ```
    pub fn disc_clear(&self, p: Point, radius: Real) -> bool {
        let (w, h) = (self.width as Real, self.height as Real);
        let inside = p.x >= radius && p.y >= radius && p.x + radius <= w && p.y + radius <= h;
        inside && self.nearest(p).is_none_or(|q| (p - q).norm() > radius)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::grid::OccupancyGrid;

    /// The nearest point of any blocked square, by brute force.
    fn brute_nearest(grid: &OccupancyGrid, p: Point) -> Option<Real> {
        let mut best: Option<Real> = None;
        for r in 0..grid.height() {
            for c in 0..grid.width() {
                if grid.is_blocked(c, r) {
                    let (x0, y0) = (c as Real, r as Real);
                    let q = Point::new(p.x.clamp(x0, x0 + 1.0), p.y.clamp(y0, y0 + 1.0));
                    let d = (p - q).norm();
                    best = Some(best.map_or(d, |b: Real| b.min(d)));
                }
            }
        }
        best
    }

    proptest! {
        #[test]
        fn nearest_matches_brute_force_within_the_cutoff(
            cells in proptest::collection::vec(proptest::bool::weighted(0.08), 24 * 16),
            x in 0.0..24.0f64,
            y in 0.0..16.0f64,
        ) {
            let mut grid = OccupancyGrid::new_free(24, 16);
            for (i, blocked) in cells.iter().enumerate() {
                grid.cells_mut()[i] = u8::from(*blocked);
            }
            let walls = WallField::new(&grid, 6.0);
            let p = Point::new(x, y);
            let exact = brute_nearest(&grid, p);
            let found = walls.nearest(p).map(|q| (p - q).norm());
            match (exact, found) {
                (Some(e), Some(f)) => prop_assert!((e - f).abs() < 1e-9 || e > 6.0, "{e} vs {f}"),
                (Some(e), None) => prop_assert!(e > 6.0, "missed a wall at {e}"),
                (None, f) => prop_assert_eq!(f, None),
            }
        }
    }
}
