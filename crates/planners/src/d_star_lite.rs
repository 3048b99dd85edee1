//! D\* Lite: a search from the goal that is kept between the replans of one
//! mission and repaired from the cells that changed since the last call
//! (Koenig & Likhachev 2002, "D\* Lite", the optimised version with the key
//! modifier `km`; the grid, costs, endpoints and route rule of
//! `grid_search.rs`, the same as A\*'s).
//!
//! Vertices are the cells, the goal `G` (the search's root, `rhs(G) = 0`)
//! and the start `S` (its successors are the cells it links to; it is no
//! vertex's successor). `g` is the cost to the goal, `rhs` its one-step
//! lookahead, `key(s) = [min(g, rhs) + h(s) + km, min(g, rhs)]` with `h` the
//! octile heuristic toward the start's cell.
//!
//! 1. Validate the request and get the cells as A\* does; join the goal and
//!    the start to the graph.
//! 2. **Initialise** on the first call, and afresh whenever the goal moved
//!    or the cells are another grid (another identity: a rebuilt checker,
//!    a new set of tracked movers) or changed where the goal's links read
//!    them (within one cell of the goal's link ring): every
//!    `g = rhs = ∞`, `km = 0`, `rhs(G) = 0`, `G` queued.
//! 3. Otherwise **repair**: `km += h(s_last, s_start)` (the octile distance
//!    between the two start cells, plus any drop of the heuristic's offset),
//!    then for every cell that changed since the last call
//!    ([`GridCells::changes_since`](crate::collision::GridCells::changes_since))
//!    and its 8 neighbours — the vertices whose moves can have changed —
//!    recompute `rhs` from the successors and `update_vertex`.
//! 4. Re-link the start (`rhs(S)` from its links, `g(S) = ∞`) and
//!    `compute_shortest_path`: while the top key is below `key(S)` (or
//!    equal, for a vertex other than `S`), pop `u`: a stale key is updated;
//!    an overconsistent `u` gets `g = rhs` and its predecessors' `rhs` are
//!    lowered through it; an underconsistent one gets `g = ∞` and the
//!    predecessors that relied on it recompute `rhs`. Every vertex of every
//!    cheapest route then holds its exact cost, so the canonical route is
//!    A\*'s (`grid_search.rs`).
//! 5. The route: start, cell centres, goal, split at λ. `rhs(S) = ∞` →
//!    `NoGridRoute`; the time cap → `TimeLimit` (the kept search is then
//!    dropped). No sample budget: a call expands each vertex at most twice.
//!
//! Statistics: `iterations` = vertices expanded in this call, `tree_size`
//! = vertices with a finite cost to the goal, `collision_checks` = the
//! endpoint checks. [`DStarLite::last_repair`] tells how much of the graph a
//! call touched.

use crate::collision::{GridCells, GridRevision};
use crate::grid_search::{
    DIAGONAL, Endpoint, Graph, INF, Key, KeyQueue, add, canonical_path, grid_of, octile, one_point, route,
};
use crate::params::{GridParams, Params};
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo};
use crate::steer::{Checks, Stopwatch};
use indoorsim_core::Point;

/// What one call did to the kept search (for tests and benchmarks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Repair {
    /// Whether the call initialised a fresh search (step 2) rather than
    /// repairing the kept one (step 3).
    pub fresh: bool,
    /// Cells that changed since the previous call (0 on a fresh search).
    pub changed_cells: usize,
    /// Vertex expansions (pops that changed `g`).
    pub expanded: u64,
    /// Distinct vertices whose `g` or `rhs` the call recomputed or expanded.
    pub touched: usize,
    /// Queue entries whose key the start's move (`km`) made stale, popped
    /// and queued again with their new key without other work.
    pub rekeyed: u64,
}

/// The search kept between calls.
#[derive(Debug)]
struct Kept {
    goal: Point,
    revision: GridRevision,
    size: (usize, usize),
    start_cell: (usize, usize),
    start_offset: u64,
    km: u64,
}

/// One vertex's state in the kept search.
#[derive(Debug, Clone, Copy)]
struct Vertex {
    /// Cost to the goal.
    g: u64,
    /// One-step lookahead of `g`.
    rhs: u64,
    /// The key it is queued with, while `queued`.
    key: Key,
    /// The call that last touched it (for [`Repair::touched`]).
    touched_in: u32,
    /// Whether it is queued with `key`.
    queued: bool,
}

