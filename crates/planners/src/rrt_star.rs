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
//!    while refining), or `BudgetExhausted` (`TimeLimit` when the budget's
//!    time cap passes first).

use indoorsim_core::{Point, Real};

use crate::grow::{Join, finish, goal_from_start, grow, route_to, tree_planner};
use crate::params::{Params, RrtStarParams};
use crate::planner::{Plan, PlanError, PlanRequest};
use crate::steer::{Checks, Stopwatch, sample};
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
    neighbours: Neighbours,
    goal_parents: Vec<u32>,
}

impl RrtStar {
    /// An RRT* with `params`, validated.
    pub fn new(params: RrtStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self::with_params(params))
    }

    /// An RRT* with `params`, already validated.
    pub(crate) fn with_params(params: RrtStarParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The current parameters.
    pub fn params(&self) -> &RrtStarParams {
        &self.params
    }

    /// Steps 1–3 of the module doc.
    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        self.tree.reset(req.start, &req.bounds, req.range);
        let mut join = Star::new(Lengths, &self.params, req, &mut self.neighbours);
        let (last, iterations) = refine(
            &mut self.tree,
            &mut checks,
            &mut join,
            req,
            rng,
            &self.params,
            &mut self.goal_parents,
            &watch,
            |_, _, tree, goal_parents| cheapest_goal_parent(tree, goal_parents, req.goal),
            plain_sample(req, &self.params),
        )?;
        let route = route_to(&self.tree, last, req.goal);
        Ok(finish(route, &[&self.tree], self.record_tree, iterations, &checks, &watch))
    }
}

tree_planner!(
    RrtStar,
    "rrt-star",
    "RRT with choose-best-parent and rewiring; refines after the first route",
    "S. Karaman, E. Frazzoli, Sampling-based algorithms for optimal motion planning, IJRR 2011"
);

/// What RRT*'s two steps need to know about costs: RRT* uses path length
/// ([`Lengths`]), RRT-Dynamic arrival time.
pub(crate) trait Costs {
    /// Whether the edge from the nearest vertex is checked before `near`
    /// (RRT*'s order: it is then `choose_parent`'s fallback, not checked
    /// again) or only as one of the candidates (RRT-Dynamic).
    const NEAREST_CHECKED_FIRST: bool;

    /// Cost of reaching `q` through vertex `i`.
    fn via(&self, tree: &Tree, i: usize, q: Point) -> Real;

    /// Whether the edge from vertex `i` to `q` is free.
    fn edge_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, i: usize, q: Point) -> bool;

    /// Adds the vertex `p` under `parent` at cost `cost`.
    fn add(&mut self, tree: &mut Tree, p: Point, parent: usize, cost: Real) -> usize {
        tree.add(p, parent, cost)
    }

    /// `rewire` one near vertex `x`: moves it under `v` when that is cheaper
    /// (and allowed) through a free edge, updating its subtree.
    fn rewire_one(&mut self, checks: &mut Checks<'_>, tree: &mut Tree, v: usize, x: usize);
}

/// RRT*'s costs: path length, static edges.
#[derive(Debug)]
pub(crate) struct Lengths;

impl Costs for Lengths {
    const NEAREST_CHECKED_FIRST: bool = true;

    fn via(&self, tree: &Tree, i: usize, q: Point) -> Real {
        tree.cost(i) + (q - tree.point(i)).norm()
    }

    fn edge_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, i: usize, q: Point) -> bool {
        checks.segment(tree.point(i), q)
    }

    fn rewire_one(&mut self, checks: &mut Checks<'_>, tree: &mut Tree, v: usize, x: usize) {
        let c = self.via(tree, v, tree.point(x));
        if c < tree.cost(x) && checks.segment(tree.point(v), tree.point(x)) {
            tree.reparent(x, v, c);
            tree.propagate_lengths(x);
        }
    }
}

/// The buffers of `near` and `choose_parent`, kept across calls.
#[derive(Debug, Default)]
pub(crate) struct Neighbours {
    near: Vec<u32>,
    candidates: Vec<(Real, u32)>,
}

/// RRT*'s [`Join`] over costs `C`: `near`, `choose_parent`, add, `rewire`
/// (steps 2.2–2.5 of the module doc).
#[derive(Debug)]
pub(crate) struct Star<'b, C> {
    pub(crate) costs: C,
    params: &'b RrtStarParams,
    area: Measure<'b>,
    range: Real,
    neighbours: &'b mut Neighbours,
}

