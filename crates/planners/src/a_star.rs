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
//!    smallest `(f, g)` (`g` = cost to the goal, `f = g + h`, `h` the
//!    octile distance to the start's cell), expand it — relax its moves and,
//!    if the start links to it, the start — until the start itself is
//!    popped. Smaller `g` first among equal `f` makes every vertex of every
//!    cheapest route expanded by then, so their costs are exact and the
//!    route is the canonical one D\* Lite also returns. Searching from the
//!    goal is what D\* Lite does, so the two agree on ties.
//! 4. The route: start, cell centres of the canonical cheapest path with
//!    collinear ones dropped, goal, split into pieces of at most λ.
//! 5. The open list empties first → `NoGridRoute`; the time cap passes →
//!    `TimeLimit`. There are no samples: each vertex is expanded at most
//!    once, so the sample budget does not apply and a call's work is bounded
//!    by the map's size.
//!
//! Statistics: `iterations` = vertices expanded, `tree_size` = vertices
//! reached (given a cost), `collision_checks` = the endpoint checks (the
//! cells' contract makes every move free without one).

use crate::grid_search::{Endpoint, Graph, INF, Queue, Stamped, add, canonical_path, grid_of, one_point, route};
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
    /// Cost to the goal per vertex (the start is vertex `width · height`).
    /// No closed set: with a consistent heuristic an expanded vertex's cost
    /// is final, so no relaxation lowers it and its one queue entry whose
    /// key matches is popped once.
    g: Stamped<u64>,
    open: Queue<(u64, u64)>,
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
        self.g.reset(s + 1, INF);
        self.open.clear();
        let (mut expanded, mut reached) = (0u64, 0usize);
        let heuristic = |v: usize| if v == s { 0 } else { start.heuristic(&graph, v) };
        for &(v, c) in &goal.links {
            relax(&mut self.g, &mut self.open, v, c, heuristic(v), &mut reached);
        }
        loop {
            let Some(((_, cost), v)) = self.open.pop() else {
                return Err(PlanError::NoGridRoute { expanded });
            };
            if cost != self.g.get(v) {
                continue;
            }
            if v == s {
                break;
            }
            if watch.out_of_time(&req.budget, expanded) {
                return Err(Stopwatch::time_limit(&req.budget, expanded));
            }
            expanded += 1;
            if let Some(c) = start.link_cost(v) {
                relax(&mut self.g, &mut self.open, s, add(cost, c), 0, &mut reached);
            }
            let (g, open) = (&mut self.g, &mut self.open);
            graph.for_each_move_at(v, |n, c, cell| {
                relax(g, open, n, add(cost, c), start.heuristic_at(cell), &mut reached);
            });
        }
        let g = &self.g;
        canonical_path(&graph, &start, &goal, |v| g.get(v), &mut self.path)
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

/// Lowers the cost of `v` to `cost` if that is cheaper and queues it with
/// key `(cost + h, cost)`; counts a first cost in `reached`.
fn relax(g: &mut Stamped<u64>, open: &mut Queue<(u64, u64)>, v: usize, cost: u64, h: u64, reached: &mut usize) {
    if cost < g.get(v) {
        *reached += usize::from(!g.is_set(v));
        g.set(v, cost);
        open.push((add(cost, h), cost), v);
    }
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
