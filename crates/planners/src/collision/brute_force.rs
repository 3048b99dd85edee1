//! The exact, slow collision checker: analytic distance from the footprint's
//! centre (or swept segment) to every blocked cell square near it.
//!
//! It is the independent reference the fast checkers are tested against, and
//! the exact-footprint check for a start that a newly inflated margin covers
//! (SPEC §12).

use indoorsim_core::{CellState, Occupancy, OccupancyGrid, Point, Real};

use crate::collision::CollisionChecker;

/// Distance from point `p` to the closed axis-aligned box `[min, max]`
/// (0 inside or on the boundary), cells.
///
/// ```
/// use indoorsim_core::Point;
/// use indoorsim_planners::collision::point_box_distance;
/// let d = point_box_distance(Point::new(3.0, 4.0), Point::new(0.0, 0.0), Point::new(0.0, 0.0));
/// assert_eq!(d, 5.0);
/// ```
pub fn point_box_distance(p: Point, min: Point, max: Point) -> Real {
    let dx = (min.x - p.x).max(0.0).max(p.x - max.x);
    let dy = (min.y - p.y).max(0.0).max(p.y - max.y);
    dx.hypot(dy)
}

/// Distance from point `p` to the segment `a → b`, cells.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 == 0.0 { 0.0 } else { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) };
    (a + ab * t - p).norm()
}

