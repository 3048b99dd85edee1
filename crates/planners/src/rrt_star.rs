//! RRT*: RRT plus choose-best-parent and rewiring, converging toward the
//! shortest route (Karaman & Frazzoli 2011, "Sampling-based algorithms for
//! optimal motion planning"; OMPL's `RRTstar` with its defaults).
//!
//! 1. Validate the request as RRT does; if the goal is within
//!    `min(goal_tolerance, λ)` of the start, try the edge start → goal.
//! 2. Repeat up to the sample budget, and stop `refine_samples` samples
//!    after the first solution:
//!    1. `sample` (goal bias), `nearest`, `steer` at most λ. A steered point
//!       equal to the goal is not added: the edge nearest → goal is tried.
//!    2. Keep the new vertex only if the edge from the nearest is free.
//!    3. `near`: the vertices within `r = min(γ (ln n / n)^½, λ)`, n = tree
//!       size + 1, γ = `rewire_factor` × sqrt(3 μ / π), μ = the bounds' area
//!       (OMPL's space measure).
//!    4. `choose_parent`: among near vertices cheaper than the nearest
//!       (cost-to-come + edge length), in increasing cost, the first with a
//!       free edge (OMPL's delayed collision checking).
//!    5. `rewire`: every near vertex that gets cheaper through the new
//!       vertex, with a free edge, is moved under it; its subtree's costs
//!       are updated.
//!    6. If the new vertex is within `min(goal_tolerance, λ)` of the goal,
//!       try the edge to the goal; each free one is remembered.
//! 3. Return the cheapest remembered goal edge's route (costs only go down
//!    while refining), or `BudgetExhausted`.

use indoorsim_core::{Point, Real};

use crate::params::RrtStarParams;
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, TreeSnapshot};
use crate::steer::{Checks, Stopwatch, push_goal, sample, steer};
use crate::tree::Tree;

/// The RRT* planner (`rrt-star`). Buffers are kept between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, RrtStar, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// req.range = 3.0;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = RrtStar::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// ```
#[derive(Debug, Default)]
pub struct RrtStar {
    params: RrtStarParams,
    record_tree: bool,
    tree: Tree,
    near: Vec<u32>,
    /// Edge length from the new vertex to each of `near`, cells.
    lengths: Vec<Real>,
    candidates: Vec<(Real, u32)>,
    goal_parents: Vec<u32>,
}

/// What one growth step did.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Grow {
    /// Nothing added (blocked edge or degenerate sample).
    Nothing,
    /// The steered point was the goal; the edge from this vertex is free.
    GoalFrom(usize),
    /// A vertex was added at this index.
    Added(usize),
}

