//! RRT: one tree grown from the start (LaValle 1998, "Rapidly-exploring
//! random trees: a new tool for path planning"; OMPL's `RRT`).
//!
//! 1. Validate the request; the start may be free only for the exact
//!    footprint (its edges are then checked exactly), the goal must be free.
//! 2. If the goal is within `min(goal_tolerance, λ)` of the start, try the
//!    edge start → goal.
//! 3. Repeat up to the sample budget: `sample` (the goal with probability
//!    `goal_bias`, else uniform in the bounds); find the `nearest` vertex;
//!    `steer` at most λ toward the sample.
//!    - If the steered point is the goal itself, try the edge nearest → goal.
//!    - Otherwise keep the new vertex if the edge is free, and if it lies
//!      within `min(goal_tolerance, λ)` of the goal, try the edge to the goal.
//! 4. The first free goal edge ends the search: the route is the tree path
//!    to that vertex plus the exact goal. No free goal edge within the
//!    budget → `BudgetExhausted`.

use crate::params::RrtParams;
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, TreeSnapshot};
use crate::steer::{Checks, Stopwatch, push_goal, sample, steer};
use crate::tree::Tree;

/// The RRT planner (`rrt`). Buffers are kept between calls, so reuse one
/// value for many queries.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, Rrt, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = Rrt::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.first(), Some(&req.start));
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// ```
#[derive(Debug, Default)]
pub struct Rrt {
    params: RrtParams,
    record_tree: bool,
    tree: Tree,
}

impl Rrt {
    /// An RRT with `params`, validated.
    pub fn new(params: RrtParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params, ..Self::default() })
    }

    /// The current parameters.
    pub fn params(&self) -> &RrtParams {
        &self.params
    }
}

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: self.name(),
            summary: "one goal-biased tree from the start; stops at the first route",
            reference: "S. M. LaValle, Rapidly-exploring random trees, 1998",
            params: self.params.describe(),
        }
    }

    fn set_record_tree(&mut self, on: bool) {
        self.record_tree = on;
    }

    fn set_param(&mut self, name: &str, value: &str) -> Result<(), PlanError> {
        self.params.set(name, value)
    }

    fn plan(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        let (goal, range, reach) = (req.goal, req.range, req.goal_try_radius());
        let tree = &mut self.tree;
        tree.reset(req.start, &req.bounds, range);

        let mut goal_parent = None;
        if (goal - req.start).norm() <= reach && checks.segment(req.start, goal) {
            goal_parent = Some(0);
        }
        let mut iterations = 0;
        while goal_parent.is_none() && iterations < req.budget.max_samples {
            iterations += 1;
            let target = sample(rng, &req.bounds, goal, self.params.goal_bias);
            let nearest = tree.nearest(target);
            let from = tree.point(nearest);
            let new = steer(from, target, range);
            if new == from {
                continue;
            }
            if new == goal {
                if checks.segment(from, goal) {
                    goal_parent = Some(nearest);
                }
                continue;
            }
            if !checks.segment(from, new) {
                continue;
            }
            let node = tree.add(new, nearest, tree.cost(nearest) + (new - from).norm());
            if (goal - new).norm() <= reach && checks.segment(new, goal) {
                goal_parent = Some(node);
            }
        }

        let Some(last) = goal_parent else {
            return Err(PlanError::BudgetExhausted { samples: iterations });
        };
        let mut route = Vec::with_capacity(32);
        tree.path_to(last, &mut route);
        push_goal(&mut route, goal);
        let snapshot = self.record_tree.then(|| {
            let mut s = TreeSnapshot::default();
            tree.append_edges(&mut s);
            s
        });
        let stats =
            PlanStats { iterations, tree_size: tree.len(), collision_checks: checks.count, time_s: watch.elapsed_s() };
        Ok(Plan { route, stats, tree: snapshot })
    }
}

/// Used by the unit tests of every planner.
#[cfg(test)]
pub(crate) mod test_support {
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
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;
    use crate::collision::BruteForceChecker;
    use indoorsim_core::{Point, Real};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rrt_two_rooms_returns_valid_route() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut rrt = Rrt::default();
        rrt.set_record_tree(true);
        for seed in 0..10 {
            let plan = rrt.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&plan, &req, &checker);
            assert!(plan.stats.iterations >= 1);
            assert_eq!(plan.tree.as_ref().unwrap().edges.len() + 1, plan.stats.tree_size);
        }
    }

    #[test]
    fn rrt_same_seed_same_route() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let req = request(&checker);
        let a = Rrt::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(3)).unwrap();
        let b = Rrt::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(3)).unwrap();
        assert_eq!(a.route, b.route);
        assert_eq!(a.stats.collision_checks, b.stats.collision_checks);
    }

    #[test]
    fn rrt_blocked_endpoints_are_typed_errors() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let mut req = request(&checker);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        req.goal = Point::new(30.5, 5.0);
        assert_eq!(Rrt::default().plan(&req, &mut rng), Err(PlanError::GoalBlocked));
        req.start = Point::new(30.5, 30.0);
        assert_eq!(Rrt::default().plan(&req, &mut rng), Err(PlanError::StartBlocked));
        req = request(&checker);
        req.range = Real::NAN;
        assert!(matches!(Rrt::default().plan(&req, &mut rng), Err(PlanError::InvalidParameter { .. })));
    }

    #[test]
    fn rrt_unreachable_goal_exhausts_budget() {
        let mut grid = two_rooms();
        for y in 18..22 {
            grid.cells_mut()[y * 60 + 30] = 1;
        }
        let checker = BruteForceChecker::new(grid, 0.0);
        let mut req = request(&checker);
        req.budget.max_samples = 500;
        let err = Rrt::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(0)).unwrap_err();
        assert_eq!(err, PlanError::BudgetExhausted { samples: 500 });
    }

    #[test]
    fn rrt_goal_in_reach_connects_directly() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let mut req = request(&checker);
        req.goal = Point::new(12.0, 9.0);
        let plan = Rrt::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(0)).unwrap();
        assert_eq!(plan.route, vec![req.start, req.goal]);
        assert_eq!(plan.stats.iterations, 0);
    }
}
