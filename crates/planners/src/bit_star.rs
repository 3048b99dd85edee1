//! BIT\*: Batch Informed Trees (Gammell, Srinivasa & Barfoot 2015, "Batch
//! Informed Trees (BIT\*): Sampling-based optimal planning via the
//! heuristically guided search of implicit random geometric graphs"),
//! with the expanded-vertex rule of their 2020 journal version.
//!
//! Costs are route lengths; `ĝ(x) = |x − start|`, `ĥ(x) = |goal − x|` and
//! `ĉ(v, x) = |x − v|` are their admissible straight-line estimates, `g(v)`
//! is a vertex's cost-to-come in the tree and `c_best` the best route's
//! cost (∞ before the first route).
//!
//! 1. Validate the request as every planner does. The tree holds the
//!    start; the goal is the first sample.
//! 2. Repeat, one batch of [`BATCH`] samples at a time:
//!    1. Stop when a route exists and `refine_samples` samples have been
//!       drawn since the batch that found the first one, or when the sample
//!       budget is spent or the time cap has passed.
//!    2. `prune`: drop the samples that cannot lie on a shorter route
//!       (`ĝ + ĥ ≥ c_best`). `sample` a batch: uniform in the bounds before
//!       the first route, then from the informed ellipse of `c_best`
//!       (Informed RRT\*'s direct sampling); keep the free ones.
//!    3. Put every vertex with `g + ĥ < c_best` on the vertex queue; the
//!       edge radius is RRT\*'s rule over the vertices and samples,
//!       `r = min(γ (ln q / q)^½, λ)`, the measure μ being the smaller of
//!       the bounds' area and the ellipse's.
//!    4. `expand_vertex` while the vertex queue's best key `g(v) + ĥ(v)` is
//!       no larger than the edge queue's best: queue the edges from `v` to
//!       the samples within `r` (only this batch's samples when `v` was
//!       expanded in an earlier batch) and, when `v` was never expanded, to
//!       the vertices within `r` it could make cheaper (the rewiring
//!       candidates); only edges with `ĝ(v) + ĉ + ĥ(x) < c_best`, keyed by
//!       `g(v) + ĉ + ĥ(x)`.
//!    5. Pop the best edge `(v, x)`; if its key is not below `c_best` the
//!       batch ends. It is taken when it can still help
//!       (`g(v) + ĉ + ĥ(x) < c_best`, `g(v) + ĉ < g(x)`) and is free (the
//!       one collision check): a sample joins the tree under `v` and goes
//!       on the vertex queue, a vertex is rewired under `v` with its
//!       subtree's costs. A new route to the goal lowers `c_best`; with
//!       `refine_samples = 0` the first one ends the search.
//! 3. Return the route root → goal, or `BudgetExhausted` (`TimeLimit`).
//!
//! Every edge is at most `r ≤ λ` long, so routes need no splitting. Queue
//! keys are computed when an entry is pushed and costs only fall, so a
//! stale key overestimates; entries are re-tested when popped. Tree
//! vertices are not pruned.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use indoorsim_core::{Point, Real};

use crate::grow::{finish, tree_planner};
use crate::informed_rrt_star::Focus;
use crate::nearest::NearestIndex;
use crate::params::{BitStarParams, Params};
use crate::planner::{Plan, PlanError, PlanRequest};
use crate::steer::{Checks, Stopwatch, sample_uniform};
use crate::tree::{NONE, Tree};

/// Samples per batch (SPEC §13).
pub(crate) const BATCH: u64 = 100;

/// The BIT\* planner (`bit-star`). Buffers are kept between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{BitStar, Bounds, PlanRequest, Planner, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// req.range = 3.0;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = BitStar::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// assert!(plan.route.windows(2).all(|w| (w[1] - w[0]).norm() <= 3.0));
/// ```
#[derive(Debug, Default)]
pub struct BitStar {
    params: BitStarParams,
    record_tree: bool,
    tree: Tree,
    /// Whether each tree vertex has been expanded (in any batch).
    expanded: Vec<bool>,
    /// The unconnected samples at the start of the batch, this batch's last.
    samples: Vec<Point>,
    /// The tree vertex each sample became, or [`NONE`].
    vertex_of: Vec<u32>,
    /// Radius queries over `samples` (rebuilt every batch).
    index: NearestIndex,
    vertex_queue: BinaryHeap<Queued>,
    edge_queue: BinaryHeap<Queued>,
    near: Vec<u32>,
}