/// The measure μ (cells²) in the `near` radius rule: the bounds' area
/// (RRT\*, RRT-Dynamic), or a value the sampler updates (Informed RRT\*'s
/// measure of the informed set, OMPL's "pruned measure").
#[derive(Debug, Clone, Copy)]
pub(crate) enum Measure<'b> {
    /// A fixed area.
    Fixed(Real),
    /// The current value of a shared cell.
    Shared(&'b std::cell::Cell<Real>),
}

impl Measure<'_> {
    fn get(self) -> Real {
        match self {
            Self::Fixed(a) => a,
            Self::Shared(a) => a.get(),
        }
    }
}

impl<'b, C: Costs> Star<'b, C> {
    /// The join of one call of `req`.
    pub(crate) fn new(
        costs: C,
        params: &'b RrtStarParams,
        req: &PlanRequest<'_>,
        neighbours: &'b mut Neighbours,
    ) -> Self {
        Self { costs, params, area: Measure::Fixed(req.bounds.area()), range: req.range, neighbours }
    }

    /// The join of one call of `req` whose radius rule reads its measure
    /// from `area` at every sample.
    pub(crate) fn with_measure(
        costs: C,
        params: &'b RrtStarParams,
        req: &PlanRequest<'_>,
        neighbours: &'b mut Neighbours,
        area: &'b std::cell::Cell<Real>,
    ) -> Self {
        Self { costs, params, area: Measure::Shared(area), range: req.range, neighbours }
    }
}

impl<C: Costs> Join for Star<'_, C> {
    fn edge_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, i: usize, q: Point) -> bool {
        self.costs.edge_free(checks, tree, i, q)
    }

    fn join(&mut self, checks: &mut Checks<'_>, tree: &mut Tree, nearest: usize, new: Point) -> Option<usize> {
        if C::NEAREST_CHECKED_FIRST && !self.costs.edge_free(checks, tree, nearest, new) {
            return None;
        }
        let radius = self.params.radius(tree.len() + 1, self.area.get(), self.range);
        let Neighbours { near, candidates } = &mut *self.neighbours;
        tree.near(new, radius, near);
        let (cost, parent) = choose_parent(&mut self.costs, checks, tree, near, nearest, new, candidates)?;
        let node = self.costs.add(tree, new, parent, cost);
        rewire(&mut self.costs, checks, tree, near, node, parent);
        Some(node)
    }
}

/// `choose_parent`: among the `near` vertices and `nearest`, in increasing
/// cost through them (then index), the first with a free edge to `new`;
/// returns its cost and index. With [`Costs::NEAREST_CHECKED_FIRST`] only
/// vertices cheaper than the nearest are tried and the nearest is the
/// fallback (OMPL's delayed collision checking); otherwise `None` when no
/// edge is free.
pub(crate) fn choose_parent<C: Costs>(
    costs: &mut C,
    checks: &mut Checks<'_>,
    tree: &Tree,
    near: &[u32],
    nearest: usize,
    new: Point,
    candidates: &mut Vec<(Real, u32)>,
) -> Option<(Real, usize)> {
    let via_nearest = costs.via(tree, nearest, new);
    candidates.clear();
    candidates.push((via_nearest, nearest as u32));
    for &i in near {
        let i = i as usize;
        if i == nearest {
            continue;
        }
        let c = costs.via(tree, i, new);
        if !C::NEAREST_CHECKED_FIRST || c < via_nearest {
            candidates.push((c, i as u32));
        }
    }
    candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    candidates
        .iter()
        .map(|&(c, i)| (c, i as usize))
        .find(|&(_, i)| (C::NEAREST_CHECKED_FIRST && i == nearest) || costs.edge_free(checks, tree, i, new))
}

/// `rewire`: offers every `near` vertex but the root and `node`'s `parent`
/// a cheaper way through `node` ([`Costs::rewire_one`]).
pub(crate) fn rewire<C: Costs>(
    costs: &mut C,
    checks: &mut Checks<'_>,
    tree: &mut Tree,
    near: &[u32],
    node: usize,
    parent: usize,
) {
    for &x in near {
        let x = x as usize;
        if x != parent && x != 0 {
            costs.rewire_one(checks, tree, node, x);
        }
    }
}

