//! RRT-Connect: two trees, one from the start and one from the goal, that
//! take turns growing toward a sample and greedily connecting to each other
//! (Kuffner & LaValle 2000, "RRT-Connect: an efficient approach to
//! single-query path planning"; OMPL's `RRTConnect`).
//!
//! 1. Validate the request as RRT does; if the goal is within
//!    `min(goal_tolerance, λ)` of the start, try the edge start → goal.
//! 2. Repeat up to the sample budget:
//!    1. `sample` uniformly in the bounds (no goal bias: the goal is a root).
//!    2. `extend` the current tree toward the sample: `nearest`, `steer` at
//!       most λ, keep the new vertex if the edge is free (`Trapped`,
//!       `Advanced`, or `Reached` when the sample itself was reached).
//!    3. Unless trapped, `connect` the other tree toward the new vertex:
//!       extend it in λ steps until trapped or the new vertex is reached.
//!    4. Reached → the route is the start tree's path, the meeting edge and
//!       the goal tree's path reversed. Otherwise swap the trees' roles.
//! 3. No meeting within the budget → `BudgetExhausted` (`TimeLimit` when
//!    the budget's time cap passes first).

use indoorsim_core::{Point, Real};

use crate::grow::{Plain, extend, extend_from, finish, goal_from_start, tree_planner};
use crate::params::{Params, RrtConnectParams};
use crate::planner::{Plan, PlanError, PlanRequest};
use crate::steer::{Checks, Stopwatch, sample_uniform};
use crate::tree::{Extend, Tree};

/// The RRT-Connect planner (`rrt-connect`). Buffers are kept between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, RrtConnect, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// req.range = 2.0;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = RrtConnect::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.first(), Some(&req.start));
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// ```
#[derive(Debug, Default)]
pub struct RrtConnect {
    params: RrtConnectParams,
    record_tree: bool,
    /// `trees[0]` is rooted at the start, `trees[1]` at the goal.
    trees: [Tree; 2],
    scratch: Vec<Point>,
}

/// `connect`: extend `tree` toward `target` in λ steps until trapped or
/// reached; returns the vertex that reaches `target`. Terminates because
/// every advance lands λ closer to `target`.
///
/// Only the first step searches the tree: a vertex just added is strictly
/// nearer to `target` than the vertex it grew from, which was the nearest,
/// so it is the nearest for the next step (the same squared distance the
/// index compares; if rounding ever made it not strictly nearer, the index
/// is asked again).
fn connect(tree: &mut Tree, checks: &mut Checks<'_>, target: Point, range: Real) -> Option<usize> {
    let mut nearest = tree.nearest(target);
    loop {
        let from = tree.point(nearest);
        match extend_from(tree, checks, &mut Plain, nearest, target, range, target) {
            Extend::Trapped => return None,
            Extend::Reached(v) => return Some(v),
            Extend::Advanced(added) => {
                let closer = (tree.point(added) - target).norm_squared() < (from - target).norm_squared();
                nearest = if closer { added } else { tree.nearest(target) };
            }
        }
    }
}

impl RrtConnect {
    /// An RRT-Connect with `params`.
    pub fn new(params: RrtConnectParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self::with_params(params))
    }

    /// An RRT-Connect with `params`, already validated.
    pub(crate) fn with_params(params: RrtConnectParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The route through start-tree vertex `a` and goal-tree vertex `b`.
    fn route_through(&mut self, a: usize, b: usize) -> Vec<Point> {
        let mut route = Vec::with_capacity(64);
        self.trees[0].path_to(a, &mut route);
        self.trees[1].path_to(b, &mut self.scratch);
        // Trees meeting at one point (the start equal to the goal) share it once.
        let shared = usize::from(route.last() == self.scratch.last());
        route.extend(self.scratch.iter().rev().skip(shared));
        route
    }

    /// Steps 1–3 of the module doc.
    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        let range = req.range;
        self.trees[0].reset(req.start, &req.bounds, range);
        self.trees[1].reset(req.goal, &req.bounds, range);

        let mut meeting = goal_from_start(&self.trees[0], &mut checks, &mut Plain, req).then_some((0, 0));
        let mut iterations = 0;
        let mut grow = 0;
        while meeting.is_none() && iterations < req.budget.max_samples {
            if watch.out_of_time(&req.budget, iterations) {
                return Err(Stopwatch::time_limit(&req.budget, iterations));
            }
            iterations += 1;
            let target = sample_uniform(rng, &req.bounds);
            let (first, second) = self.trees.split_at_mut(1);
            let (tree, other) =
                if grow == 0 { (&mut first[0], &mut second[0]) } else { (&mut second[0], &mut first[0]) };
            let new = match extend(tree, &mut checks, &mut Plain, target, range, target) {
                Extend::Trapped => None,
                Extend::Advanced(v) => Some(v),
                Extend::Reached(v) if tree.point(v) == target => Some(v),
                Extend::Reached(v) => {
                    let cost = tree.cost(v) + (target - tree.point(v)).norm();
                    Some(tree.add(target, v, cost))
                }
            };
            if let Some(v) = new
                && let Some(w) = connect(other, &mut checks, tree.point(v), range)
            {
                meeting = Some(if grow == 0 { (v, w) } else { (w, v) });
            }
            grow = 1 - grow;
        }

        let Some((a, b)) = meeting else {
            return Err(PlanError::BudgetExhausted { samples: iterations });
        };
        let route = self.route_through(a, b);
        Ok(finish(route, &[&self.trees[0], &self.trees[1]], self.record_tree, iterations, &checks, &watch))
    }
}

tree_planner!(
    RrtConnect,
    "rrt-connect",
    "two trees (start, goal) that alternately extend and greedily connect",
    "J. J. Kuffner, S. M. LaValle, RRT-Connect, ICRA 2000"
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use crate::planner::Planner;
    use crate::test_support::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rrt_connect_two_rooms_returns_valid_route() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut planner = RrtConnect::default();
        planner.set_record_tree(true);
        for seed in 0..10 {
            let plan = planner.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&plan, &req, &checker);
            assert_eq!(plan.tree.as_ref().unwrap().edges.len() + 2, plan.stats.tree_size);
        }
    }

    #[test]
    fn extend_reports_trapped_advanced_reached() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let req = request(&checker);
        let mut checks = Checks::for_request(&req).unwrap();
        let mut tree = Tree::default();
        tree.reset(Point::new(25.0, 5.0), &req.bounds, 10.0);
        assert_eq!(
            extend(&mut tree, &mut checks, &mut Plain, Point::new(35.0, 5.0), 10.0, Point::new(35.0, 5.0)),
            Extend::Trapped
        );
        assert_eq!(
            extend(&mut tree, &mut checks, &mut Plain, Point::new(25.0, 25.0), 10.0, Point::new(25.0, 25.0)),
            Extend::Advanced(1)
        );
        assert_eq!(
            extend(&mut tree, &mut checks, &mut Plain, Point::new(28.0, 19.0), 10.0, Point::new(28.0, 19.0)),
            Extend::Reached(1)
        );
        assert_eq!(connect(&mut tree, &mut checks, Point::new(25.0, 38.0), 10.0), Some(3));
        assert_eq!(tree.len(), 4);
    }
}
