//! Collision checking, kept apart from planning (OMPL's state validity
//! checker and motion validator in one trait). Planners ask these questions
//! and never read map cells.
//!
//! Checkers are pure queries (`&self`, `Sync`); planners count the calls
//! they make and report them in [`crate::PlanStats`].

use indoorsim_core::{Point, Real};

/// Answers "is this point / straight segment free?" for a robot footprint on
/// one map (usually the inflated local map plus tracked movers as static discs).
///
/// Coordinates are continuous cells (see `indoorsim_core`). A point or a
/// segment that leaves the map's extent is never free.
pub trait CollisionChecker: Send + Sync + std::fmt::Debug {
    /// Whether the footprint centred at `p` is free.
    fn is_free(&self, p: Point) -> bool;

    /// The length below which the default segment check stops bisecting,
    /// cells. Exact checkers still report it (the grid's cell size, 1.0).
    fn resolution(&self) -> Real;

    /// Whether the footprint swept along the segment `a → b` is free.
    ///
    /// The default checks both ends, then bisects down to
    /// [`CollisionChecker::resolution`]; exact checkers override it.
    fn segment_free(&self, a: Point, b: Point) -> bool {
        if !self.is_free(a) || !self.is_free(b) {
            return false;
        }
        let steps = ((b - a).norm() / self.resolution()).ceil() as u64;
        let mut stack = vec![(0u64, steps)];
        while let Some((lo, hi)) = stack.pop() {
            if hi - lo < 2 {
                continue;
            }
            let mid = (lo + hi) / 2;
            let t = mid as Real / steps as Real;
            if !self.is_free(a + (b - a) * t) {
                return false;
            }
            stack.push((lo, mid));
            stack.push((mid, hi));
        }
        true
    }

    /// Whether the robot's *exact* footprint (not the conservative inflated
    /// grid) is free along `a → b`. Used only for the first edge out of a
    /// start that a newly inflated margin covers (SPEC §12). Defaults to
    /// [`CollisionChecker::segment_free`].
    fn segment_free_exact(&self, a: Point, b: Point) -> bool {
        self.segment_free(a, b)
    }

    /// Whether the robot's exact footprint at `p` is free (see
    /// [`CollisionChecker::segment_free_exact`]).
    fn is_free_exact(&self, p: Point) -> bool {
        self.is_free(p)
    }

    /// The inflated cells this checker plans with, for grid planners
    /// (`a-star`, `theta-star`, `d-star-lite`; see [`GridCells`] for the
    /// contract). The default offers none: checkers that are not built on
    /// the inflated grid (parry, the brute-force reference) keep it.
    fn grid_cells(&self) -> Option<&dyn GridCells> {
        None
    }
}

/// A checker that also knows where tracked moving obstacles will be, for
/// RRT-Dynamic: it predicts each mover at constant velocity.
pub trait TimedChecker: CollisionChecker {
    /// Whether the robot, moving at constant speed from `a` (at simulated time
    /// `t0`, seconds) to `b` (at `t1 ≥ t0`), stays clear of the static map and
    /// of every predicted mover. `a == b` checks standing still (turning in
    /// place) over `[t0, t1]`.
    fn segment_free_during(&self, a: Point, b: Point, t0: Real, t1: Real) -> bool;
}

mod brute_force;
mod error;
mod grid_cells;
mod grid_dda;
mod map_checker;
mod movers;
mod parry;

pub use error::CollisionError;
pub use grid_cells::{BlockedBits, ChangeLog, GridCells, GridRevision};
pub use grid_dda::GridDda;
/// The inflation rule of SPEC §12 (re-exported from the core crate).
pub use indoorsim_core::inflation::inflate_grid;
pub use map_checker::{CheckerKind, MapChecker, StaticMapChecker};
pub use movers::{MoverChecker, TrackedMover};
pub use parry::{ParryChecker, ParryQuery};

pub use brute_force::{
    BruteForceChecker, point_box_distance, point_segment_distance, segment_box_distance, segment_meets_box,
};
