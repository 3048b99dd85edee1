//! The exact optimal-path yardstick: the shortest any-angle path on the
//! *global* grid inflated by the robot radius (SPEC §12, `optimality_ratio`).
//!
//! # Model
//!
//! 1. **Obstacles.** A cell is *blocked* when it is occupied (unknown counts as
//!    occupied, as for all ground truth) or *inflated*: its closed square lies
//!    within distance `< r` of an occupied square. Cells outside the map are
//!    blocked too, but they do not inflate their neighbours (the map border is
//!    a wall for the robot's centre only), which keeps the yardstick a lower
//!    bound of every path the planners may take.
//! 2. **Free space** is the complement of the union of blocked *closed* squares,
//!    an open set, so the shortest path is an infimum that no path attains: it
//!    may be approached as closely as wanted but not reached. We compute that
//!    infimum, i.e. the shortest path in the closure of free space, where a
//!    path may
//!    - pass through or bend at a grid vertex touched by exactly one blocked
//!      square (a *convex corner* of the blocked region — bends happen only
//!      there),
//!    - run along the face between a free and a blocked square,
//!
//!    but may not enter a blocked square, run along a face between two blocked
//!    squares, or slip through the vertex between two diagonally placed blocked
//!    squares (the "diagonal pair" is closed: no free path crosses it, and it is
//!    not a corner either). Every free path is at least as long as the result,
//!    so `travelled / optimal >= 1`.
//! 3. **Visibility graph.** Nodes are start, goal and the convex corners; an edge
//!    joins two nodes when the segment between them is admissible in the sense
//!    above (checked by an exact grid walk). Only *bitangent* edges are kept: at
//!    a corner, the line of the edge must not enter the blocked square's open
//!    quadrant on either side of the vertex (a shortest path wraps around the
//!    corner it bends at). This is the classical reduced visibility graph.
//! 4. **Search.** A\* with the Euclidean heuristic, edges generated lazily while
//!    expanding. An 8-connected grid A\* (no corner cutting) first gives an
//!    upper bound `U` (and proves unreachability). An expansion looks only at
//!    corners that a shadow-casting sweep over runs of blocked cells does not
//!    hide from the expanded node (`optimal/sight.rs`, a superset of the
//!    visible ones) and that lie inside the ellipse
//!    `|u v| + |v goal| <= U − g(u)`; each is then checked exactly. On a maze
//!    this looks at a handful of corners per expansion instead of all of them.
//!
//! Coordinates are continuous cells (origin top-left, `x` = column, `y` = row
//! down). Walks compare crossing parameters by cross-multiplication, which is
//! exact for the integer corners and for endpoints on a 1/2ⁿ grid (e.g. cell
//! centres `c + 0.5`).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use indoorsim_core::inflation::inflate_grid;
use indoorsim_core::{CellState, Occupancy, Point, Real};

pub use cache::cached_optimal_length;
use sight::{Sight, SweepScratch};

mod cache;
mod sight;

/// Why an optimal-path query could not be answered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimalError {
    /// The robot radius is negative, NaN or infinite.
    #[error("robot.radius must be >= 0 and finite, got {value}")]
    InvalidRadius {
        /// The offending radius, cells.
        value: Real,
    },
    /// The map has no cells.
    #[error("optimal path: map is empty ({width}x{height} cells)")]
    EmptyMap {
        /// Width, cells.
        width: usize,
        /// Height, cells.
        height: usize,
    },
    /// A start or goal coordinate is NaN or infinite.
    #[error("{name} must be finite, got ({x}, {y})")]
    NonFinitePoint {
        /// `start` or `goal`.
        name: &'static str,
        /// Column coordinate, cells.
        x: Real,
        /// Row coordinate, cells.
        y: Real,
    },
}

/// The result of an optimal-path query: the length and the polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalPath {
    /// Length of the path, cells.
    pub length: Real,
    /// Start, the corners the path bends at (grid vertices), goal; cells.
    pub waypoints: Vec<Point>,
}

/// A convex corner of the blocked region: the grid vertex `(x, y)` and the
/// direction `(sx, sy)` (each ±1) from the vertex into its one blocked square.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Corner {
    x: i64,
    y: i64,
    sx: i64,
    sy: i64,
}

impl Corner {
    fn point(&self) -> Point {
        Point::new(self.x as Real, self.y as Real)
    }