impl Vertex {
    /// Unknown: `g = rhs = ∞`, not queued, never touched.
    const UNKNOWN: Self = Self { g: INF, rhs: INF, key: (INF, INF), touched_in: 0, queued: false };
}

/// The D\* Lite planner (`d-star-lite`): one per mission, since it keeps its
/// search between calls (module docs).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, DStarLite, PlanRequest, Planner, collision::GridDda};
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let mut checker = GridDda::new(&OccupancyGrid::new_free(30, 20), 0.0).unwrap();
/// let goal = Point::new(25.5, 10.5);
/// let mut planner = DStarLite::default();
/// let req = PlanRequest::new(&checker, Point::new(2.5, 10.5), goal, Bounds::of_map(30, 20));
/// assert_eq!(planner.plan(&req, &mut rng).unwrap().route, [req.start, goal]);
/// assert!(planner.last_repair().fresh);
/// // A wall appears; the robot moved on: the search is repaired, not redone.
/// checker.mark_blocked(&(5..15).map(|r| (15, r)).collect::<Vec<_>>());
/// let req = PlanRequest::new(&checker, Point::new(5.5, 10.5), goal, Bounds::of_map(30, 20));
/// let plan = planner.plan(&req, &mut rng).unwrap();
/// assert!(!planner.last_repair().fresh);
/// assert_eq!(planner.last_repair().changed_cells, 10);
/// assert!(plan.route.len() > 2);
/// ```
#[derive(Debug, Default)]
pub struct DStarLite {
    params: GridParams,
    kept: Option<Kept>,
    /// Every vertex's state, one slot each (a repair reads and writes a
    /// vertex's fields together, so they share a cache line).
    vertices: Vec<Vertex>,
    open: KeyQueue,
    /// Vertices with a finite `g`.
    finite: usize,
    call: u32,
    repair: Repair,
    changed: Vec<(usize, usize)>,
    path: Vec<usize>,
}

/// The search of one call: the kept arrays with this call's graph and ends.
struct Search<'p, 'g> {
    d: &'p mut DStarLite,
    graph: Graph<'g>,
    start: Endpoint,
    goal: Endpoint,
    km: u64,
}

impl Search<'_, '_> {
    fn s(&self) -> usize {
        self.graph.len()
    }

    fn t(&self) -> usize {
        self.graph.len() + 1
    }

    fn touch(&mut self, v: usize) {
        if self.d.vertices[v].touched_in != self.d.call {
            self.d.vertices[v].touched_in = self.d.call;
            self.d.repair.touched += 1;
        }
    }

    fn heuristic(&self, v: usize) -> u64 {
        if v >= self.s() { 0 } else { self.start.heuristic(&self.graph, v) }
    }

    fn calculate_key(&self, v: usize) -> Key {
        let m = self.d.vertices[v].g.min(self.d.vertices[v].rhs);
        (add(add(m, self.heuristic(v)), self.km), m)
    }

    fn update_vertex(&mut self, v: usize) {
        self.touch(v);
        if self.d.vertices[v].g != self.d.vertices[v].rhs {
            let key = self.calculate_key(v);
            if !(self.d.vertices[v].queued && self.d.vertices[v].key == key) {
                self.d.vertices[v].key = key;
                self.d.vertices[v].queued = true;
                self.d.open.push(key, v);
            }
        } else {
            self.d.vertices[v].queued = false;
        }
    }

    /// Sets `rhs(v)` and updates `v`; nothing to do when the value is
    /// unchanged and `v` was already updated in this call (its queue state
    /// then already matches its `g`, `rhs` and this call's `km`).
    fn set_rhs(&mut self, v: usize, rhs: u64) {
        let vertex = &mut self.d.vertices[v];
        if vertex.rhs == rhs && vertex.touched_in == self.d.call {
            return;
        }
        vertex.rhs = rhs;
        self.update_vertex(v);
    }

