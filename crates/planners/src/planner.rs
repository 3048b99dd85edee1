//! The planner abstraction: one planning query in, a route or a typed
//! failure out, always within a sample budget (OMPL's `Planner::solve` with a
//! termination condition, made deterministic by counting samples).

use indoorsim_core::{Point, Real};

use crate::collision::{CollisionChecker, TimedChecker};
use crate::params::ParamDoc;

/// The rectangle planners sample from, cells (usually the map's extent).
///
/// ```
/// use indoorsim_core::Point;
/// use indoorsim_planners::Bounds;
/// let bounds = Bounds::new(Point::new(0.0, 0.0), Point::new(4.0, 3.0));
/// assert_eq!(bounds.area(), 12.0);
/// assert!(bounds.contains(Point::new(4.0, 0.0)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest corner, cells.
    pub min: Point,
    /// Largest corner, cells.
    pub max: Point,
}

impl Bounds {
    /// The rectangle `[min, max]`, cells.
    pub fn new(min: Point, max: Point) -> Self {
        Self { min, max }
    }

    /// The extent of a `width × height` map: `[0, width] × [0, height]`.
    ///
    /// ```
    /// use indoorsim_planners::Bounds;
    /// assert_eq!(Bounds::of_map(640, 480).max.x, 640.0);
    /// ```
    pub fn of_map(width: usize, height: usize) -> Self {
        Self { min: Point::origin(), max: Point::new(width as Real, height as Real) }
    }

    /// Area of the rectangle, cells² (the space measure OMPL's RRT* uses).
    pub fn area(&self) -> Real {
        (self.max.x - self.min.x) * (self.max.y - self.min.y)
    }

    /// Whether `p` lies in the closed rectangle.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Whether both corners are finite and `min < max` on both axes.
    pub fn is_valid(&self) -> bool {
        [self.min.x, self.min.y, self.max.x, self.max.y].iter().all(|v| v.is_finite())
            && self.min.x < self.max.x
            && self.min.y < self.max.y
    }
}

/// How much work a planner may do in one call before it gives up: a sample
/// budget (deterministic) and, optionally, a wall-clock cap.
///
/// ```
/// use indoorsim_planners::Budget;
/// assert_eq!(Budget::default().max_samples, 100_000);
/// assert_eq!(Budget::default().max_time_s, None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Maximum number of samples (iterations) per `plan()` call; at least 1.
    pub max_samples: u64,
    /// Wall-clock cap per `plan()` call, seconds; positive and finite. `None`
    /// (the seed mode) plans until a route or the sample budget. Results
    /// under a cap depend on the machine's speed.
    pub max_time_s: Option<Real>,
}

impl Budget {
    /// 100,000 samples per call (SPEC §12), no time cap.
    pub const DEFAULT: Self = Self::samples(100_000);

    /// `max_samples` samples per call, no time cap.
    pub const fn samples(max_samples: u64) -> Self {
        Self { max_samples, max_time_s: None }
    }
}

impl Default for Budget {
    /// [`Budget::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Robot speeds, for planners that reason about arrival times (RRT-Dynamic).
///
/// ```
/// use indoorsim_planners::MotionLimits;
/// let m = MotionLimits::default();
/// assert!(m.speed > 0.0 && m.angular_speed > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Linear speed `v`, cells/s; positive.
    pub speed: Real,
    /// Angular speed `ω` when turning in place, rad/s; positive.
    pub angular_speed: Real,
}

impl Default for MotionLimits {
    /// 10 cells/s and π/2 rad/s. Missions always pass the scenario's robot
    /// speeds; this default only serves planner-only queries.
    fn default() -> Self {
        Self { speed: 10.0, angular_speed: std::f64::consts::FRAC_PI_2 }
    }
}

/// One planning query. Build it with [`PlanRequest::new`] (SPEC §12
/// defaults) and override fields as needed.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, collision::BruteForceChecker};
/// let checker = BruteForceChecker::new(OccupancyGrid::new_free(10, 10), 0.0);
/// let req = PlanRequest::new(&checker, Point::new(1.0, 1.0), Point::new(8.0, 8.0), Bounds::of_map(10, 10));
/// assert_eq!(req.range, 50.0);
/// assert!(req.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// Static collision checker: the inflated local map, tracked movers as
    /// static discs at their current positions.
    pub checker: &'a dyn CollisionChecker,
    /// Timed checker with mover predictions, when movers are tracked
    /// (used by RRT-Dynamic only).
    pub timed: Option<&'a dyn TimedChecker>,
    /// Where the robot is, cells. Routes start exactly here.
    pub start: Point,
    /// The robot's heading at the start, radians from +x toward +y.
    pub start_heading: Real,
    /// The goal, cells. Routes end exactly here.
    pub goal: Point,
    /// Sampling region, cells.
    pub bounds: Bounds,
    /// Maximum distance between consecutive route points (λ), cells.
    pub range: Real,
    /// A planner tries the edge to the exact goal from a new node whose
    /// distance to the goal is at most `min(goal_tolerance, range)`, cells.
    /// It never ends a route short of the goal.
    pub goal_tolerance: Real,
    /// Sample budget.
    pub budget: Budget,
    /// Simulated time at which the robot leaves `start`, seconds.
    pub t_now: Real,
    /// Robot speeds (for timed edges).
    pub motion: MotionLimits,
}