impl BitStar {
    /// A BIT\* with `params`, validated.
    pub fn new(params: BitStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self::with_params(params))
    }

    /// A BIT\* with `params`, already validated.
    pub(crate) fn with_params(params: BitStarParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The current parameters.
    pub fn params(&self) -> &BitStarParams {
        &self.params
    }

    /// Steps 1–3 of the module doc.
    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        self.tree.reset(req.start, &req.bounds, req.range);
        if req.start == req.goal {
            return Ok(finish(vec![req.start], &[&self.tree], self.record_tree, 0, &checks, &watch));
        }
        let mut search = Search::new(self, req);
        let (goal, drawn) = search.run(&mut checks, rng, &watch)?;
        let mut route = Vec::new();
        self.tree.path_to(goal, &mut route);
        Ok(finish(route, &[&self.tree], self.record_tree, drawn, &checks, &watch))
    }
}

tree_planner!(
    BitStar,
    "bit-star",
    "batches of 100 samples searched best-first as an implicit graph, informed after the first route",
    "J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, Batch Informed Trees (BIT*): sampling-based optimal planning via \
     the heuristically guided search of implicit random geometric graphs, ICRA 2015"
);

/// A queue entry: its key and what it names (a vertex, or an edge from
/// vertex `from` to sample or vertex `to`). The heaps pop the smallest key,
/// ties by `from`, then `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Queued {
    key: Real,
    from: u32,
    to: Target,
}

/// The far end of a queued edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Target {
    /// A sample (index into the batch's samples), or none (vertex entries).
    Sample(u32),
    /// A tree vertex (a rewiring candidate).
    Vertex(u32),
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: `BinaryHeap` is a max-heap.
        other.key.total_cmp(&self.key).then(other.from.cmp(&self.from)).then(other.to.cmp(&self.to))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// One call's search state over the planner's buffers.
struct Search<'p, 'r> {
    bit: &'p mut BitStar,
    req: &'r PlanRequest<'r>,
    focus: Focus,
    c_best: Real,
    goal: Option<usize>,
    radius: Real,
    /// Where this batch's own samples start in `samples`.
    first_new: usize,
}

impl std::fmt::Debug for Search<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Search").field("c_best", &self.c_best).field("radius", &self.radius).finish()
    }
}

impl<'p, 'r> Search<'p, 'r> {
    fn new(bit: &'p mut BitStar, req: &'r PlanRequest<'r>) -> Self {
        bit.expanded.clear();
        bit.expanded.push(false);
        bit.samples.clear();
        bit.samples.push(req.goal);
        bit.vertex_of.clear();
        bit.vertex_queue.clear();
        bit.edge_queue.clear();
        let focus = Focus::new(req.start, req.goal);
        Self { bit, req, focus, c_best: Real::INFINITY, goal: None, radius: req.range, first_new: 0 }
    }

    fn g_hat(&self, p: Point) -> Real {
        (p - self.req.start).norm()
    }

    fn h_hat(&self, p: Point) -> Real {
        (self.req.goal - p).norm()
    }

    /// Step 2: batches until a stop; returns the goal vertex and the
    /// samples drawn.
    fn run(
        &mut self,
        checks: &mut Checks<'_>,
        rng: &mut dyn rand::Rng,
        watch: &Stopwatch,
    ) -> Result<(usize, u64), PlanError> {
        let budget = &self.req.budget;
        let (mut drawn, mut first_batch_end) = (0u64, None::<u64>);
        loop {
            // 2.1. The clock is read once per batch (the cap's check reads it at multiples of 64).
            let refined = first_batch_end.is_some_and(|f| drawn - f >= self.bit.params.refine_samples);
            let exhausted = drawn >= budget.max_samples;
            if refined || exhausted || watch.out_of_time(budget, 0) {
                return match self.goal {
                    Some(goal) => Ok((goal, drawn)),
                    None if exhausted => Err(PlanError::BudgetExhausted { samples: drawn }),
                    None => Err(Stopwatch::time_limit(budget, drawn)),
                };
            }
            let batch = BATCH.min(budget.max_samples - drawn);
            self.start_batch(checks, rng, batch);
            drawn += batch;
            self.search_batch(checks);
            if let Some(goal) = self.goal {
                if self.bit.params.refine_samples == 0 {
                    return Ok((goal, drawn));
                }
                first_batch_end.get_or_insert(drawn);
            }
        }
    }

