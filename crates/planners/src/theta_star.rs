//! Theta\*: A\* on the same grid whose vertices may take any ancestor in
//! line of sight as parent, so routes leave the 45° directions (Nash,
//! Daniel, Koenig & Felner 2007, "Theta\*: any-angle path planning on
//! grids", basic Theta\*).
//!
//! 1. Validate the request and get the cells as A\* does; join the start and
//!    the goal to the graph (`grid_search.rs`).
//! 2. Search from the start: `g(start) = 0`, `parent(start) = start`. Pop
//!    the open vertex of smallest `f = g + h` (`h` = straight-line distance
//!    to the goal); stop when it is the goal.
//! 3. Expand it (`s`): for each neighbour `s'` not yet expanded (its moves,
//!    the goal if `s` links to it), `update_vertex`: if `parent(s)` sees
//!    `s'` — line of sight = the planner's segment check, counted — then
//!    path 2: `g(parent(s)) + |parent(s) s'|` with parent `parent(s)`;
//!    otherwise path 1: `g(s) + c(s, s')` with parent `s`; keep the cheaper
//!    than the current `g(s')`.
//! 4. The route: start, the parents from the goal back, goal, split into
//!    pieces of at most λ. Every edge is either a move, a link, or was seen
//!    free.
//! 5. The open list empties → `NoGridRoute`; the time cap → `TimeLimit`; no
//!    sample budget (each vertex is expanded once).
//!
//! Never longer than A\*'s route on the same request: with a consistent
//! heuristic every expanded vertex's `g` is at most its 8-connected
//! distance (each relaxation is at most `g(s) + c(s, s')`).
//!
//! Statistics: `iterations` = vertices expanded, `tree_size` = vertices
//! reached, `collision_checks` = endpoint and line-of-sight checks.

use indoorsim_core::{Point, Real};

use crate::grid_search::{DIAGONAL, Endpoint, Graph, Queue, STRAIGHT, Stamped, grid_of, one_point, route};
use crate::params::{GridParams, Params};
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, TreeSnapshot};
use crate::steer::{Checks, Stopwatch};

/// The Theta\* planner (`theta-star`). Buffers are kept between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, ThetaStar, collision::GridDda};
/// use rand::SeedableRng;
/// let checker = GridDda::new(&OccupancyGrid::new_free(20, 10), 0.0).unwrap();
/// let req = PlanRequest::new(&checker, Point::new(0.5, 0.5), Point::new(19.5, 5.5), Bounds::of_map(20, 10));
/// let plan = ThetaStar::default().plan(&req, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1)).unwrap();
/// // Free space: the straight line.
/// assert_eq!(plan.route, [req.start, req.goal]);
/// ```
#[derive(Debug, Default)]
pub struct ThetaStar {
    params: GridParams,
    record_tree: bool,
    /// Cost from the start (the start is vertex `n`, the goal `n + 1`).
    g: Stamped<Real>,
    parent: Stamped<u32>,
    closed: Stamped<bool>,
    open: Queue<(u64, u32)>,
    reached: Vec<usize>,
}

/// Orders non-negative costs by their bits (the same order as the values).
fn key(f: Real) -> u64 {
    f.to_bits()
}

