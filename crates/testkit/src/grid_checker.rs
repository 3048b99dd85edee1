//! A small exact test checker on a byte grid: [`BruteForceChecker`] (disc of
//! `radius` against closed blocked squares), made fast by a summed-area table
//! that skips the blocked-free pieces of a segment.
//!
//! Shared by the planner integration tests and the planner benchmark; the
//! planners crate's own fast checkers live in its `collision/`.

use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{
    BruteForceChecker, ChangeLog, CollisionChecker, GridCells, GridRevision, inflate_grid,
};

/// Exact disc-footprint checker over a grid, with a summed-area table, and
/// the grid's inflated cells for grid planners.
#[derive(Debug, Clone)]
pub struct GridChecker {
    exact: BruteForceChecker,
    /// `(width + 1) × (height + 1)` prefix counts of blocked cells.
    sat: Vec<u32>,
    radius: Real,
    /// The grid inflated by the radius (SPEC §12), for [`GridCells`].
    inflated: OccupancyGrid,
    /// Never written: the grid does not change; it gives the identity.
    changes: ChangeLog,
}

impl GridChecker {
    /// A checker for a disc of `radius` cells over the blocked cells of `grid`.
    pub fn new(grid: &OccupancyGrid, radius: Real) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut sat = vec![0u32; (w + 1) * (h + 1)];
        for r in 0..h {
            for c in 0..w {
                sat[(r + 1) * (w + 1) + c + 1] =
                    u32::from(grid.is_blocked(c, r)) + sat[r * (w + 1) + c + 1] + sat[(r + 1) * (w + 1) + c]
                        - sat[r * (w + 1) + c];
            }
        }
        let inflated = inflate_grid(grid, radius);
        Self { exact: BruteForceChecker::new(grid.clone(), radius), sat, radius, inflated, changes: ChangeLog::new() }
    }

    /// Blocked cells in columns `c0..=c1`, rows `r0..=r1`.
    fn count(&self, c0: usize, r0: usize, c1: usize, r1: usize) -> u32 {
        let w = self.exact.grid().width() + 1;
        self.sat[(r1 + 1) * w + c1 + 1] + self.sat[r0 * w + c0]
            - self.sat[r0 * w + c1 + 1]
            - self.sat[(r1 + 1) * w + c0]
    }

    /// One piece of a segment: free without looking at cells when its
    /// bounding box (grown by the radius) holds no blocked cell.
    fn piece_free(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        let (w, h) = (self.exact.grid().width(), self.exact.grid().height());
        let col0 = (a.x.min(b.x) - r - 1.0).floor().max(0.0) as usize;
        let row0 = (a.y.min(b.y) - r - 1.0).floor().max(0.0) as usize;
        let col1 = ((a.x.max(b.x) + r).floor() as usize).min(w - 1);
        let row1 = ((a.y.max(b.y) + r).floor() as usize).min(h - 1);
        self.count(col0, row0, col1, row1) == 0 || self.exact.segment_free(a, b)
    }

    /// Whether the disc at `p` stays inside the map.
    fn capsule_inside(&self, p: Point) -> bool {
        let r = self.radius;
        let (w, h) = (self.exact.grid().width() as Real, self.exact.grid().height() as Real);
        p.x - r >= 0.0 && p.y - r >= 0.0 && p.x + r <= w && p.y + r <= h
    }

    fn capsule_free(&self, a: Point, b: Point) -> bool {
        let finite = a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite();
        if !finite || !self.capsule_inside(a) || !self.capsule_inside(b) {
            return false;
        }
        let pieces = ((b - a).norm() / 4.0).ceil().max(1.0) as usize;
        let mut p0 = a;
        for k in 1..=pieces {
            let p1 = if k == pieces { b } else { a + (b - a) * (k as Real / pieces as Real) };
            if !self.piece_free(p0, p1) {
                return false;
            }
            p0 = p1;
        }
        true
    }
}

impl CollisionChecker for GridChecker {
    fn is_free(&self, p: Point) -> bool {
        self.capsule_free(p, p)
    }

    fn resolution(&self) -> Real {
        1.0
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.capsule_free(a, b)
    }

    fn grid_cells(&self) -> Option<&dyn GridCells> {
        Some(self)
    }
}

/// The inflated cells: a square at distance `>= r` from every occupied
/// one keeps the exact disc free on the segments the [`GridCells`]
/// contract names (they run through the interior of free squares).
impl GridCells for GridChecker {
    fn width(&self) -> usize {
        self.inflated.width()
    }

    fn height(&self) -> usize {
        self.inflated.height()
    }

    fn cell_blocked(&self, col: usize, row: usize) -> bool {
        let centre = Point::new(col as Real + 0.5, row as Real + 0.5);
        col >= self.width()
            || row >= self.height()
            || self.inflated.is_blocked(col, row)
            || !self.capsule_inside(centre)
    }

    fn revision(&self) -> GridRevision {
        self.changes.revision()
    }

    fn changes_since(&self, since: GridRevision, changed: &mut dyn FnMut(usize, usize)) -> bool {
        self.changes.changes_since(since, 0, changed)
    }
}