impl RrtStar {
    /// An RRT* with `params`, validated.
    pub fn new(params: RrtStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params, ..Self::default() })
    }

    /// The current parameters.
    pub fn params(&self) -> &RrtStarParams {
        &self.params
    }

    /// One iteration after sampling `target`: steer, choose the parent, rewire.
    fn grow(&mut self, checks: &mut Checks<'_>, req: &PlanRequest<'_>, target: Point) -> Grow {
        let tree = &mut self.tree;
        let nearest = tree.nearest(target);
        let from = tree.point(nearest);
        let new = steer(from, target, req.range);
        if new == from {
            return Grow::Nothing;
        }
        if new == req.goal {
            return if checks.segment(from, new) { Grow::GoalFrom(nearest) } else { Grow::Nothing };
        }
        if !checks.segment(from, new) {
            return Grow::Nothing;
        }
        let radius = self.params.radius(tree.len() + 1, req.bounds.area(), req.range);
        tree.near(new, radius, &mut self.near);

        // Edge lengths to the near vertices, computed once for both loops.
        self.lengths.clear();
        self.lengths.extend(self.near.iter().map(|&i| (new - tree.point(i as usize)).norm()));

        // choose_parent: cheapest near vertex with a free edge.
        let mut best = (tree.cost(nearest) + (new - from).norm(), nearest);
        self.candidates.clear();
        for (&i, &length) in self.near.iter().zip(&self.lengths) {
            let i = i as usize;
            let c = tree.cost(i) + length;
            if i != nearest && c < best.0 {
                self.candidates.push((c, i as u32));
            }
        }
        self.candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(c, i) in &self.candidates {
            if checks.segment(tree.point(i as usize), new) {
                best = (c, i as usize);
                break;
            }
        }
        let node = tree.add(new, best.1, best.0);

        // rewire: near vertices that get cheaper through `node`.
        for (&i, &length) in self.near.iter().zip(&self.lengths) {
            let i = i as usize;
            if i == best.1 {
                continue;
            }
            let c = best.0 + length;
            if c < tree.cost(i) && checks.segment(new, tree.point(i)) {
                tree.reparent(i, node, c);
                tree.propagate_lengths(i);
            }
        }
        Grow::Added(node)
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &'static str {
        "rrt-star"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: self.name(),
            summary: "RRT with choose-best-parent and rewiring; refines after the first route",
            reference: "S. Karaman, E. Frazzoli, Sampling-based algorithms for optimal motion planning, IJRR 2011",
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
        let (goal, reach) = (req.goal, req.goal_try_radius());
        self.tree.reset(req.start, &req.bounds, req.range);
        self.goal_parents.clear();

        let mut first_solution = None;
        if (goal - req.start).norm() <= reach && checks.segment(req.start, goal) {
            self.goal_parents.push(0);
            first_solution = Some(0);
        }
        let mut iterations = 0;
        while iterations < req.budget.max_samples {
            if first_solution.is_some_and(|f| iterations >= f + self.params.refine_samples) {
                break;
            }
            iterations += 1;
            let target = sample(rng, &req.bounds, goal, self.params.goal_bias);
            let connected = match self.grow(&mut checks, req, target) {
                Grow::Nothing => None,
                Grow::GoalFrom(v) => Some(v),
                Grow::Added(v) => {
                    let p = self.tree.point(v);
                    ((goal - p).norm() <= reach && checks.segment(p, goal)).then_some(v)
                }
            };
            if let Some(v) = connected {
                if !self.goal_parents.contains(&(v as u32)) {
                    self.goal_parents.push(v as u32);
                }
                first_solution.get_or_insert(iterations);
            }
        }

        let tree = &self.tree;
        let goal_cost = |&v: &u32| tree.cost(v as usize) + (goal - tree.point(v as usize)).norm();
        let Some(&last) = self.goal_parents.iter().min_by(|a, b| goal_cost(a).total_cmp(&goal_cost(b))) else {
            return Err(PlanError::BudgetExhausted { samples: iterations });
        };
        let mut route = Vec::with_capacity(32);
        tree.path_to(last as usize, &mut route);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BruteForceChecker, CollisionChecker};
    use crate::planner::route_length;
    use crate::rrt::test_support::*;
    use crate::steer::sample_uniform;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rrt_star_two_rooms_returns_valid_route() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut planner = RrtStar::default();
        for seed in 0..5 {
            let plan = planner.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&plan, &req, &checker);
        }
    }

    #[test]
    fn rrt_star_refinement_never_lengthens_the_first_route() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let req = request(&checker);
        let mut first = RrtStar::new(RrtStarParams { refine_samples: 0, ..Default::default() }).unwrap();
        let mut refined = RrtStar::default();
        for seed in 0..5 {
            let a = first.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let b = refined.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert!(route_length(&b.route) <= route_length(&a.route) + 1e-9);
            assert_eq!(b.stats.iterations, a.stats.iterations + 1_000);
        }
    }

    #[test]
    fn rrt_star_costs_and_rewiring_invariants_hold_every_step() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let req = request(&checker);
        let mut planner = RrtStar::default();
        let mut checks = Checks::for_request(&req).unwrap();
        planner.tree.reset(req.start, &req.bounds, req.range);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut added = 0;
        for _ in 0..400 {
            let target = sample_uniform(&mut rng, &req.bounds);
            let Grow::Added(v) = planner.grow(&mut checks, &req, target) else { continue };
            added += 1;
            let t = &planner.tree;
            for i in 1..t.len() {
                let p = t.parent(i).unwrap();
                let expected = t.cost(p) + (t.point(i) - t.point(p)).norm();
                assert!((t.cost(i) - expected).abs() < 1e-9, "cost of {i} is not parent's + edge");
            }
            let pv = t.point(v);
            for &y in &planner.near {
                let y = y as usize;
                let edge = (t.point(y) - pv).norm();
                if checker.segment_free(t.point(y), pv) {
                    assert!(t.cost(v) <= t.cost(y) + edge + 1e-9, "vertex {y} is a cheaper free parent of {v}");
                    assert!(t.cost(y) <= t.cost(v) + edge + 1e-9, "vertex {y} was not rewired through {v}");
                }
            }
        }
        assert!(added > 100);
    }
}