    /// Whether the line through this corner along `(dx, dy)` stays out of the
    /// blocked quadrant on both sides (the bitangent condition).
    fn is_tangent(&self, dx: Real, dy: Real) -> bool {
        dx * dy * (self.sx * self.sy) as Real <= 0.0
    }
}

/// The inflated global grid with its convex corners, built once per
/// (map, radius) and queried for any number of start/goal pairs.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_sim::VisibilityGraph;
/// // A 1-cell pillar in the middle of a 5x5 room.
/// let grid = OccupancyGrid::from_ascii(".....\n.....\n..#..\n.....\n.....").unwrap();
/// let graph = VisibilityGraph::new(&grid, 0.0).unwrap();
/// assert_eq!(graph.corner_count(), 4);
/// let path = graph.shortest_path(Point::new(0.5, 2.5), Point::new(4.5, 2.5)).unwrap().unwrap();
/// // Around the pillar over its top corners (2, 2) and (3, 2).
/// let expected = 2.0 * (1.5f64.powi(2) + 0.25).sqrt() + 1.0;
/// assert!((path.length - expected).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct VisibilityGraph {
    width: usize,
    height: usize,
    radius: Real,
    /// Row-major `[row, col]`: cell blocked after inflation.
    blocked: Vec<bool>,
    corners: Vec<Corner>,
    /// Blocked runs and corners by grid line, for the candidate sweep.
    sight: Sight,
}