    /// Steps 2.2–2.3: prune, sample, queue the vertices, set the radius.
    fn start_batch(&mut self, checks: &mut Checks<'_>, rng: &mut dyn rand::Rng, batch: u64) {
        let c_best = self.c_best;
        let (start, goal) = (self.req.start, self.req.goal);
        let bit = &mut *self.bit;
        let mut kept = 0;
        for s in 0..bit.samples.len() {
            let p = bit.samples[s];
            let connected = bit.vertex_of.get(s).is_some_and(|&v| v != NONE);
            if !connected && (p - start).norm() + (goal - p).norm() < c_best {
                bit.samples[kept] = p;
                kept += 1;
            }
        }
        bit.samples.truncate(kept);
        self.first_new = kept;
        let bounds = &self.req.bounds;
        for _ in 0..batch {
            let p =
                if c_best.is_finite() { self.focus.sample(rng, bounds, c_best) } else { sample_uniform(rng, bounds) };
            if checks.point(p) {
                bit.samples.push(p);
            }
        }
        bit.vertex_of.clear();
        bit.vertex_of.resize(bit.samples.len(), NONE);
        bit.index.reset(bounds.min, bounds.max, self.req.range);
        for &p in &bit.samples {
            bit.index.insert(p);
        }
        bit.vertex_queue.clear();
        bit.edge_queue.clear();
        for v in 0..bit.tree.len() {
            let key = bit.tree.cost(v) + (goal - bit.tree.point(v)).norm();
            if key < c_best {
                bit.vertex_queue.push(Queued { key, from: v as u32, to: Target::Sample(NONE) });
            }
        }
        let area = bounds.area().min(self.focus.ellipse_area(c_best));
        self.radius = bit.params.radius(bit.tree.len() + bit.samples.len(), area, self.req.range);
    }

    /// Steps 2.4–2.5 until the batch ends (or, with `refine_samples = 0`,
    /// the first route is found).
    fn search_batch(&mut self, checks: &mut Checks<'_>) {
        loop {
            while let Some(&top) = self.bit.vertex_queue.peek() {
                let best_edge = self.bit.edge_queue.peek().map_or(Real::INFINITY, |e| e.key);
                if top.key > best_edge {
                    break;
                }
                self.bit.vertex_queue.pop();
                if top.key >= self.c_best {
                    self.bit.vertex_queue.clear();
                    break;
                }
                self.expand_vertex(top.from as usize);
            }
            let Some(edge) = self.bit.edge_queue.pop() else { return };
            if edge.key >= self.c_best {
                return;
            }
            self.process(checks, edge);
            if self.goal.is_some() && self.bit.params.refine_samples == 0 {
                return;
            }
        }
    }

    /// Step 2.4 for vertex `v`.
    fn expand_vertex(&mut self, v: usize) {
        let bit = &mut *self.bit;
        let (vp, g) = (bit.tree.point(v), bit.tree.cost(v));
        let g_hat = (vp - self.req.start).norm();
        let goal = self.req.goal;
        let first = if bit.expanded[v] { self.first_new } else { 0 };
        bit.index.within(vp, self.radius, &mut bit.near);
        for &s in &bit.near {
            let x = bit.samples[s as usize];
            if (s as usize) < first || bit.vertex_of[s as usize] != NONE {
                continue;
            }
            let (c, h) = ((x - vp).norm(), (goal - x).norm());
            if g_hat + c + h < self.c_best {
                bit.edge_queue.push(Queued { key: g + c + h, from: v as u32, to: Target::Sample(s) });
            }
        }
        if !bit.expanded[v] {
            bit.tree.near(vp, self.radius, &mut bit.near);
            for &w in &bit.near {
                let wi = w as usize;
                if wi == v || bit.tree.parent(wi) == Some(v) || bit.tree.parent(v) == Some(wi) {
                    continue;
                }
                let x = bit.tree.point(wi);
                let (c, h) = ((x - vp).norm(), (goal - x).norm());
                if g_hat + c + h < self.c_best && g + c < bit.tree.cost(wi) {
                    bit.edge_queue.push(Queued { key: g + c + h, from: v as u32, to: Target::Vertex(w) });
                }
            }
            bit.expanded[v] = true;
        }
    }

