//! A\*: the cheapest 8-connected route over the inflated cells, with the
//! octile heuristic and no corner cutting (Hart, Nilsson & Raphael 1968;
//! the grid, costs, endpoints and route rule of `grid_search.rs`).
//!
//! 1. Validate the request as every planner does (start, goal, footprint);
//!    get the checker's [`GridCells`](crate::collision::GridCells) view
//!    (`NoGrid` without one).
//! 2. Join the goal and the start to the graph (their cells, or the free
//!    neighbours when their cell is blocked).
//! 3. Search from the goal toward the start: pop the open vertex of
//!    smallest `f = g + h` (`g` = cost to the goal, `h` the octile distance
//!    to the start's cell) from a radix heap (`f` never decreases), expand
//!    it — relax its moves and, if the start links to it, the start's cost
//!    — until the smallest `f` exceeds the start's cost. Every vertex with
//!    `f` up to the optimum is expanded by then (as if the start were queued
//!    last among equal keys), so the costs on every cheapest route are exact
//!    and the route is the canonical one D\* Lite also returns. Searching
//!    from the goal is what D\* Lite does, so the two agree on ties.
//! 4. The route: start, cell centres of the canonical cheapest path with
//!    collinear ones dropped, goal, split into pieces of at most λ.
//! 5. The open list empties with no cost at the start → `NoGridRoute`;
//!    the time cap passes →
//!    `TimeLimit`. There are no samples: each vertex is expanded at most
//!    once, so the sample budget does not apply and a call's work is bounded
//!    by the map's size.
//!
//! Statistics: `iterations` = vertices expanded, `tree_size` = vertices
//! reached (given a cost), `collision_checks` = the endpoint checks (the
//! cells' contract makes every move free without one).

use crate::grid_search::{BitSet, Endpoint, Graph, INF, RadixHeap, add, canonical_path, grid_of, one_point, route};
use crate::params::{GridParams, Params};
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo};
use crate::steer::{Checks, Stopwatch};

/// The A\* planner (`a-star`). Buffers are kept between calls (nothing of
/// the search itself).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{AStar, Bounds, PlanRequest, Planner, collision::GridDda};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = GridDda::new(&grid, 0.0).unwrap();
/// let req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// let plan = AStar::default().plan(&req, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1)).unwrap();
/// assert_eq!(plan.route.first(), Some(&req.start));
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// // Over the block: 3 diagonal and 4 straight moves (no corner is cut).
/// assert!((plan.length() - (4.0 + 3.0 * 2f64.sqrt())).abs() < 1e-6);
/// ```
#[derive(Debug, Default)]
pub struct AStar {
    params: GridParams,
    /// Cost to the goal per vertex (the start is vertex `width · height`),
    /// reached and expanded sets.
    labels: Labels,
    /// Open vertices by `f = g + h` (never decreasing from pop to pop); an
    /// entry of an expanded vertex is stale. A vertex's first entry to pop
    /// is its latest (a cost is only ever lowered, so `f` with it), so its
    /// cost is read from the labels, not stored.
    open: RadixHeap<u32>,
    path: Vec<usize>,
}

impl AStar {
    /// A\* with its (empty) parameter set.
    pub fn with_params(params: GridParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// Its parameters.
    pub fn params(&self) -> &GridParams {
        &self.params
    }

    fn search(&mut self, req: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        let graph = Graph::new(grid_of(self, req)?);
        if req.start == req.goal {
            return Ok(one_point(req, &checks, &watch));
        }
        let goal = Endpoint::new(&graph, &mut checks, req.goal);
        let start = Endpoint::new(&graph, &mut checks, req.start);
        let s = graph.len();
        self.labels.reset(s + 1);
        self.open.clear();
        let (mut expanded, mut reached) = (0u64, 0usize);
        for &(v, c) in &goal.links {
            relax(&mut self.labels, &mut self.open, v, c, || start.heuristic(&graph, v), &mut reached);
        }
        // The start is not queued: every vertex of `f` up to its cost comes
        // before it (ties by smaller `g`, then by vertex, and it is the last
        // vertex), so the search ends at the first larger `f`.
        while let Some((f, v)) = self.open.pop() {
            if f > self.labels.cost(s) {
                break;
            }
            let v = v as usize;
            if self.labels.closed.contains(v) {
                continue;
            }
            let cost = self.labels.g[v];
            if watch.out_of_time(&req.budget, expanded) {
                return Err(Stopwatch::time_limit(&req.budget, expanded));
            }
            self.labels.closed.insert(v);
            expanded += 1;
            if let Some(c) = start.link_cost(v) {
                let to_start = add(cost, c);
                if to_start < self.labels.cost(s) {
                    reached += usize::from(self.labels.reached.insert(s));
                    self.labels.g[s] = to_start;
                }
            }
            let (labels, open) = (&mut self.labels, &mut self.open);
            graph.for_each_move_at(v, |n, c, cell| {
                relax(labels, open, n, add(cost, c), || start.heuristic_at(cell), &mut reached);
            });
        }
        if self.labels.cost(s) >= INF {
            return Err(PlanError::NoGridRoute { expanded });
        }
        let labels = &self.labels;
        canonical_path(&graph, &start, &goal, |v| labels.cost(v), &mut self.path)
            .ok_or(PlanError::NoGridRoute { expanded })?;
        let route = route(req.start, self.path.iter().map(|&v| graph.centre(v)), req.goal, req.range);
        let stats = PlanStats {
            iterations: expanded,
            tree_size: reached,
            collision_checks: checks.count,
            time_s: watch.elapsed_s(),
        };
        Ok(Plan { route, stats, tree: None })
    }
}

/// A\*'s per-vertex state, laid out for the cache: the closed and reached
/// sets are bits (a map's worth fits in the second-level cache, and every
/// relaxation reads them), costs are read only for reached vertices, so
/// nothing is cleared per call but the bits.
#[derive(Debug, Default)]
struct Labels {
    /// Cost to the goal, valid where `reached` holds.
    g: Vec<u64>,
    /// Vertices given a cost in this search.
    reached: BitSet,
    /// Vertices expanded in this search (their cost is final).
    closed: BitSet,
}

impl Labels {
    /// Starts a search over `n` vertices: none reached or closed.
    fn reset(&mut self, n: usize) {
        self.g.resize(n, INF);
        self.reached.reset(n);
        self.closed.reset(n);
    }