impl VisibilityGraph {
    /// Inflates `grid` by `radius` cells (SPEC §12 rule) and collects the
    /// convex corners of the blocked region.
    ///
    /// Fails on a negative/NaN/infinite radius or an empty grid.
    pub fn new(grid: &impl Occupancy, radius: Real) -> Result<Self, OptimalError> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(OptimalError::InvalidRadius { value: radius });
        }
        let (width, height) = (grid.width(), grid.height());
        if width == 0 || height == 0 {
            return Err(OptimalError::EmptyMap { width, height });
        }
        // Row-major `[row, col]`, the inflation rule of SPEC §12.
        let blocked: Vec<bool> =
            inflate_grid(grid, radius).cells().iter().map(|&v| v != CellState::Free as u8).collect();
        let corners = collect_corners(width, height, &blocked);
        let vertices: Vec<(i64, i64)> = corners.iter().map(|c| (c.x, c.y)).collect();
        let sight = Sight::new(width, height, |col, row| blocked[row * width + col], &vertices);
        Ok(Self { width, height, radius, blocked, corners, sight })
    }

    /// Number of columns of the underlying map.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows of the underlying map.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The robot radius the grid was inflated by, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Number of convex corners (graph nodes besides start and goal).
    pub fn corner_count(&self) -> usize {
        self.corners.len()
    }

    /// The convex corners as grid-vertex points, cells.
    pub fn corners(&self) -> impl Iterator<Item = Point> + '_ {
        self.corners.iter().map(Corner::point)
    }

    /// Whether cell `(col, row)` is blocked after inflation; cells outside the
    /// map are blocked.
    pub fn is_cell_blocked(&self, col: i64, row: i64) -> bool {
        col < 0
            || row < 0
            || col >= self.width as i64
            || row >= self.height as i64
            || self.blocked[row as usize * self.width + col as usize]
    }

    /// Whether the point `p` (cells) touches no blocked closed square, i.e.
    /// whether a robot centre may stand there.
    pub fn is_point_free(&self, p: Point) -> bool {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return false;
        }
        let cols = touching_range(p.x);
        let rows = touching_range(p.y);
        (rows.0..=rows.1).all(|r| (cols.0..=cols.1).all(|c| !self.is_cell_blocked(c, r)))
    }

    /// Whether the segment `a → b` is admissible: it enters no blocked square,
    /// runs along no face between two blocked squares and crosses no diagonal
    /// pair. The endpoints themselves are not checked (touching there is how
    /// paths bend around corners); check them with
    /// [`VisibilityGraph::is_point_free`]. A zero-length segment is visible
    /// unless its point lies strictly inside a blocked square.
    pub fn is_visible(&self, a: Point, b: Point) -> bool {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        if !(dx.is_finite() && dy.is_finite()) {
            return false;
        }
        if dx == 0.0 && dy == 0.0 {
            // A point "enters" a square only strictly inside it.
            let (col, row) = (a.x.floor(), a.y.floor());
            return !(a.x > col && a.y > row && self.is_cell_blocked(col as i64, row as i64));
        }
        if dy == 0.0 {
            return self.axis_visible(a.x, b.x, a.y, false);
        }
        if dx == 0.0 {
            return self.axis_visible(a.y, b.y, a.x, true);
        }
        self.diagonal_visible(a, b)
    }

    /// The exact shortest path from `start` to `goal` (both in cells), or
    /// `None` when either is blocked/outside or no path exists.
    ///
    /// Fails only on non-finite coordinates.
    pub fn shortest_path(&self, start: Point, goal: Point) -> Result<Option<OptimalPath>, OptimalError> {
        for (name, p) in [("start", start), ("goal", goal)] {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(OptimalError::NonFinitePoint { name, x: p.x, y: p.y });
            }
        }
        if !self.is_point_free(start) || !self.is_point_free(goal) {
            return Ok(None);
        }
        if self.is_visible(start, goal) {
            return Ok(Some(OptimalPath { length: (goal - start).norm(), waypoints: vec![start, goal] }));
        }
        let Some(bound) = self.grid_upper_bound(start, goal) else {
            return Ok(None);
        };
        let (mut scratch, sight) = (SweepScratch::default(), &self.sight);
        Ok(self.search(start, goal, bound, |from, range, out| sight.candidates(from, range, &mut scratch, out)))
    }

    /// A segment along one axis from `from` to `to` at the fixed other
    /// coordinate `at`; `vertical` swaps the roles of x and y.
    fn axis_visible(&self, from: Real, to: Real, at: Real, vertical: bool) -> bool {
        let blocked = |along: i64, across: i64| {
            if vertical { self.is_cell_blocked(across, along) } else { self.is_cell_blocked(along, across) }
        };
        let (lo, hi) = if from < to { (from, to) } else { (to, from) };
        let first = lo.floor() as i64;
        let last = hi.ceil() as i64 - 1;
        if at.fract() != 0.0 {
            let across = at.floor() as i64;
            return (first..=last).all(|i| !blocked(i, across));
        }
        // On a grid line: one side of every face must be free, and at every
        // vertex strictly inside, one whole side must be free.
        let line = at as i64;
        for i in first..=last {
            if blocked(i, line - 1) && blocked(i, line) {
                return false;
            }
            let v = i + 1;
            if (v as Real) < hi {
                let low_side_free = !blocked(v - 1, line - 1) && !blocked(v, line - 1);
                let high_side_free = !blocked(v - 1, line) && !blocked(v, line);
                if !low_side_free && !high_side_free {
                    return false;
                }
            }
        }
        true
    }

    /// A segment with both `dx` and `dy` non-zero: exact cell walk.
    fn diagonal_visible(&self, a: Point, b: Point) -> bool {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let (sx, sy) = (dx.signum() as i64, dy.signum() as i64);
        let start_cell = |p: Real, s: i64| if p.fract() == 0.0 && s < 0 { p as i64 - 1 } else { p.floor() as i64 };
        let (mut cx, mut cy) = (start_cell(a.x, sx), start_cell(a.y, sy));
        // Next boundaries in the direction of travel.
        let mut nx = if sx > 0 { cx + 1 } else { cx };
        let mut ny = if sy > 0 { cy + 1 } else { cy };
        let (adx, ady) = (dx.abs(), dy.abs());
        loop {
            if self.is_cell_blocked(cx, cy) {
                return false;
            }
            // Crossing parameters t = |n - a| / |d|, compared without dividing.
            let ex = (nx as Real - a.x).abs();
            let ey = (ny as Real - a.y).abs();
            let x_done = ex >= adx;
            let y_done = ey >= ady;
            if x_done && y_done {
                return true;
            }
            match (ex * ady).partial_cmp(&(ey * adx)) {
                Some(Ordering::Less) => {
                    cx += sx;
                    nx += sx;
                }
                Some(Ordering::Greater) => {
                    cy += sy;
                    ny += sy;
                }
                Some(Ordering::Equal) => {
                    // Through the vertex (nx, ny): one of the two side cells
                    // must be free, otherwise it is a diagonal pair.
                    if self.is_cell_blocked(cx + sx, cy) && self.is_cell_blocked(cx, cy + sy) {
                        return false;
                    }
                    cx += sx;
                    cy += sy;
                    nx += sx;
                    ny += sy;
                }
                None => return false,
            }
        }
    }

    /// Length of an 8-connected grid path (no corner cutting) from the start's
    /// cell centre to the goal's, plus the two offsets: an upper bound of the
    /// any-angle optimum, or `None` when the goal is unreachable.
    fn grid_upper_bound(&self, start: Point, goal: Point) -> Option<Real> {
        let w = self.width as i64;
        let cell_of = |p: Point| {
            let c = (p.x.floor() as i64).clamp(0, w - 1);
            let r = (p.y.floor() as i64).clamp(0, self.height as i64 - 1);
            (c, r)
        };
        let (sc, sr) = cell_of(start);
        let (gc, gr) = cell_of(goal);
        let centre = |c: i64, r: i64| Point::new(c as Real + 0.5, r as Real + 0.5);
        let octile = |c: i64, r: i64| {
            let (ddx, ddy) = ((c - gc).abs() as Real, (r - gr).abs() as Real);
            ddx.max(ddy) + (std::f64::consts::SQRT_2 - 1.0) * ddx.min(ddy)
        };
        let n = self.width * self.height;
        let mut g = vec![Real::INFINITY; n];
        let mut closed = vec![false; n];
        let mut heap = BinaryHeap::new();
        let idx = |c: i64, r: i64| (r * w + c) as usize;
        g[idx(sc, sr)] = 0.0;
        heap.push(Entry { f: octile(sc, sr), node: idx(sc, sr) as u32 });
        while let Some(Entry { node, .. }) = heap.pop() {
            let node = node as usize;
            if closed[node] {
                continue;
            }
            closed[node] = true;
            let (c, r) = ((node % self.width) as i64, (node / self.width) as i64);
            if (c, r) == (gc, gr) {
                return Some(g[node] + (centre(sc, sr) - start).norm() + (goal - centre(gc, gr)).norm());
            }
            for (ddx, ddy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nc, nr) = (c + ddx, r + ddy);
                if self.is_cell_blocked(nc, nr) {
                    continue;
                }
                let step = if ddx != 0 && ddy != 0 {
                    if self.is_cell_blocked(c + ddx, r) || self.is_cell_blocked(c, r + ddy) {
                        continue;
                    }
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                let next = idx(nc, nr);
                let cand = g[node] + step;
                if !closed[next] && cand < g[next] {
                    g[next] = cand;
                    heap.push(Entry { f: cand + octile(nc, nr), node: next as u32 });
                }
            }
        }
        None
    }

    /// A\* over the reduced visibility graph. Node ids: corners `0..n`, then
    /// start `n`, goal `n + 1`. `candidates(from, range, out)` appends the
    /// corners an expansion at `from` looks at (within distance `range`; a
    /// superset of the visible ones, duplicates allowed).
    fn search(
        &self,
        start: Point,
        goal: Point,
        bound: Real,
        mut candidates: impl FnMut(Point, Real, &mut Vec<u32>),
    ) -> Option<OptimalPath> {
        let n = self.corners.len();
        let (s, t) = (n, n + 1);
        let point = |i: usize| match i {
            i if i < n => self.corners[i].point(),
            i if i == s => start,
            _ => goal,
        };
        let mut g = vec![Real::INFINITY; n + 2];
        let mut parent = vec![u32::MAX; n + 2];
        let mut closed = vec![false; n + 2];
        let mut heap = BinaryHeap::new();
        let mut looked_at = Vec::new();
        // Slack so the bound never prunes the optimum by rounding.
        let mut limit = bound * (1.0 + 1e-9) + 1e-9;
        g[s] = 0.0;
        heap.push(Entry { f: (goal - start).norm(), node: s as u32 });
        while let Some(Entry { f, node }) = heap.pop() {
            let u = node as usize;
            if closed[u] || f > limit {
                continue;
            }
            closed[u] = true;
            if u == t {
                let mut waypoints = vec![goal];
                let mut cur = t;
                while parent[cur] != u32::MAX {
                    cur = parent[cur] as usize;
                    waypoints.push(point(cur));
                }
                waypoints.reverse();
                return Some(OptimalPath { length: g[t], waypoints });
            }
            let pu = point(u);
            let gu = g[u];
            let tangent_at_u = |dx: Real, dy: Real| u >= n || self.corners[u].is_tangent(dx, dy);
            // The goal first, so `limit` tightens early.
            let (gdx, gdy) = (goal.x - pu.x, goal.y - pu.y);
            let to_goal = gu + (goal - pu).norm();
            if to_goal < g[t] && tangent_at_u(gdx, gdy) && self.is_visible(pu, goal) {
                g[t] = to_goal;
                parent[t] = u as u32;
                limit = limit.min(to_goal * (1.0 + 1e-12));
                heap.push(Entry { f: to_goal, node: t as u32 });
            }
            // Corners the sweep does not hide, inside the ellipse
            // |u v| + |v goal| <= limit - g(u).
            looked_at.clear();
            candidates(pu, limit - gu, &mut looked_at);
            for &v in &looked_at {
                let v = v as usize;
                if v == u || closed[v] {
                    continue;
                }
                let corner = self.corners[v];
                let pv = corner.point();
                let (dx, dy) = (pv.x - pu.x, pv.y - pu.y);
                let cand = gu + (dx * dx + dy * dy).sqrt();
                if cand >= g[v] || cand + (goal - pv).norm() > limit {
                    continue;
                }
                if !corner.is_tangent(dx, dy) || !tangent_at_u(dx, dy) || !self.is_visible(pu, pv) {
                    continue;
                }
                g[v] = cand;
                parent[v] = u as u32;
                heap.push(Entry { f: cand + (goal - pv).norm(), node: v as u32 });
            }
        }
        None
    }
}

