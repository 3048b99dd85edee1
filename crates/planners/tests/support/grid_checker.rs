//! A small exact test checker on a byte grid: [`BruteForceChecker`] (disc of
//! `radius` against closed blocked squares), made fast by a summed-area table
//! that skips the blocked-free pieces of a segment.
//!
//! Shared by the planner integration tests and the planner benchmark (via
//! `#[path]`); the crate's own fast checkers live in `collision/`.

use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{BruteForceChecker, CollisionChecker};

/// Exact disc-footprint checker over a grid, with a summed-area table.
#[derive(Debug, Clone)]
pub(crate) struct GridChecker {
    exact: BruteForceChecker,
    /// `(width + 1) × (height + 1)` prefix counts of blocked cells.
    sat: Vec<u32>,
    radius: Real,
}

impl GridChecker {
    /// A checker for a disc of `radius` cells over the blocked cells of `grid`.
    pub(crate) fn new(grid: &OccupancyGrid, radius: Real) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut sat = vec![0u32; (w + 1) * (h + 1)];
        for r in 0..h {
            for c in 0..w {
                sat[(r + 1) * (w + 1) + c + 1] =
                    u32::from(grid.is_blocked(c, r)) + sat[r * (w + 1) + c + 1] + sat[(r + 1) * (w + 1) + c]
                        - sat[r * (w + 1) + c];
            }
        }
        Self { exact: BruteForceChecker::new(grid.clone(), radius), sat, radius }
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

    fn capsule_free(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        let (w, h) = (self.exact.grid().width() as Real, self.exact.grid().height() as Real);
        let finite = a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite();
        if !finite || a.x.min(b.x) - r < 0.0 || a.y.min(b.y) - r < 0.0 || a.x.max(b.x) + r > w || a.y.max(b.y) + r > h {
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
}

/// A floor plan of `cols × rows` square rooms of `room` cells (walls one
/// cell thick, outer walls included) with one door of `door` cells in every
/// wall between neighbouring rooms, at an offset drawn from `seed`.
/// Returns the grid; room `(i, j)` has its centre at
/// `(i·room + room/2 + 0.5, j·room + room/2 + 0.5)`.
pub(crate) fn rooms(cols: usize, rows: usize, room: usize, door: usize, seed: u64) -> OccupancyGrid {
    let (w, h) = (cols * room + 1, rows * room + 1);
    let mut g = OccupancyGrid::new_free(w, h);
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move |n: usize| {
        // xorshift64*: a tiny deterministic stream for door offsets.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n
    };
    let cells = g.cells_mut();
    for x in 0..w {
        for y in (0..h).step_by(room) {
            cells[y * w + x] = 1;
        }
    }
    for y in 0..h {
        for x in (0..w).step_by(room) {
            cells[y * w + x] = 1;
        }
    }
    let span = room - 1 - door; // door offsets keep a wall stub at both ends
    for j in 0..rows {
        for i in 1..cols {
            let off = 1 + next(span.max(1));
            for y in j * room + off..j * room + off + door {
                cells[y * w + i * room] = 0;
            }
        }
    }
    for j in 1..rows {
        for i in 0..cols {
            let off = 1 + next(span.max(1));
            for x in i * room + off..i * room + off + door {
                cells[j * room * w + x] = 0;
            }
        }
    }
    g
}

/// Centre of room `(i, j)` of a [`rooms`] plan with rooms of `room` cells.
pub(crate) fn room_centre(i: usize, j: usize, room: usize) -> Point {
    Point::new((i * room + room / 2) as Real + 0.5, (j * room + room / 2) as Real + 0.5)
}