/// RRT*'s sampler for [`refine`]: the goal with probability `goal_bias`,
/// else uniform in the request's bounds.
pub(crate) fn plain_sample<'a>(
    req: &'a PlanRequest<'_>,
    params: &'a RrtStarParams,
) -> impl FnMut(&mut dyn rand::Rng, &Tree, &[u32]) -> Point + 'a {
    move |rng, _, _| sample(rng, &req.bounds, req.goal, params.goal_bias)
}

/// The goal parent with the cheapest route (cost-to-come + goal edge).
pub(crate) fn cheapest_goal_parent(tree: &Tree, goal_parents: &[u32], goal: Point) -> Option<usize> {
    let goal_cost = |&v: &u32| tree.cost(v as usize) + (goal - tree.point(v as usize)).norm();
    goal_parents.iter().min_by(|a, b| goal_cost(a).total_cmp(&goal_cost(b))).map(|&v| v as usize)
}

/// Steps 1–3 of RRT*'s loop, shared with RRT-Dynamic and Informed RRT*: try
/// the goal from the start, then `draw` a sample (RRT*'s [`plain_sample`],
/// or Informed RRT*'s, which sees the tree and the goal parents found so
/// far) and [`grow`] until `refine_samples` samples after
/// the first solution, the sample budget or the time cap; remember every
/// vertex with a free goal edge. `extract` then picks the goal parent of
/// the route (`None` drops the solutions and the search goes on while
/// budget remains). Returns that vertex and the samples drawn.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine<J: Join>(
    tree: &mut Tree,
    checks: &mut Checks<'_>,
    join: &mut J,
    req: &PlanRequest<'_>,
    rng: &mut dyn rand::Rng,
    params: &RrtStarParams,
    goal_parents: &mut Vec<u32>,
    watch: &Stopwatch,
    mut extract: impl FnMut(&mut J, &mut Checks<'_>, &Tree, &mut Vec<u32>) -> Option<usize>,
    mut draw: impl FnMut(&mut dyn rand::Rng, &Tree, &[u32]) -> Point,
) -> Result<(usize, u64), PlanError> {
    goal_parents.clear();
    let mut first_solution: Option<u64> = None;
    if goal_from_start(tree, checks, join, req) {
        goal_parents.push(0);
        first_solution = Some(0);
    }
    let mut iterations = 0;
    loop {
        let refined = first_solution.is_some_and(|f| iterations >= f.saturating_add(params.refine_samples));
        let exhausted = iterations >= req.budget.max_samples;
        let timed_out = !(refined || exhausted) && watch.out_of_time(&req.budget, iterations);
        if refined || exhausted || timed_out {
            if let Some(last) = extract(join, checks, tree, goal_parents) {
                return Ok((last, iterations));
            }
            if exhausted {
                return Err(PlanError::BudgetExhausted { samples: iterations });
            }
            if timed_out {
                return Err(Stopwatch::time_limit(&req.budget, iterations));
            }
            first_solution = None;
        }
        iterations += 1;
        let target = draw(rng, tree, goal_parents);
        if let Some(v) = grow(tree, checks, join, req, target) {
            if !goal_parents.contains(&(v as u32)) {
                goal_parents.push(v as u32);
            }
            first_solution.get_or_insert(iterations);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BruteForceChecker, CollisionChecker};
    use crate::grow::extend;
    use crate::planner::{Planner, route_length};
    use crate::steer::sample_uniform;
    use crate::test_support::*;
    use crate::tree::Extend;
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
        let params = RrtStarParams::default();
        let mut neighbours = Neighbours::default();
        let mut tree = Tree::default();
        let mut checks = Checks::for_request(&req).unwrap();
        tree.reset(req.start, &req.bounds, req.range);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut added = 0;
        for _ in 0..400 {
            let target = sample_uniform(&mut rng, &req.bounds);
            let mut join = Star::new(Lengths, &params, &req, &mut neighbours);
            let Extend::Advanced(v) = extend(&mut tree, &mut checks, &mut join, target, req.range, req.goal) else {
                continue;
            };
            added += 1;
            let t = &tree;
            for i in 1..t.len() {
                let p = t.parent(i).unwrap();
                let expected = t.cost(p) + (t.point(i) - t.point(p)).norm();
                assert!((t.cost(i) - expected).abs() < 1e-9, "cost of {i} is not parent's + edge");
            }
            let pv = t.point(v);
            for &y in &neighbours.near {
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