impl<'a> PlanRequest<'a> {
    /// A static query with the SPEC §12 defaults: λ = 50 cells, goal edge
    /// tried within λ of the goal, 100,000 samples, heading 0, `t_now` = 0,
    /// default [`MotionLimits`], no timed checker.
    pub fn new(checker: &'a dyn CollisionChecker, start: Point, goal: Point, bounds: Bounds) -> Self {
        Self {
            checker,
            timed: None,
            start,
            start_heading: 0.0,
            goal,
            bounds,
            range: 50.0,
            goal_tolerance: 50.0,
            budget: Budget::default(),
            t_now: 0.0,
            motion: MotionLimits::default(),
        }
    }

    /// Checks the numeric fields: finite start, goal, heading and `t_now`;
    /// valid bounds; `range > 0`; `goal_tolerance ≥ 0`; at least one sample;
    /// a time cap, when set, positive and finite.
    /// Motion limits are checked by the planners that use them.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name: &str, value: String, expected: &str| {
            Err(PlanError::InvalidParameter { name: name.into(), value, expected: expected.into() })
        };
        for (name, p) in [("start", self.start), ("goal", self.goal)] {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return bad(name, format!("({}, {})", p.x, p.y), "finite coordinates");
            }
        }
        if !self.start_heading.is_finite() {
            return bad("start_heading", self.start_heading.to_string(), "a finite angle");
        }
        if !self.t_now.is_finite() {
            return bad("t_now", self.t_now.to_string(), "a finite time");
        }
        if !self.bounds.is_valid() {
            let b = self.bounds;
            return bad(
                "bounds",
                format!("({}, {})..({}, {})", b.min.x, b.min.y, b.max.x, b.max.y),
                "finite corners with min < max",
            );
        }
        if !(self.range.is_finite() && self.range > 0.0) {
            return bad("range", self.range.to_string(), "a finite number > 0");
        }
        if !(self.goal_tolerance.is_finite() && self.goal_tolerance >= 0.0) {
            return bad("goal_tolerance", self.goal_tolerance.to_string(), "a finite number >= 0");
        }
        if self.budget.max_samples == 0 {
            return bad("max_samples", "0".into(), "at least 1");
        }
        if let Some(t) = self.budget.max_time_s
            && !(t.is_finite() && t > 0.0)
        {
            return bad("max_time_s", t.to_string(), "a finite number > 0 (seconds)");
        }
        Ok(())
    }

    /// Checks the motion limits (positive, finite speeds).
    pub fn validate_motion(&self) -> Result<(), PlanError> {
        for (name, v) in [("speed", self.motion.speed), ("angular_speed", self.motion.angular_speed)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(PlanError::InvalidParameter {
                    name: name.into(),
                    value: v.to_string(),
                    expected: "a finite number > 0".into(),
                });
            }
        }
        Ok(())
    }

    /// The distance from the goal within which the goal edge is tried:
    /// `min(goal_tolerance, range)`, cells.
    pub fn goal_try_radius(&self) -> Real {
        self.goal_tolerance.min(self.range)
    }
}

/// What a planner measured during one call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanStats {
    /// Samples drawn (iterations of the main loop).
    pub iterations: u64,
    /// Vertices in the tree(s) at the end, the start (and goal) roots included.
    pub tree_size: usize,
    /// Collision checker calls (point, segment and timed checks).
    pub collision_checks: u64,
    /// Wall time inside `plan()`, seconds (the only non-deterministic field).
    pub time_s: Real,
}

/// The edges of the search tree(s) of one call, for pictures.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TreeSnapshot {
    /// Tree edges `(parent, child)` in cells; RRT-Connect lists both trees.
    pub edges: Vec<(Point, Point)>,
}

