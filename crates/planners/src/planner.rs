//! The planner abstraction: one planning query in, a route or a typed
//! failure out, always within a sample budget.

use indoorsim_core::{Point, Real};

use crate::collision::{CollisionChecker, TimedChecker};

/// The rectangle planners sample from, cells (usually the map's extent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Point,
    /// Largest corner.
    pub max: Point,
}

/// How many samples a planner may draw in one call before it gives up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Maximum number of samples (iterations) per `plan()` call.
    pub max_samples: u64,
}

impl Default for Budget {
    /// 100,000 samples per call (SPEC §12).
    fn default() -> Self {
        Self { max_samples: 100_000 }
    }
}

/// Robot speeds, for planners that reason about arrival times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Linear speed `v`, cells/s.
    pub speed: Real,
    /// Angular speed `ω` in place, rad/s.
    pub angular_speed: Real,
}

/// One planning query.
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// Static collision checker: the inflated local map, tracked movers as
    /// static discs at their current positions.
    pub checker: &'a dyn CollisionChecker,
    /// Timed checker with mover predictions, when movers are tracked.
    pub timed: Option<&'a dyn TimedChecker>,
    /// Where the robot is, cells.
    pub start: Point,
    /// The robot's heading at the start, radians.
    pub start_heading: Real,
    /// The goal, cells. Routes end exactly here.
    pub goal: Point,
    /// Sampling region.
    pub bounds: Bounds,
    /// Maximum distance between consecutive route points (λ), cells.
    pub range: Real,
    /// Distance to the goal within which a planner tries the goal edge, cells.
    pub goal_tolerance: Real,
    /// Sample budget.
    pub budget: Budget,
    /// Simulated time at which the robot leaves `start`, seconds.
    pub t_now: Real,
    /// Robot speeds (for timed edges).
    pub motion: MotionLimits,
}
