//! Planning queries on a fully known map, without a simulation
//! (`indoorsim plan`): a planner-only comparison, the Rust side of the OMPL
//! harness (SPEC §12 planner defaults: λ = 50 cells, 100,000 samples, stop at
//! the first solution plus the planner's own refinement).
//!
//! The checker is the mission's [`MapChecker`] built from the *whole* global
//! map (unknown cells count as blocked), inflated by the robot radius. Start
//! and goal are validated against the global map with the footprint before
//! any planning (SPEC §12: blocked or outside is bad input).

use std::time::Instant;

use indoorsim_core::{Compact, Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{CheckerKind, MapChecker, inflate_grid};
use indoorsim_planners::{Bounds, PlanError, PlanRequest, Planner};
use serde::Serialize;

use crate::error::SimError;
use crate::scenario::placement::{footprint_blocked, map_diagonal};
use crate::seed::{StreamId, stream_rng};

/// Why a planning query could not be set up (bad input, not a failed plan).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QueryError {
    /// A coordinate is not a finite number, or the radius is negative, not
    /// finite or longer than the map's diagonal.
    #[error("{field} {value} is not valid: expected {expected}")]
    Invalid {
        /// `start`, `goal` or `radius`.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// The start or goal lies outside the map.
    #[error("{field} ({}, {}) is outside the {width}x{height} map", Compact::of(.x), Compact::of(.y))]
    Outside {
        /// `start` or `goal`.
        field: &'static str,
        /// Column coordinate, cells.
        x: Real,
        /// Row coordinate, cells.
        y: Real,
        /// Map width, cells.
        width: usize,
        /// Map height, cells.
        height: usize,
    },
    /// The footprint at the start or goal touches a blocked or unknown cell or the map edge.
    #[error("{field} ({}, {}) is blocked (footprint radius {})", Compact::of(.x), Compact::of(.y), Compact::of(.radius))]
    Blocked {
        /// `start` or `goal`.
        field: &'static str,
        /// Column coordinate, cells.
        x: Real,
        /// Row coordinate, cells.
        y: Real,
        /// Robot radius, cells.
        radius: Real,
    },
    /// The simulator could not build the checker or planner.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// The result of one planning query: solved or not, and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanOutcome {
    /// `solved` or `failed`.
    pub status: &'static str,
    /// The planner's error message when it failed (e.g. budget exhausted).
    pub error: Option<String>,
    /// Route length, cells (`None` when failed).
    pub length: Option<Real>,
    /// Wall time of the planner call, seconds.
    pub time_s: Real,
    /// Samples drawn (the budget when it was exhausted).
    pub iterations: u64,
    /// Tree vertices at the end (`None` when failed: the planner reports no stats then).
    pub tree_size: Option<u64>,
    /// Collision checker calls (`None` when failed).
    pub checks: Option<u64>,
    /// Control points `[x, y]`, cells; empty when failed.
    pub route: Vec<[Real; 2]>,
}

/// A planning problem on a fully known map: checker, bounds, start, goal.
#[derive(Debug)]
pub struct PlanQuery {
    checker: MapChecker,
    bounds: Bounds,
    start: Point,
    goal: Point,
}

/// Checks that the point `p` (cells) named `field` lies on `grid`:
/// [`QueryError::Outside`] otherwise (Python's `sense` uses it for its pose).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_sim::query::check_inside;
/// let grid = OccupancyGrid::from_ascii("....\n....").unwrap();
/// assert!(check_inside(&grid, "pose", Point::new(3.5, 1.5)).is_ok());
/// let err = check_inside(&grid, "pose", Point::new(-5.0, 1.5)).unwrap_err();
/// assert_eq!(err.to_string(), "pose (-5, 1.5) is outside the 4x2 map");
/// ```
pub fn check_inside(grid: &OccupancyGrid, field: &'static str, p: Point) -> Result<(), QueryError> {
    if grid.contains_point(p) {
        Ok(())
    } else {
        Err(QueryError::Outside { field, x: p.x, y: p.y, width: grid.width(), height: grid.height() })
    }
}

impl PlanQuery {
    /// Validates `start` and `goal` (cells) against `grid` for a disc robot of
    /// `radius` cells and builds the checker on the whole map.
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// use indoorsim_sim::query::PlanQuery;
    /// let grid = OccupancyGrid::from_ascii("......\n..#...\n......").unwrap();
    /// assert!(PlanQuery::new(&grid, Point::new(0.5, 0.5), Point::new(5.5, 2.5), 0.0).is_ok());
    /// let err = PlanQuery::new(&grid, Point::new(0.5, 0.5), Point::new(2.5, 1.5), 0.0).unwrap_err();
    /// assert_eq!(err.to_string(), "goal (2.5, 1.5) is blocked (footprint radius 0)");
    /// ```
    pub fn new(grid: &OccupancyGrid, start: Point, goal: Point, radius: Real) -> Result<Self, QueryError> {
        let diagonal = map_diagonal(grid);
        if !(radius.is_finite() && radius >= 0.0 && radius <= diagonal) {
            return Err(QueryError::Invalid {
                field: "radius",
                value: Compact(radius).to_string(),
                expected: format!("a number in [0, {}] (the map's diagonal, cells)", Compact(diagonal)),
            });
        }
        for (field, p) in [("start", start), ("goal", goal)] {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(QueryError::Invalid {
                    field,
                    value: format!("({}, {})", Compact(p.x), Compact(p.y)),
                    expected: "finite coordinates".into(),
                });
            }
            check_inside(grid, field, p)?;
            if footprint_blocked(grid, p, radius) {
                return Err(QueryError::Blocked { field, x: p.x, y: p.y, radius });
            }
        }
        let inflated = inflate_grid(grid, radius);
        let checker = MapChecker::from_local_map(grid, &inflated, radius, CheckerKind::GridDda, vec![], 0.0)
            .map_err(SimError::from)?;
        Ok(Self { checker, bounds: Bounds::of_map(grid.width(), grid.height()), start, goal })
    }

    /// The request the query plans with (SPEC §12 defaults).
    pub fn request(&self) -> PlanRequest<'_> {
        PlanRequest::new(&self.checker, self.start, self.goal, self.bounds)
    }

    /// Plans once with `planner` and the planner stream of `seed`
    /// ([`stream_rng`]`(seed, Planner)`, as a mission's first call).
    /// A failed search is a result, not an error.
    pub fn run(&self, planner: &mut dyn Planner, seed: u64) -> PlanOutcome {
        let mut rng = stream_rng(seed, StreamId::Planner);
        let request = self.request();
        let started = Instant::now();
        let result = planner.plan(&request, &mut rng);
        let time_s = started.elapsed().as_secs_f64();
        match result {
            Ok(plan) => PlanOutcome {
                status: "solved",
                error: None,
                length: Some(plan.length()),
                time_s: if plan.stats.time_s > 0.0 { plan.stats.time_s } else { time_s },
                iterations: plan.stats.iterations,
                tree_size: Some(plan.stats.tree_size as u64),
                checks: Some(plan.stats.collision_checks),
                route: plan.route.iter().map(|p| [p.x, p.y]).collect(),
            },
            Err(err) => PlanOutcome {
                status: "failed",
                iterations: match err {
                    PlanError::BudgetExhausted { samples } | PlanError::TimeLimit { samples, .. } => samples,
                    _ => 0,
                },
                error: Some(err.to_string()),
                length: None,
                time_s,
                tree_size: None,
                checks: None,
                route: Vec::new(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use indoorsim_planners::by_name;
    use indoorsim_planners::collision::{BruteForceChecker, CollisionChecker};

    fn rooms() -> OccupancyGrid {
        OccupancyGrid::from_ascii(
            "########################################
             #..................#...................#
             #..................#...................#
             #......................................#
             #......................................#
             #......................................#
             #..................#...................#
             ########################################",
        )
        .unwrap()
    }

    #[test]
    fn solved_routes_are_free_for_an_independent_checker() {
        let grid = rooms();
        let (start, goal) = (Point::new(3.5, 2.5), Point::new(36.5, 5.5));
        let query = PlanQuery::new(&grid, start, goal, 0.4).unwrap();
        let reference = BruteForceChecker::new(grid.clone(), 0.4);
        for name in ["rrt", "rrt-connect", "rrt-star"] {
            for seed in 0..3 {
                let mut planner = by_name(name).unwrap();
                let out = query.run(planner.as_mut(), seed);
                assert_eq!(out.status, "solved", "{name} seed {seed}: {:?}", out.error);
                assert_eq!(out.route.first(), Some(&[start.x, start.y]));
                assert_eq!(out.route.last(), Some(&[goal.x, goal.y]));
                for w in out.route.windows(2) {
                    let (a, b) = (Point::new(w[0][0], w[0][1]), Point::new(w[1][0], w[1][1]));
                    assert!(reference.segment_free(a, b), "{name}: edge {a:?} -> {b:?} collides");
                    assert!((b - a).norm() <= 50.0 + 1e-9);
                }
                let length: Real = out.route.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
                assert!((out.length.unwrap() - length).abs() < 1e-9);
                assert!(out.tree_size.unwrap() >= 2);
            }
        }
    }

    #[test]
    fn same_seed_same_route() {
        let grid = rooms();
        let query = PlanQuery::new(&grid, Point::new(3.5, 2.5), Point::new(36.5, 5.5), 0.0).unwrap();
        let a = query.run(by_name("rrt").unwrap().as_mut(), 9);
        let b = query.run(by_name("rrt").unwrap().as_mut(), 9);
        assert_eq!(a.route, b.route);
        assert_eq!(a.iterations, b.iterations);
    }

    #[test]
    fn unreachable_goal_is_a_failed_result_not_an_error() {
        let grid = OccupancyGrid::from_ascii(
            "..........#..........
             ..........#..........
             ..........#..........",
        )
        .unwrap();
        let query = PlanQuery::new(&grid, Point::new(1.5, 1.5), Point::new(19.5, 1.5), 0.0).unwrap();
        let mut config = indoorsim_planners::PlannerConfig::new("rrt").unwrap();
        config.set_goal_bias(0.5).unwrap();
        let out = query.run(config.build().as_mut(), 1);
        assert_eq!(out.status, "failed");
        assert_eq!(out.iterations, 100_000);
        assert!(out.route.is_empty() && out.length.is_none());
        assert!(out.error.unwrap().contains("budget"));
    }

    #[test]
    fn bad_placements_are_rejected_before_planning() {
        let grid = rooms();
        let free = Point::new(3.5, 2.5);
        let wall = Point::new(19.5, 2.5);
        let outside = Point::new(45.0, 2.0);
        assert!(matches!(PlanQuery::new(&grid, wall, free, 0.0), Err(QueryError::Blocked { field: "start", .. })));
        assert!(matches!(PlanQuery::new(&grid, free, outside, 0.0), Err(QueryError::Outside { field: "goal", .. })));
        // Free as a point, blocked for a footprint reaching the wall at x = 19.
        let near = Point::new(18.5, 2.5);
        assert!(PlanQuery::new(&grid, near, free, 0.0).is_ok());
        assert!(matches!(PlanQuery::new(&grid, near, free, 0.6), Err(QueryError::Blocked { .. })));
        let nan = Point::new(Real::NAN, 2.0);
        assert!(matches!(PlanQuery::new(&grid, nan, free, 0.0), Err(QueryError::Invalid { field: "start", .. })));
        assert!(matches!(PlanQuery::new(&grid, free, free, -1.0), Err(QueryError::Invalid { field: "radius", .. })));
        // Unknown cells count as blocked.
        let unknown = OccupancyGrid::from_ascii("...?...").unwrap();
        let err = PlanQuery::new(&unknown, Point::new(3.5, 0.5), Point::new(0.5, 0.5), 0.0).unwrap_err();
        assert!(matches!(err, QueryError::Blocked { field: "start", .. }));
    }
}