    /// Step 2.5 for a popped edge.
    fn process(&mut self, checks: &mut Checks<'_>, edge: Queued) {
        let v = edge.from as usize;
        let (to, x) = match edge.to {
            Target::Sample(s) => match self.bit.vertex_of[s as usize] {
                NONE => (None, self.bit.samples[s as usize]),
                w => (Some(w as usize), self.bit.samples[s as usize]),
            },
            Target::Vertex(w) => (Some(w as usize), self.bit.tree.point(w as usize)),
        };
        let tree = &self.bit.tree;
        let vp = tree.point(v);
        let (c, h) = ((x - vp).norm(), self.h_hat(x));
        let through = tree.cost(v) + c;
        let g_x = to.map_or(Real::INFINITY, |w| tree.cost(w));
        if through + h >= self.c_best || through >= g_x || self.g_hat(vp) + c + h >= self.c_best {
            return;
        }
        if !checks.segment(vp, x) {
            return;
        }
        let bit = &mut *self.bit;
        let w = match to {
            Some(w) => {
                bit.tree.reparent(w, v, through);
                bit.tree.propagate_lengths(w);
                w
            }
            None => {
                let w = bit.tree.add(x, v, through);
                bit.expanded.push(false);
                if let Target::Sample(s) = edge.to {
                    bit.vertex_of[s as usize] = w as u32;
                }
                bit.vertex_queue.push(Queued { key: through + h, from: w as u32, to: Target::Sample(NONE) });
                w
            }
        };
        if x == self.req.goal && self.goal.is_none() {
            self.goal = Some(w);
        }
        if let Some(goal) = self.goal {
            self.c_best = bit.tree.cost(goal);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use crate::planner::{Planner, route_length};
    use crate::test_support::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn bit_star_two_rooms_returns_valid_routes_within_budget() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut planner = BitStar::default();
        for seed in 0..5 {
            let plan = planner.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&plan, &req, &checker);
            assert!(plan.stats.iterations.is_multiple_of(BATCH));
            assert!(plan.stats.tree_size >= plan.route.len());
        }
    }

    #[test]
    fn bit_star_first_solution_mode_stops_in_the_first_successful_batch_and_refining_never_lengthens() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let req = request(&checker);
        let mut first = BitStar::new(BitStarParams { refine_samples: 0, ..BitStarParams::DEFAULT }).unwrap();
        let mut refined = BitStar::default();
        for seed in 0..5 {
            let a = first.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let b = refined.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&a, &req, &checker);
            assert!(route_length(&b.route) <= route_length(&a.route) + 1e-9);
            assert_eq!(b.stats.iterations, a.stats.iterations + BitStarParams::DEFAULT.refine_samples);
        }
    }

    #[test]
    fn bit_star_is_reproducible_with_fresh_or_reused_buffers() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut reused = BitStar::default();
        for seed in 0..4 {
            let a = reused.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let b = BitStar::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_eq!(
                (a.route, a.stats.iterations, a.stats.tree_size),
                (b.route, b.stats.iterations, b.stats.tree_size)
            );
        }
    }

    #[test]
    fn bit_star_start_on_the_goal_and_sealed_goal() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let mut req = request(&checker);
        req.goal = req.start;
        let plan = BitStar::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
        assert_eq!(plan.route, vec![req.start]);
        // A wall without a door: no route within a small budget.
        let mut sealed = two_rooms();
        for y in 18..22 {
            sealed.cells_mut()[y * 60 + 30] = 1;
        }
        let checker = BruteForceChecker::new(sealed, 0.0);
        let mut req = request(&checker);
        req.budget.max_samples = 950;
        let err = BitStar::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(1)).unwrap_err();
        assert_eq!(err, PlanError::BudgetExhausted { samples: 950 });
    }
}
