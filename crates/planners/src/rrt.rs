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
//!    budget → `BudgetExhausted` (`TimeLimit` when the budget's time cap
//!    passes first).

use crate::grow::{Plain, finish, goal_from_start, grow, route_to, tree_planner};
use crate::params::{Params, RrtParams};
use crate::planner::{Plan, PlanError, PlanRequest};
use crate::steer::{Checks, Stopwatch, sample};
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
        Ok(Self::with_params(params))
    }

    /// An RRT with `params`, already validated.
    pub(crate) fn with_params(params: RrtParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The current parameters.
    pub fn params(&self) -> &RrtParams {
        &self.params
    }

    /// Steps 1–4 of the module doc.
    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        let tree = &mut self.tree;
        tree.reset(req.start, &req.bounds, req.range);

        let mut goal_parent = goal_from_start(tree, &mut checks, &mut Plain, req).then_some(0);
        let mut iterations = 0;
        while goal_parent.is_none() && iterations < req.budget.max_samples {
            if watch.out_of_time(&req.budget, iterations) {
                return Err(Stopwatch::time_limit(&req.budget, iterations));
            }
            iterations += 1;
            let target = sample(rng, &req.bounds, req.goal, self.params.goal_bias);
            goal_parent = grow(tree, &mut checks, &mut Plain, req, target);
        }
        let Some(last) = goal_parent else {
            return Err(PlanError::BudgetExhausted { samples: iterations });
        };
        Ok(finish(route_to(tree, last, req.goal), &[tree], self.record_tree, iterations, &checks, &watch))
    }
}

tree_planner!(
    Rrt,
    "rrt",
    "one goal-biased tree from the start; stops at the first route",
    "S. M. LaValle, Rapidly-exploring random trees, 1998"
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use crate::planner::Planner;
    use crate::test_support::*;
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