    /// `min over successors s' of c(v, s') + g(s')` (`v` not the goal).
    fn lookahead(&self, v: usize) -> u64 {
        let vertices = &self.d.vertices;
        if v == self.s() {
            return self.start.links.iter().map(|&(n, c)| add(c, vertices[n].g)).min().unwrap_or(INF);
        }
        // `g ≤ INF = u64::MAX / 4` and a move is a few cells, so the sums
        // cannot overflow: clamped once at the end, as `add` would each.
        let mut best = self.goal.link_cost(v).unwrap_or(INF);
        let free = self.graph.for_each_move_if_free(v, |n, c| best = best.min(c + vertices[n].g));
        if free { best.min(INF) } else { INF }
    }

    /// Calls `f(pred, c(pred, u))` for every predecessor of `u`.
    fn predecessors(&self, u: usize, mut f: impl FnMut(usize, u64)) {
        if u == self.t() {
            self.goal.links.iter().for_each(|&(n, c)| f(n, c));
        } else if u < self.s()
            && self.graph.for_each_move_if_free(u, &mut f)
            && let Some(c) = self.start.link_cost(u)
        {
            f(self.s(), c);
        }
    }

    /// The smallest live queue entry (stale ones are dropped).
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some((key, v)) = self.d.open.peek() {
            if self.d.vertices[v].queued && self.d.vertices[v].key == key {
                return Some((key, v));
            }
            self.d.open.pop();
        }
        None
    }

    fn set_g(&mut self, v: usize, value: u64) {
        let was = self.d.vertices[v].g < INF;
        self.d.vertices[v].g = value;
        match (was, value < INF) {
            (false, true) => self.d.finite += 1,
            (true, false) => self.d.finite -= 1,
            _ => {}
        }
    }

    /// Step 4 (module docs).
    fn compute_shortest_path(&mut self, req: &PlanRequest<'_>, watch: &Stopwatch) -> Result<(), PlanError> {
        let s = self.s();
        let mut preds: Vec<(usize, u64)> = Vec::with_capacity(9);
        while let Some((k_old, u)) = self.top() {
            let key_s = self.calculate_key(s);
            if !(k_old < key_s || (k_old == key_s && u != s)) {
                break;
            }
            if watch.out_of_time(&req.budget, self.d.repair.expanded) {
                return Err(Stopwatch::time_limit(&req.budget, self.d.repair.expanded));
            }
            let k_new = self.calculate_key(u);
            if k_old < k_new {
                self.d.vertices[u].key = k_new;
                self.d.open.push(k_new, u);
                self.d.repair.rekeyed += 1;
                continue;
            }
            self.d.repair.expanded += 1;
            self.touch(u);
            preds.clear();
            self.predecessors(u, |p, c| preds.push((p, c)));
            if self.d.vertices[u].g > self.d.vertices[u].rhs {
                let g_u = self.d.vertices[u].rhs;
                self.set_g(u, g_u);
                self.d.vertices[u].queued = false;
                for &(p, c) in &preds {
                    if p != self.t() {
                        self.set_rhs(p, self.d.vertices[p].rhs.min(add(c, g_u)));
                    }
                }
            } else {
                let g_old = self.d.vertices[u].g;
                self.set_g(u, INF);
                for &(p, c) in &preds {
                    let rhs = self.d.vertices[p].rhs;
                    let rhs = if p != self.t() && rhs == add(c, g_old) { self.lookahead(p) } else { rhs };
                    self.set_rhs(p, rhs);
                }
                self.update_vertex(u);
            }
        }
        Ok(())
    }
}