/// A successful planning result.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Control points: first = the request's start, last = its exact goal,
    /// consecutive points at most λ apart, every edge checked free.
    pub route: Vec<Point>,
    /// Measurements of the call.
    pub stats: PlanStats,
    /// The final tree(s), when the planner records them.
    pub tree: Option<TreeSnapshot>,
}

impl Plan {
    /// Total length of the route, cells.
    ///
    /// ```
    /// use indoorsim_core::Point;
    /// use indoorsim_planners::{Plan, PlanStats};
    /// let plan = Plan { route: vec![Point::new(0.0, 0.0), Point::new(3.0, 4.0)], stats: PlanStats::default(), tree: None };
    /// assert_eq!(plan.length(), 5.0);
    /// ```
    pub fn length(&self) -> Real {
        route_length(&self.route)
    }
}

/// Length of a polyline, cells.
pub fn route_length(route: &[Point]) -> Real {
    route.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// Why a planner returned no route.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The start is blocked, even for the exact footprint.
    #[error("start is blocked")]
    StartBlocked,
    /// The goal is blocked.
    #[error("goal is blocked")]
    GoalBlocked,
    /// No route was found within the sample budget.
    #[error("no route within the budget of {samples} samples")]
    BudgetExhausted {
        /// Samples drawn.
        samples: u64,
    },
    /// No route was found before the wall-clock cap of the budget.
    #[error("no route within the time limit of {max_time_s} s ({samples} samples drawn)")]
    TimeLimit {
        /// The cap, seconds.
        max_time_s: Real,
        /// Samples drawn before it.
        samples: u64,
    },
    /// A grid planner searched every cell it could reach on the inflated
    /// grid without reaching the goal: no route exists on that grid.
    #[error("no route on the inflated grid ({expanded} cells expanded)")]
    NoGridRoute {
        /// Vertices the search expanded.
        expanded: u64,
    },
    /// A grid planner was handed a checker that offers no grid cells
    /// ([`crate::collision::CollisionChecker::grid_cells`]).
    #[error("planner {planner} needs a checker with grid cells (the grid-dda checker); this one offers none")]
    NoGrid {
        /// The planner's name.
        planner: String,
    },
    /// A request field or planner parameter has a bad value.
    #[error("invalid parameter {name} = {value}: expected {expected}")]
    InvalidParameter {
        /// Field or parameter name.
        name: String,
        /// The offending value, as given.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// A parameter name the planner does not have.
    #[error("planner {planner} has no parameter {name}")]
    UnknownParameter {
        /// Planner name.
        planner: String,
        /// The unknown parameter name.
        name: String,
    },
    /// A planner written outside the workspace (a Python planner) found no
    /// route and said why; the mission ends `planner_failed`, as for a
    /// built-in planner's failure.
    #[error("{message}")]
    NoRoute {
        /// The planner's own message.
        message: String,
    },
    /// A planner name the registry does not know.
    #[error("unknown planner {name} (known: {known})")]
    UnknownPlanner {
        /// The unknown name.
        name: String,
        /// Comma-separated known names.
        known: String,
    },
}

/// A planner's self-description (for `planners --show` and records).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerInfo {
    /// Kebab-case name, as in the registry (`rrt-star`).
    pub name: &'static str,
    /// One-line summary of the algorithm.
    pub summary: &'static str,
    /// The paper it follows.
    pub reference: &'static str,
    /// Its parameters with their current values.
    pub params: Vec<ParamDoc>,
}

/// A sampling-based planner. Object-safe, so registries hand out
/// `Box<dyn Planner>`.
///
/// Every call terminates after at most `req.budget.max_samples` samples
/// (and soon after `req.budget.max_time_s`, when set). Planners are built
/// with their typed parameters ([`crate::PlannerConfig::build`]).
/// The RNG is the only source of randomness: same request + same RNG state →
/// same route.
pub trait Planner: Send + std::fmt::Debug {
    /// Kebab-case name (`rrt`, `rrt-star`, …).
    fn name(&self) -> &'static str;

    /// Summary, reference and current parameters.
    fn info(&self) -> PlannerInfo;

    /// Whether [`Plan::tree`] is filled in on success (off by default; it
    /// costs one allocation per call). The default records nothing.
    fn set_record_tree(&mut self, on: bool) {
        let _ = on;
    }

    /// Whether the planner predicts tracked movers over time (through
    /// [`PlanRequest::timed`]) rather than seeing them as static discs. The
    /// mission then judges its route with the same timed checks when it
    /// decides whether to replan. Default: no.
    fn predicts_movers(&self) -> bool {
        false
    }

    /// Plans a route from `req.start` to `req.goal`.
    fn plan(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError>;
}