/// Whether the segment `a → b` meets the closed box `[min, max]`
/// (Liang–Barsky clipping with closed intervals: touching counts).
pub fn segment_meets_box(a: Point, b: Point, min: Point, max: Point) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (origin, delta, lo, hi) in [(a.x, d.x, min.x, max.x), (a.y, d.y, min.y, max.y)] {
        if delta == 0.0 {
            if origin < lo || origin > hi {
                return false;
            }
        } else {
            let (mut ta, mut tb) = ((lo - origin) / delta, (hi - origin) / delta);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Distance between the segment `a → b` and the closed box `[min, max]`, cells.
///
/// Zero when they meet; otherwise the minimum is attained at an end point of
/// the segment or at a corner of the box (both are convex).
///
/// ```
/// use indoorsim_core::Point;
/// use indoorsim_planners::collision::segment_box_distance;
/// let (min, max) = (Point::new(0.0, 0.0), Point::new(1.0, 1.0));
/// assert_eq!(segment_box_distance(Point::new(-1.0, 2.0), Point::new(2.0, 2.0), min, max), 1.0);
/// assert_eq!(segment_box_distance(Point::new(-1.0, 1.0), Point::new(2.0, 1.0), min, max), 0.0);
/// ```
pub fn segment_box_distance(a: Point, b: Point, min: Point, max: Point) -> Real {
    if segment_meets_box(a, b, min, max) {
        return 0.0;
    }
    let corners = [min, Point::new(max.x, min.y), max, Point::new(min.x, max.y)];
    corners
        .iter()
        .map(|&c| point_segment_distance(c, a, b))
        .fold(point_box_distance(a, min, max).min(point_box_distance(b, min, max)), Real::min)
}

/// Exact checker for a disc footprint of radius `radius` over the blocked
/// cells of a grid: a pose is free when the disc's distance to every blocked
/// closed square is greater than `radius` (touching is blocked; at radius 0 a
/// point on a square's boundary is blocked). Points outside the map's extent
/// are blocked.
///
/// Cost is proportional to the cells in the query's bounding box, so this is
/// for tests and for single exact checks, not for planning.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::collision::{BruteForceChecker, CollisionChecker};
/// let grid = OccupancyGrid::from_ascii("....\n.#..\n....").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// assert!(!checker.segment_free(Point::new(0.5, 0.5), Point::new(3.5, 2.5)));
/// assert!(checker.segment_free(Point::new(0.5, 2.5), Point::new(3.5, 2.5)));
/// ```
#[derive(Debug, Clone)]
pub struct BruteForceChecker {
    grid: OccupancyGrid,
    radius: Real,
}

impl BruteForceChecker {
    /// A checker over the blocked cells of `grid` for a disc of `radius` cells.
    pub fn new(grid: OccupancyGrid, radius: Real) -> Self {
        Self { grid, radius }
    }

    /// The grid checked against.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Marks raw cells `(col, row)` occupied (a sensing step saw them);
    /// cells outside the grid are ignored.
    pub fn mark_occupied(&mut self, cells: &[(usize, usize)]) {
        for &(col, row) in cells {
            if col < self.grid.width() && row < self.grid.height() {
                self.grid.set_state(col, row, CellState::Occupied);
            }
        }
    }

    /// Each cell `(col, row)` of `cells` takes its state in `raw` (cells
    /// can become free again on a log-odds map); cells outside are ignored.
    pub fn sync_cells(&mut self, cells: &[(usize, usize)], raw: &impl Occupancy) {
        for &(col, row) in cells {
            if col < self.grid.width() && row < self.grid.height() {
                let state = if raw.is_blocked(col, row) { CellState::Occupied } else { CellState::Free };
                self.grid.set_state(col, row, state);
            }
        }
    }

    /// Whether the capsule of `radius` around `a → b` stays inside the map
    /// and clear of every blocked square in its bounding box.
    fn capsule_free(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        let (w, h) = (self.grid.width() as Real, self.grid.height() as Real);
        if a.x.min(b.x) - r < 0.0 || a.y.min(b.y) - r < 0.0 || a.x.max(b.x) + r > w || a.y.max(b.y) + r > h {
            return false;
        }
        let col0 = (a.x.min(b.x) - r - 1.0).floor().max(0.0) as usize;
        let row0 = (a.y.min(b.y) - r - 1.0).floor().max(0.0) as usize;
        let col1 = ((a.x.max(b.x) + r).floor() as usize).min(self.grid.width() - 1);
        let row1 = ((a.y.max(b.y) + r).floor() as usize).min(self.grid.height() - 1);
        for row in row0..=row1 {
            for col in col0..=col1 {
                if self.grid.is_blocked(col, row) {
                    let min = Point::new(col as Real, row as Real);
                    let max = Point::new(col as Real + 1.0, row as Real + 1.0);
                    let d = segment_box_distance(a, b, min, max);
                    if d <= r {
                        return false;
                    }
                }
            }
        }
        true
    }
}

impl CollisionChecker for BruteForceChecker {
    fn is_free(&self, p: Point) -> bool {
        self.capsule_free(p, p)
    }

    fn resolution(&self) -> Real {
        1.0
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.capsule_free(a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn segment_touching_corner_is_blocked_at_radius_zero() {
        let checker = BruteForceChecker::new(grid(), 0.0);
        // The blocked square is [2, 3] x [1, 2]; this diagonal touches its corner (3, 2).
        assert!(!checker.segment_free(Point::new(2.0, 3.0), Point::new(4.0, 1.0)));
        assert!(checker.segment_free(Point::new(2.0, 3.5), Point::new(4.5, 1.0)));
    }

    #[test]
    fn radius_blocks_near_misses() {
        let a = Point::new(1.5, 3.0);
        let b = Point::new(4.5, 3.0);
        assert!(BruteForceChecker::new(grid(), 0.0).segment_free(a, b));
        assert!(!BruteForceChecker::new(grid(), 1.0).segment_free(a, b));
        assert!(BruteForceChecker::new(grid(), 0.9).segment_free(a, b));
    }

    #[test]
    fn leaving_the_map_is_blocked() {
        let checker = BruteForceChecker::new(grid(), 0.5);
        assert!(!checker.is_free(Point::new(0.2, 3.0)));
        assert!(checker.is_free(Point::new(0.5, 3.0)));
    }

    #[test]
    fn segment_box_distance_diagonal_miss() {
        let d = segment_box_distance(
            Point::new(0.0, 2.0),
            Point::new(2.0, 0.0),
            Point::new(1.5, 1.5),
            Point::new(2.5, 2.5),
        );
        assert!((d - (3.0 - 2.0) / 2.0_f64.sqrt()).abs() < 1e-12);
    }
}
