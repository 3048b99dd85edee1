//! Fixtures shared by the planners' unit tests: a two-room map, a request
//! across it and a route validity check.

use indoorsim_core::{OccupancyGrid, Point};

use crate::collision::{BruteForceChecker, CollisionChecker};
use crate::planner::{Bounds, Plan, PlanRequest};

/// A 60×40 map: two rooms joined by a door in a wall at x = 30.
pub(crate) fn two_rooms() -> OccupancyGrid {
    let mut g = OccupancyGrid::new_free(60, 40);
    for y in 0..40 {
        if !(18..22).contains(&y) {
            g.cells_mut()[y * 60 + 30] = 1;
        }
    }
    g
}

/// A request from the left room to the right room, λ = 10.
pub(crate) fn request(checker: &dyn CollisionChecker) -> PlanRequest<'_> {
    let mut req = PlanRequest::new(checker, Point::new(5.0, 5.0), Point::new(55.0, 35.0), Bounds::of_map(60, 40));
    req.range = 10.0;
    req.goal_tolerance = 10.0;
    req
}

/// Panics unless `plan` is a valid route for `req` on `checker`.
pub(crate) fn assert_valid(plan: &Plan, req: &PlanRequest<'_>, checker: &BruteForceChecker) {
    assert_eq!(plan.route.first(), Some(&req.start));
    assert_eq!(plan.route.last(), Some(&req.goal));
    for w in plan.route.windows(2) {
        assert!((w[1] - w[0]).norm() <= req.range + 1e-9, "edge longer than λ");
        assert!(checker.segment_free(w[0], w[1]), "edge {:?} -> {:?} collides", w[0], w[1]);
    }
}