    /// The cost of `v`: [`INF`] unless reached.
    #[inline]
    fn cost(&self, v: usize) -> u64 {
        if self.reached.contains(v) { self.g[v] } else { INF }
    }
}

/// Lowers the cost of `v` to `cost` if that is cheaper and `v` is not
/// expanded (an expanded vertex's cost is final under a consistent
/// heuristic), then queues it with key `cost + h` (`h` computed only then);
/// counts a first cost in `reached`.
#[inline]
fn relax(
    labels: &mut Labels,
    open: &mut RadixHeap<u32>,
    v: usize,
    cost: u64,
    h: impl FnOnce() -> u64,
    reached: &mut usize,
) {
    if labels.closed.contains(v) {
        return;
    }
    if labels.reached.insert(v) {
        *reached += 1;
    } else if cost >= labels.g[v] {
        return;
    }
    labels.g[v] = cost;
    open.push(add(cost, h()), v as u32);
}

impl Planner for AStar {
    fn name(&self) -> &'static str {
        "a-star"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: "a-star",
            summary: "8-connected A* over the inflated cells, octile heuristic, no corner cutting; \
                      route = cell centres with collinear points dropped, split at λ",
            reference: "P. E. Hart, N. J. Nilsson, B. Raphael, A formal basis for the heuristic determination of \
                        minimum cost paths, 1968",
            params: self.params.describe(),
        }
    }

    fn plan(&mut self, req: &PlanRequest<'_>, _rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        self.search(req)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BruteForceChecker, GridDda};
    use crate::test_support::{assert_valid, request, two_rooms};
    use indoorsim_core::Point;
    use rand::SeedableRng;

    fn plan(req: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        AStar::default().plan(req, &mut rand_chacha::ChaCha8Rng::seed_from_u64(0))
    }

    #[test]
    fn route_through_the_door_is_valid_and_drops_collinear_centres() {
        let checker = GridDda::from_raw(&two_rooms(), 1.0).unwrap();
        let req = request(&checker);
        let plan = plan(&req).unwrap();
        assert_valid(&plan, &req, &BruteForceChecker::new(two_rooms(), 1.0));
        // Corners of the cell path only: at most a few before splitting at λ = 10.
        assert!(plan.route.len() < 12, "{:?}", plan.route);
        assert!(plan.stats.iterations > 0 && plan.stats.tree_size as u64 >= plan.stats.iterations);
    }

    #[test]
    fn sealed_goal_is_no_grid_route_and_a_parry_checker_is_no_grid() {
        let mut grid = two_rooms();
        grid.cells_mut()[18 * 60 + 30..].iter_mut().step_by(60).take(4).for_each(|c| *c = 1);
        let checker = GridDda::new(&grid, 0.0).unwrap();
        assert!(matches!(plan(&request(&checker)), Err(PlanError::NoGridRoute { expanded }) if expanded > 0));
        let exact = BruteForceChecker::new(grid, 0.0);
        assert_eq!(plan(&request(&exact)), Err(PlanError::NoGrid { planner: "a-star".into() }));
    }

    #[test]
    fn start_equal_to_goal_is_a_one_point_route() {
        let checker = GridDda::new(&two_rooms(), 0.0).unwrap();
        let mut req = request(&checker);
        req.goal = req.start;
        assert_eq!(plan(&req).unwrap().route, [req.start]);
        req.start = Point::new(5.5, 5.5);
        req.goal = req.start;
        assert_eq!(plan(&req).unwrap().route, [req.start]);
    }
}