impl DStarLite {
    /// D\* Lite with its (empty) parameter set.
    pub fn with_params(params: GridParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// Its parameters.
    pub fn params(&self) -> &GridParams {
        &self.params
    }

    /// What the last call did: fresh or repaired, cells changed, vertices
    /// expanded and touched.
    pub fn last_repair(&self) -> Repair {
        self.repair
    }

    /// Step 2: every vertex unknown, the goal queued.
    fn initialise(&mut self, n: usize) {
        self.vertices.clear();
        self.vertices.resize(n + 2, Vertex::UNKNOWN);
        self.open.clear();
        self.finite = 0;
    }

    fn search(&mut self, req: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        let cells = grid_of(self, req)?;
        let graph = Graph::new(cells);
        if req.start == req.goal {
            self.repair = Repair::default();
            return Ok(one_point(req, &checks, &watch));
        }
        let goal = Endpoint::new(&graph, &mut checks, req.goal);
        let start = Endpoint::new(&graph, &mut checks, req.start);
        let revision = cells.revision();
        // The goal's links read the cells up to one beyond their ring.
        let reach = (goal.offset / DIAGONAL) as usize + 1;
        let fresh = !self.collect_changes(cells, req.goal, (graph.width, graph.height), goal.cell, reach);
        self.call = self.call.wrapping_add(1).max(1);
        let km = match (&self.kept, fresh) {
            (Some(kept), false) => {
                add(kept.km, add(octile(kept.start_cell, start.cell), start.offset.saturating_sub(kept.start_offset)))
            }
            _ => {
                self.initialise(graph.len());
                0
            }
        };
        self.kept = None;
        self.repair = Repair { fresh, changed_cells: if fresh { 0 } else { self.changed.len() }, ..Repair::default() };
        let changed = std::mem::take(&mut self.changed);
        let (start_cell, start_offset) = (start.cell, start.offset);
        let mut search = Search { d: self, graph: graph.clone(), start, goal, km };
        let (s, t) = (search.s(), search.t());
        if fresh {
            search.d.vertices[t].rhs = 0;
            search.update_vertex(t);
        }
        for &(col, row) in &changed {
            for (dc, dr) in (-1i64..=1).flat_map(|dc| (-1i64..=1).map(move |dr| (dc, dr))) {
                let (c, r) = (col as i64 + dc, row as i64 + dr);
                if c >= 0 && r >= 0 && (c as usize) < graph.width && (r as usize) < graph.height {
                    let v = graph.index(c as usize, r as usize);
                    // The grid is already in its new state, so one
                    // recomputation per vertex covers all its changed moves.
                    if search.d.vertices[v].touched_in != search.d.call {
                        search.d.vertices[v].rhs = search.lookahead(v);
                        search.update_vertex(v);
                    }
                }
            }
        }
        search.d.changed = changed;
        search.set_g(s, INF);
        search.d.vertices[s].rhs = search.lookahead(s);
        search.update_vertex(s);
        search.compute_shortest_path(req, &watch)?;
        let Search { start, goal, .. } = search;
        let expanded = self.repair.expanded;
        self.kept =
            Some(Kept { goal: req.goal, revision, size: (graph.width, graph.height), start_cell, start_offset, km });
        if self.vertices[s].rhs >= INF {
            return Err(PlanError::NoGridRoute { expanded });
        }
        let vertices = &self.vertices;
        canonical_path(&graph, &start, &goal, |v| vertices[v].g, &mut self.path)
            .ok_or(PlanError::NoGridRoute { expanded })?;
        let route = route(req.start, self.path.iter().map(|&v| graph.centre(v)), req.goal, req.range);
        let stats = PlanStats {
            iterations: expanded,
            tree_size: self.finite,
            collision_checks: checks.count,
            time_s: watch.elapsed_s(),
        };
        Ok(Plan { route, stats, tree: None })
    }

    /// Fills `self.changed` with the cells changed since the kept search and
    /// returns whether that search can be repaired (step 2's conditions).
    fn collect_changes(
        &mut self,
        cells: &dyn GridCells,
        goal: Point,
        size: (usize, usize),
        goal_cell: (usize, usize),
        reach: usize,
    ) -> bool {
        self.changed.clear();
        let Some(kept) = &self.kept else {
            return false;
        };
        if kept.goal != goal || kept.size != size {
            return false;
        }
        let changed = &mut self.changed;
        if !cells.changes_since(kept.revision, &mut |c, r| changed.push((c, r))) {
            return false;
        }
        !changed.iter().any(|&(c, r)| c.abs_diff(goal_cell.0) <= reach && r.abs_diff(goal_cell.1) <= reach)
    }
}

impl Planner for DStarLite {
    fn name(&self) -> &'static str {
        "d-star-lite"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: "d-star-lite",
            summary: "D* Lite over the inflated cells: the search from the goal is kept between replans and \
                      repaired from the changed cells only; A*'s route rule",
            reference: "S. Koenig, M. Likhachev, D* Lite, AAAI 2002",
            params: self.params.describe(),
        }
    }

    fn plan(&mut self, req: &PlanRequest<'_>, _rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        self.search(req)
    }
}