/// The convex corners of the blocked cells `blocked` (row-major, `width ×
/// height`, cells outside blocked): the inner grid vertices touched by
/// exactly one blocked square, in row-major vertex order.
fn collect_corners(width: usize, height: usize, blocked: &[bool]) -> Vec<Corner> {
    let is_blocked = |col: i64, row: i64| {
        col < 0
            || row < 0
            || col >= width as i64
            || row >= height as i64
            || blocked[row as usize * width + col as usize]
    };
    let mut corners = Vec::new();
    for y in 1..height as i64 {
        for x in 1..width as i64 {
            // Cells around vertex (x, y): up-left, up-right, down-left, down-right.
            let mut count = 0;
            let mut dir = (0, 0);
            for (sx, sy) in [(-1, -1), (1, -1), (-1, 1), (1, 1)] {
                let col = if sx > 0 { x } else { x - 1 };
                let row = if sy > 0 { y } else { y - 1 };
                if is_blocked(col, row) {
                    count += 1;
                    dir = (sx, sy);
                }
            }
            if count == 1 {
                corners.push(Corner { x, y, sx: dir.0, sy: dir.1 });
            }
        }
    }
    corners
}

/// The exact shortest any-angle path from `start` to `goal` on `grid`
/// inflated by `radius` cells (see the module docs for the model), or `None`
/// when start or goal is blocked or the goal is unreachable.
///
/// Builds a [`VisibilityGraph`]; build one yourself to answer many queries
/// on the same map.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_sim::optimal_path;
/// let grid = OccupancyGrid::from_ascii("....\n....").unwrap();
/// let path = optimal_path(&grid, 0.0, Point::new(0.5, 0.5), Point::new(3.5, 1.5)).unwrap().unwrap();
/// assert!((path.length - 10f64.sqrt()).abs() < 1e-12);
/// assert_eq!(path.waypoints.len(), 2);
/// ```
pub fn optimal_path(
    grid: &impl Occupancy,
    radius: Real,
    start: Point,
    goal: Point,
) -> Result<Option<OptimalPath>, OptimalError> {
    VisibilityGraph::new(grid, radius)?.shortest_path(start, goal)
}