impl ThetaStar {
    /// Theta\* with its (empty) parameter set.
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
        let start = Endpoint::new(&graph, &mut checks, req.start);
        let goal = Endpoint::new(&graph, &mut checks, req.goal);
        let (s, t) = (graph.len(), graph.len() + 1);
        let point = |v: usize| match v {
            _ if v == s => req.start,
            _ if v == t => req.goal,
            _ => graph.centre(v),
        };
        self.g.reset(t + 1, Real::INFINITY);
        self.parent.reset(t + 1, u32::MAX);
        self.closed.reset(t + 1, false);
        self.open.clear();
        self.reached.clear();
        self.g.set(s, 0.0);
        self.parent.set(s, s as u32);
        self.reached.push(s);
        self.open.push((key((req.goal - req.start).norm()), 0), s);
        let mut expanded = 0u64;
        let mut successors: Vec<(usize, Real)> = Vec::with_capacity(9);
        loop {
            let Some(((_, _), v)) = self.open.pop() else {
                return Err(PlanError::NoGridRoute { expanded });
            };
            if self.closed.get(v) {
                continue;
            }
            if v == t {
                break;
            }
            if watch.out_of_time(&req.budget, expanded) {
                return Err(Stopwatch::time_limit(&req.budget, expanded));
            }
            self.closed.set(v, true);
            expanded += 1;
            successors.clear();
            if v == s {
                successors.extend(start.links.iter().map(|&(n, _)| (n, (graph.centre(n) - req.start).norm())));
            } else {
                if goal.link_cost(v).is_some() {
                    successors.push((t, (req.goal - graph.centre(v)).norm()));
                }
                graph.for_each_move(v, |n, c| {
                    successors.push((n, if c == STRAIGHT { 1.0 } else { std::f64::consts::SQRT_2 }));
                    debug_assert!(c == STRAIGHT || c == DIAGONAL);
                });
            }
            for &(n, c) in &successors {
                if !self.closed.get(n) {
                    self.update_vertex(&mut checks, &point, v, n, c, req.goal);
                }
            }
        }
        let mut corners = Vec::with_capacity(32);
        let mut v = self.parent.get(t) as usize;
        while v != s {
            corners.push(point(v));
            v = self.parent.get(v) as usize;
        }
        corners.reverse();
        let tree = self.record_tree.then(|| TreeSnapshot {
            edges: self
                .reached
                .iter()
                .filter(|&&v| v != s)
                .map(|&v| (point(self.parent.get(v) as usize), point(v)))
                .collect(),
        });
        let stats = PlanStats {
            iterations: expanded,
            tree_size: self.reached.len(),
            collision_checks: checks.count,
            time_s: watch.elapsed_s(),
        };
        Ok(Plan { route: route(req.start, corners, req.goal, req.range), stats, tree })
    }

    /// Step 3: path 2 through `parent(v)` when it sees `n`, else path 1.
    fn update_vertex(
        &mut self,
        checks: &mut Checks<'_>,
        point: &impl Fn(usize) -> Point,
        v: usize,
        n: usize,
        cost: Real,
        goal: Point,
    ) {
        let p = self.parent.get(v) as usize;
        let (via, g) = if p != v && checks.segment(point(p), point(n)) {
            (p, self.g.get(p) + (point(n) - point(p)).norm())
        } else {
            (v, self.g.get(v) + cost)
        };
        if g < self.g.get(n) {
            if !self.g.is_set(n) {
                self.reached.push(n);
            }
            self.g.set(n, g);
            self.parent.set(n, via as u32);
            self.open.push((key(g + (goal - point(n)).norm()), n as u32), n);
        }
    }
}

impl Planner for ThetaStar {
    fn name(&self) -> &'static str {
        "theta-star"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: "theta-star",
            summary: "basic Theta*: A* over the inflated cells whose vertices take any ancestor in line of sight \
                      (the segment checker) as parent; any-angle routes split at λ",
            reference: "A. Nash, K. Daniel, S. Koenig, A. Felner, Theta*: any-angle path planning on grids, 2007",
            params: self.params.describe(),
        }
    }

    fn set_record_tree(&mut self, on: bool) {
        self.record_tree = on;
    }

    fn plan(&mut self, req: &PlanRequest<'_>, _rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        self.search(req)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::AStar;
    use crate::collision::{BruteForceChecker, GridDda};
    use crate::test_support::{assert_valid, request, two_rooms};
    use rand::SeedableRng;

    #[test]
    fn route_through_the_door_is_valid_and_no_longer_than_a_star() {
        let checker = GridDda::from_raw(&two_rooms(), 1.0).unwrap();
        let req = request(&checker);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let theta = ThetaStar::default().plan(&req, &mut rng).unwrap();
        assert_valid(&theta, &req, &BruteForceChecker::new(two_rooms(), 1.0));
        let a = AStar::default().plan(&req, &mut rng).unwrap();
        assert!(theta.length() <= a.length() + 1e-9, "{} > {}", theta.length(), a.length());
        assert!(theta.length() < a.length() - 1.0, "any-angle is shorter here");
    }
}