/// The length (cells) of [`optimal_path`], for `optimality_ratio`.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_sim::optimal_path_length;
/// let grid = OccupancyGrid::from_ascii(".#.\n...").unwrap();
/// let len = optimal_path_length(&grid, 0.0, Point::new(0.5, 0.5), Point::new(2.5, 0.5)).unwrap();
/// // Down around the pillar's bottom corners (1, 1) and (2, 1).
/// assert!((len.unwrap() - (2.0 * 0.5f64.sqrt() + 1.0)).abs() < 1e-12);
/// ```
pub fn optimal_path_length(
    grid: &impl Occupancy,
    radius: Real,
    start: Point,
    goal: Point,
) -> Result<Option<Real>, OptimalError> {
    Ok(optimal_path(grid, radius, start, goal)?.map(|p| p.length))
}

/// The range of cell indices whose closed squares contain coordinate `v`:
/// two cells when `v` is on a grid line, one otherwise.
fn touching_range(v: Real) -> (i64, i64) {
    let f = v.floor() as i64;
    if v.fract() == 0.0 { (f - 1, f) } else { (f, f) }
}

/// A heap entry ordered so that the smallest `f` pops first.
#[derive(Debug, Clone, Copy)]
struct Entry {
    f: Real,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then_with(|| other.node.cmp(&self.node))
    }
}

#[cfg(test)]
mod scenario_tests;
#[cfg(test)]
mod tests;
