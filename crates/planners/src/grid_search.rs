//! The steps the grid planners (`a-star`, `theta-star`, `d-star-lite`) share:
//! the 8-connected graph over the free cells of a [`GridCells`] view, exact
//! integer move costs, the octile heuristic, how the continuous start and
//! goal join the graph, the canonical route out of a cost-to-goal field, and
//! the route rule (start point, cell centres with collinear points dropped,
//! goal point, then every edge split into equal pieces of at most λ).
//!
//! **Graph.** Vertices are cells; a move joins a cell to one of its 8
//! neighbours when both are free and, for a diagonal move, both side cells
//! are free too (no corner cutting). Under the [`GridCells`] contract every
//! move's segment between the cell centres is free on the checker.
//!
//! **Costs** are integers, lengths in units of 2⁻³² cells (a straight move
//! is 2³², a diagonal one √2·2³² rounded), so sums are exact and equal-cost
//! paths tie exactly: A\* and D\* Lite then pick the same route among equal
//! optima (see [`canonical_path`]). Rounding changes a path's cost by at most
//! 2⁻³³ cells per move.
//!
//! **Endpoints.** The start and the goal join the graph through the cell
//! that contains them (the last row or column for a point on the map's far
//! edge), by a checked segment to its centre. When that cell is blocked —
//! the start inside a freshly inflated margin (SPEC §12; the segment out of
//! the start is then checked with the exact footprint) or a goal whose
//! cell centre lies too near the map's edge — they join instead the free
//! cells of the nearest ring around their cell (Chebyshev distance 1, 2, …
//! up to [`LINK_RINGS`]) whose centres they reach by a free segment.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use indoorsim_core::{Point, Real};

use crate::collision::{BlockedBits, GridCells};
use crate::planner::{Plan, PlanError, PlanRequest, PlanStats, Planner};
use crate::shortcut::pieces;
use crate::steer::{Checks, Stopwatch};

mod key_queue;
mod radix_heap;
pub(crate) use key_queue::{Key, KeyQueue};
pub(crate) use radix_heap::RadixHeap;

/// One cell of length in cost units (2³²).
pub(crate) const STRAIGHT: u64 = 1 << 32;
/// A diagonal move, √2 cells in cost units, rounded.
pub(crate) const DIAGONAL: u64 = 6_074_001_000;
/// "Unreachable": larger than any path cost, small enough that adding a
/// move never overflows.
pub(crate) const INF: u64 = u64::MAX / 4;

/// The 8 moves `(dc, dr)`, straight ones first: the fixed order in which
/// neighbours are visited and equal-cost ties are broken.
const MOVES: [(i64, i64); 8] = [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1)];

/// How far (Chebyshev rings of cells) an endpoint whose own cell is blocked
/// looks for free cells to join: beyond the deepest inflation margin a scan
/// can lay over a standing robot for the radii the scenarios allow here.
const LINK_RINGS: usize = 8;

/// A length in cells as a cost, rounded to the nearest unit.
pub(crate) fn cost_of(length: Real) -> u64 {
    (length * STRAIGHT as Real).round() as u64
}

/// `a + b`, saturating at [`INF`].
pub(crate) fn add(a: u64, b: u64) -> u64 {
    a.saturating_add(b).min(INF)
}

/// The octile distance between cells `a` and `b`: the cost of the cheapest
/// 8-connected path without obstacles (so it never overestimates).
pub(crate) fn octile(a: (usize, usize), b: (usize, usize)) -> u64 {
    let (dc, dr) = (a.0.abs_diff(b.0) as u64, a.1.abs_diff(b.1) as u64);
    let (long, short) = (dc.max(dr), dc.min(dr));
    STRAIGHT * (long - short) + DIAGONAL * short
}

/// The asking planner's [`PlanError::NoGrid`] unless the request's checker
/// offers a non-empty [`GridCells`] view.
pub(crate) fn grid_of<'a>(planner: &dyn Planner, req: &PlanRequest<'a>) -> Result<&'a dyn GridCells, PlanError> {
    req.checker
        .grid_cells()
        .filter(|g| g.width() > 0 && g.height() > 0)
        .ok_or_else(|| PlanError::NoGrid { planner: planner.name().into() })
}

/// The graph over a [`GridCells`] view (module docs); cell `(col, row)` is
/// vertex `row · width + col`.
#[derive(Debug, Clone)]
pub(crate) struct Graph<'a> {
    cells: &'a dyn GridCells,
    /// The cells as bits, when the view offers them (no call per cell).
    bits: Option<BlockedBits<'a>>,
    /// Columns.
    pub(crate) width: usize,
    /// Rows.
    pub(crate) height: usize,
    /// The vertex offset of each move, in [`MOVES`] order (`dc + dr · width`).
    steps: [isize; 8],
    /// Rows of vertices by a multiplication, not a division (every cell
    /// lookup needs one).
    rows: Divisor,
}

impl<'a> Graph<'a> {
    /// The graph of `cells`.
    pub(crate) fn new(cells: &'a dyn GridCells) -> Self {
        let width = cells.width();
        let steps = MOVES.map(|(dc, dr)| dc as isize + dr as isize * width as isize);
        Self { cells, bits: cells.blocked_bits(), width, height: cells.height(), steps, rows: Divisor::new(width) }
    }

    /// Number of cell vertices.
    pub(crate) fn len(&self) -> usize {
        self.width * self.height
    }

    /// The vertex of cell `(col, row)`.
    pub(crate) fn index(&self, col: usize, row: usize) -> usize {
        row * self.width + col
    }

    /// The cell `(col, row)` of vertex `v`.
    #[inline]
    pub(crate) fn cell(&self, v: usize) -> (usize, usize) {
        let row = self.rows.quotient(v);
        (v - row * self.width, row)
    }

    /// The centre of vertex `v`'s cell, cells.
    pub(crate) fn centre(&self, v: usize) -> Point {
        let (c, r) = self.cell(v);
        Point::new(c as Real + 0.5, r as Real + 0.5)
    }

    /// Whether cell `(col, row)` (possibly off the grid) is free.
    #[inline]
    fn free(&self, col: i64, row: i64) -> bool {
        col >= 0 && row >= 0 && (col as usize) < self.width && (row as usize) < self.height && {
            let (c, r) = (col as usize, row as usize);
            match &self.bits {
                Some(bits) => !bits.is_blocked(c, r),
                None => !self.cells.cell_blocked(c, r),
            }
        }
    }

    /// Whether vertex `v`'s cell is free.
    pub(crate) fn is_free(&self, v: usize) -> bool {
        let (c, r) = self.cell(v);
        self.free(c as i64, r as i64)
    }

    /// Calls `f(neighbour, cost)` for every move out of the free vertex `v`,
    /// in [`MOVES`] order.
    #[inline]
    pub(crate) fn for_each_move(&self, v: usize, f: impl FnMut(usize, u64)) {
        let (c, r) = self.cell(v);
        self.each_move(v, moves_of(self.free_around(c, r)), f);
    }

    /// [`Graph::for_each_move`] when `v` is free; whether it is (a blocked
    /// vertex has no moves). One read of the cells for both.
    #[inline]
    pub(crate) fn for_each_move_if_free(&self, v: usize, f: impl FnMut(usize, u64)) -> bool {
        let (c, r) = self.cell(v);
        let around = self.free_around(c, r);
        if around & CENTRE == 0 {
            return false;
        }
        self.each_move(v, moves_of(around), f);
        true
    }

    /// Calls `f(neighbour, cost)` for the moves `moves` ([`moves_of`]) out
    /// of `v`, in [`MOVES`] order.
    #[inline]
    fn each_move(&self, v: usize, mut moves: u32, mut f: impl FnMut(usize, u64)) {
        while moves != 0 {
            let k = moves.trailing_zeros() as usize;
            moves &= moves - 1;
            f(v.wrapping_add_signed(self.steps[k]), if k < 4 { STRAIGHT } else { DIAGONAL });
        }
    }

    /// [`Graph::for_each_move`] that also passes the neighbour's cell (no
    /// division to recover it).
    #[inline]
    pub(crate) fn for_each_move_at(&self, v: usize, mut f: impl FnMut(usize, u64, (usize, usize))) {
        let (c, r) = self.cell(v);
        let mut moves = moves_of(self.free_around(c, r));
        while moves != 0 {
            let k = moves.trailing_zeros() as usize;
            moves &= moves - 1;
            let (dc, dr) = MOVES[k];
            let (nc, nr) = (c.wrapping_add_signed(dc as isize), r.wrapping_add_signed(dr as isize));
            f(v.wrapping_add_signed(self.steps[k]), if k < 4 { STRAIGHT } else { DIAGONAL }, (nc, nr));
        }
    }

    /// The free cells of the 3 × 3 block around cell `(col, row)`: bit
    /// `3 (dr + 1) + dc + 1` for the cell `(col + dc, row + dr)`. Three word
    /// reads of the bit plane (six when the block straddles two words of a
    /// row) inside the cells whose footprint stays on the map.
    #[inline]
    fn free_around(&self, col: usize, row: usize) -> u32 {
        if let Some(bits) = &self.bits
            && col > bits.cols.start
            && col + 1 < bits.cols.end
            && row > bits.rows.start
            && row + 1 < bits.rows.end
        {
            let (first, shift) = ((col - 1) >> 6, (col - 1) & 63);
            let word = |r: usize| {
                let i = r * bits.words_per_row + first;
                let mut w = bits.words[i] >> shift;
                if shift > 61 {
                    // `col + 1 < cols.end`, so the next word is this row's.
                    w |= bits.words[i + 1] << (64 - shift);
                }
                !w as u32 & 7
            };
            return word(row - 1) | word(row) << 3 | word(row + 1) << 6;
        }
        self.free_around_cell_by_cell(col, row)
    }

    /// [`Graph::free_around`] asking cell by cell: blocks at the map's edge,
    /// views without bits. Kept out of line so the common case stays small
    /// enough to inline.
    #[cold]
    #[inline(never)]
    fn free_around_cell_by_cell(&self, col: usize, row: usize) -> u32 {
        let (c, r) = (col as i64, row as i64);
        (0..9).filter(|&i| self.free(c + i % 3 - 1, r + i / 3 - 1)).fold(0, |m, i| m | 1 << i)
    }
}

/// Division by a fixed divisor `d ≥ 1` as a multiplication: for `n < 2³²`
/// and `2 ≤ d < 2³²`, `⌊n / d⌋ = ⌊m · n / 2⁶⁴⌋` with `m = ⌊(2⁶⁴ − 1) / d⌋ + 1`
/// (Lemire, Kaser & Kurz 2019); other operands divide.
#[derive(Debug, Clone, Copy)]
struct Divisor {
    d: usize,
    /// `m`, or 0 when the multiplication does not apply (`d = 1` or
    /// `d ≥ 2³²`).
    m: u64,
}

impl Divisor {
    fn new(d: usize) -> Self {
        let d = d.max(1);
        let m = if (2..1 << 32).contains(&(d as u64)) { u64::MAX / d as u64 + 1 } else { 0 };
        Self { d, m }
    }

    /// `⌊n / d⌋`.
    #[inline]
    fn quotient(self, n: usize) -> usize {
        if self.m != 0 && n >> 32 == 0 { ((u128::from(self.m) * n as u128) >> 64) as usize } else { n / self.d }
    }
}

/// The bit of the cell itself in [`Graph::free_around`].
const CENTRE: u32 = 1 << 4;

/// The moves allowed out of a free cell whose 3 × 3 block has the free
/// cells `around` ([`Graph::free_around`]): bit `k` for move `MOVES[k]`; a
/// diagonal needs both side cells free (no corner cutting).
#[inline]
fn moves_of(around: u32) -> u32 {
    let bit = |i: u32| around >> i & 1;
    let (east, south, west, north) = (bit(5), bit(7), bit(3), bit(1));
    east | south << 1
        | west << 2
        | north << 3
        | (bit(8) & east & south) << 4
        | (bit(6) & south & west) << 5
        | (bit(0) & west & north) << 6
        | (bit(2) & north & east) << 7
}

/// How a continuous start or goal joins the graph (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Endpoint {
    /// The point, cells.
    pub(crate) point: Point,
    /// The cell containing it.
    pub(crate) cell: (usize, usize),
    /// The vertices it joins with the cost of the segment to each: its own
    /// cell, or the cells of one ring in row-major order.
    pub(crate) links: Vec<(usize, u64)>,
    /// Subtracted from the octile heuristic toward this endpoint: `k`
    /// diagonal moves when it joins ring `k` rather than its own cell, so the
    /// heuristic still never overestimates.
    pub(crate) offset: u64,
}

impl Endpoint {
    /// How `point` joins `graph`, each segment checked by `checks` (the
    /// start's with the exact footprint when only that one is free there).
    pub(crate) fn new(graph: &Graph<'_>, checks: &mut Checks<'_>, point: Point) -> Self {
        let col = (point.x.max(0.0) as usize).min(graph.width - 1);
        let row = (point.y.max(0.0) as usize).min(graph.height - 1);
        let own = graph.index(col, row);
        let mut links = Vec::with_capacity(8);
        let mut join = |v: usize, links: &mut Vec<(usize, u64)>| {
            let centre = graph.centre(v);
            if checks.segment(point, centre) {
                links.push((v, cost_of((centre - point).norm())));
            }
        };
        if graph.is_free(own) {
            join(own, &mut links);
        }
        if !links.is_empty() {
            return Self { point, cell: (col, row), links, offset: 0 };
        }
        for ring in 1..=LINK_RINGS {
            let k = ring as i64;
            for (dc, dr) in (-k..=k).flat_map(|dr| (-k..=k).map(move |dc| (dc, dr))) {
                let (c, r) = (col as i64 + dc, row as i64 + dr);
                if dc.abs().max(dr.abs()) == k && graph.free(c, r) {
                    join(graph.index(c as usize, r as usize), &mut links);
                }
            }
            if !links.is_empty() {
                return Self { point, cell: (col, row), links, offset: DIAGONAL * ring as u64 };
            }
        }
        Self { point, cell: (col, row), links, offset: 0 }
    }

    /// The octile heuristic from vertex `v` to this endpoint, lowered by
    /// [`Endpoint::offset`]: consistent with every move and link cost.
    pub(crate) fn heuristic(&self, graph: &Graph<'_>, v: usize) -> u64 {
        self.heuristic_at(graph.cell(v))
    }

    /// [`Endpoint::heuristic`] from cell `(col, row)`.
    #[inline]
    pub(crate) fn heuristic_at(&self, cell: (usize, usize)) -> u64 {
        octile(cell, self.cell).saturating_sub(self.offset)
    }

    /// The cost of the link from vertex `v`, if `v` is linked.
    pub(crate) fn link_cost(&self, v: usize) -> Option<u64> {
        self.links.iter().find(|&&(u, _)| u == v).map(|&(_, c)| c)
    }
}

/// The route out of a cost-to-goal field `g` (exact on every vertex of
/// every cheapest path, an upper bound elsewhere): from the start, the
/// cheapest link, then from each vertex the cheapest of its goal link and
/// its moves, the goal link first and then [`MOVES`] order among equal
/// costs. Two planners with such fields get the same vertices. `None` when
/// the field leads nowhere (no finite link, or a step that does not descend).
pub(crate) fn canonical_path(
    graph: &Graph<'_>,
    start: &Endpoint,
    goal: &Endpoint,
    g: impl Fn(usize) -> u64,
    path: &mut Vec<usize>,
) -> Option<()> {
    path.clear();
    let (mut current, mut best) = start
        .links
        .iter()
        .map(|&(v, c)| (v, add(c, g(v))))
        .fold((usize::MAX, INF), |acc, x| if x.1 < acc.1 { x } else { acc });
    if best >= INF {
        return None;
    }
    for _ in 0..=graph.len() {
        path.push(current);
        let here = g(current);
        if goal.link_cost(current).is_some_and(|c| c == here) {
            return Some(());
        }
        best = INF;
        let mut next = usize::MAX;
        graph.for_each_move(current, |n, c| {
            let via = add(c, g(n));
            if via < best {
                (best, next) = (via, n);
            }
        });
        if let Some(c) = goal.link_cost(current)
            && c <= best
        {
            return Some(());
        }
        if next == usize::MAX || g(next) >= here {
            return None;
        }
        current = next;
    }
    None
}

/// The route rule (module docs): `start`, the given points (cell centres or
/// any-angle vertices), `goal`; repeated points removed, interior points
/// collinear with their neighbours dropped; then each edge split into equal
/// pieces of at most `range`.
pub(crate) fn route(start: Point, via: impl IntoIterator<Item = Point>, goal: Point, range: Real) -> Vec<Point> {
    let mut corners: Vec<Point> = Vec::with_capacity(64);
    for p in std::iter::once(start).chain(via).chain(std::iter::once(goal)) {
        if corners.last() == Some(&p) {
            continue;
        }
        if corners.len() >= 2 {
            let (a, b) = (corners[corners.len() - 2], corners[corners.len() - 1]);
            let (u, w) = (b - a, p - b);
            if u.x * w.y - u.y * w.x == 0.0 && u.dot(&w) > 0.0 {
                corners.pop();
            }
        }
        corners.push(p);
    }
    let mut out = Vec::with_capacity(corners.len() * 2);
    out.push(start);
    for w in corners.windows(2) {
        out.extend(pieces(w[0], w[1], range).map(|(_, b)| b));
    }
    out
}

/// The plan of a request whose start is its goal: the one-point route
/// `[start]` (as every planner returns), after the request's checks.
pub(crate) fn one_point(req: &PlanRequest<'_>, checks: &Checks<'_>, watch: &Stopwatch) -> Plan {
    let stats = PlanStats { iterations: 0, tree_size: 0, collision_checks: checks.count, time_s: watch.elapsed_s() };
    Plan { route: vec![req.start], stats, tree: None }
}

/// A min-priority queue of `(key, vertex)` with lazy deletion: callers
/// push a vertex again when its key improves and skip stale entries when
/// they pop (the entry's key no longer the vertex's). Keys tie by vertex.
#[derive(Debug, Default)]
pub(crate) struct Queue<K: Ord> {
    heap: BinaryHeap<Reverse<(K, u32)>>,
}

impl<K: Ord + Copy> Queue<K> {
    /// Empties the queue, keeping its memory.
    pub(crate) fn clear(&mut self) {
        self.heap.clear();
    }

    /// Adds `v` with `key`.
    pub(crate) fn push(&mut self, key: K, v: usize) {
        self.heap.push(Reverse((key, v as u32)));
    }

    /// Removes and returns the smallest entry.
    pub(crate) fn pop(&mut self) -> Option<(K, usize)> {
        self.heap.pop().map(|Reverse((k, v))| (k, v as usize))
    }
}

/// Per-vertex values valid for one search only, reset in O(1) by a stamp
/// (no per-call clearing of map-sized arrays); a value and its stamp share
/// one slot, so a read is one memory access.
#[derive(Debug, Default)]
pub(crate) struct Stamped<T: Copy> {
    slots: Vec<(u32, T)>,
    stamp: u32,
    unset: Option<T>,
}

impl<T: Copy> Stamped<T> {
    /// Starts a new search over `n` vertices where every value reads `unset`.
    pub(crate) fn reset(&mut self, n: usize, unset: T) {
        if self.slots.len() != n || self.stamp == u32::MAX {
            self.slots = vec![(0, unset); n];
            self.stamp = 0;
        }
        self.stamp += 1;
        self.unset = Some(unset);
    }

    /// The value of `v` in this search.
    #[inline]
    pub(crate) fn get(&self, v: usize) -> T {
        let (stamp, value) = self.slots[v];
        if stamp == self.stamp { value } else { self.unset.expect("reset before use") }
    }

    /// Whether `v` was set in this search.
    #[inline]
    pub(crate) fn is_set(&self, v: usize) -> bool {
        self.slots[v].0 == self.stamp
    }

    /// Sets the value of `v`.
    #[inline]
    pub(crate) fn set(&mut self, v: usize, value: T) {
        self.slots[v] = (self.stamp, value);
    }
}

/// A set of vertices as bits, cleared per search (an eighth of a byte per
/// vertex, so clearing a map's worth costs microseconds).
#[derive(Debug, Default)]
pub(crate) struct BitSet {
    words: Vec<u64>,
}

impl BitSet {
    /// An empty set over `n` vertices.
    pub(crate) fn reset(&mut self, n: usize) {
        self.words.clear();
        self.words.resize(n.div_ceil(64), 0);
    }

    /// Whether `v` is in the set.
    #[inline]
    pub(crate) fn contains(&self, v: usize) -> bool {
        self.words[v >> 6] >> (v & 63) & 1 == 1
    }

    /// Adds `v`; whether it was not in the set before.
    #[inline]
    pub(crate) fn insert(&mut self, v: usize) -> bool {
        let (word, bit) = (&mut self.words[v >> 6], 1u64 << (v & 63));
        let new = *word & bit == 0;
        *word |= bit;
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// The multiplication agrees with the division for every divisor
        /// and numerator size, at the 2³² boundaries too.
        #[test]
        fn divisor_quotient_is_the_division(
            d in proptest::prop_oneof![1usize..2000, 1usize..1 << 33],
            n in proptest::prop_oneof![0usize..1 << 20, 0usize..1 << 34, (1usize << 32) - 3..(1 << 32) + 3],
        ) {
            proptest::prop_assert_eq!(Divisor::new(d).quotient(n), n / d);
        }
    }

    #[test]
    fn divisor_extremes() {
        for d in [1, 2, 3, 7, 800, (1 << 32) - 1, 1 << 32] {
            for n in [0, 1, d - 1, d, d + 1, (1 << 32) - 1, 1 << 32, usize::MAX] {
                assert_eq!(Divisor::new(d).quotient(n), n / d, "{n} / {d}");
            }
        }
    }

    #[test]
    fn diagonal_cost_is_root_two_rounded() {
        assert_eq!(DIAGONAL, cost_of(std::f64::consts::SQRT_2));
        assert_eq!(octile((0, 0), (3, 1)), 2 * STRAIGHT + DIAGONAL);
    }

    #[test]
    fn route_drops_repeats_and_collinear_centres_and_splits_at_range() {
        let s = Point::new(0.5, 0.5);
        let via = [Point::new(0.5, 0.5), Point::new(1.5, 0.5), Point::new(2.5, 0.5), Point::new(3.5, 1.5)];
        let r = route(s, via, Point::new(3.7, 1.5), 100.0);
        assert_eq!(r, [s, Point::new(2.5, 0.5), Point::new(3.5, 1.5), Point::new(3.7, 1.5)]);
        let split = route(s, [], Point::new(10.5, 0.5), 4.0);
        assert_eq!(split.len(), 4);
        assert!(split.windows(2).all(|w| (w[1] - w[0]).norm() <= 4.0));
        assert_eq!(route(s, [s], s, 1.0), [s]);
    }

    /// The moves read from the bit plane's words agree with the cell rule
    /// asked cell by cell, at word boundaries and the map's edges too.
    #[test]
    fn moves_from_the_bit_plane_match_cell_by_cell_moves() {
        use crate::collision::{GridCells, GridDda};
        use indoorsim_core::OccupancyGrid;
        let (w, h) = (140, 9);
        let cells: Vec<u8> = (0..w * h).map(|i| u8::from((i * 7919 + i / 13) % 5 == 0)).collect();
        for radius in [0.0, 1.0] {
            let checker = GridDda::from_raw(&OccupancyGrid::from_cells(w, h, cells.clone()).unwrap(), radius).unwrap();
            let graph = Graph::new(&checker);
            assert!(graph.bits.is_some());
            for v in (0..graph.len()).filter(|&v| graph.is_free(v)) {
                let mut fast = Vec::new();
                graph.for_each_move_at(v, |n, c, cell| fast.push((n, c, cell)));
                let (c, r) = graph.cell(v);
                let free = |dc: i64, dr: i64| !checker.cell_blocked((c as i64 + dc) as usize, (r as i64 + dr) as usize);
                let expected: Vec<_> = MOVES
                    .iter()
                    .enumerate()
                    .filter(|&(k, &(dc, dr))| free(dc, dr) && (k < 4 || (free(dc, 0) && free(0, dr))))
                    .map(|(k, &(dc, dr))| {
                        let cell = ((c as i64 + dc) as usize, (r as i64 + dr) as usize);
                        (graph.index(cell.0, cell.1), if k < 4 { STRAIGHT } else { DIAGONAL }, cell)
                    })
                    .collect();
                assert_eq!(fast, expected, "r {radius} cell ({c}, {r})");
            }
        }
    }

    #[test]
    fn bit_set_inserts_once_and_resets() {
        let mut set = BitSet::default();
        set.reset(130);
        assert!(set.insert(129) && !set.insert(129) && set.contains(129) && !set.contains(128));
        set.reset(130);
        assert!(!set.contains(129));
    }

    #[test]
    fn stamped_values_reset_without_clearing() {
        let mut v = Stamped::default();
        v.reset(3, INF);
        v.set(1, 5);
        assert_eq!((v.get(0), v.get(1)), (INF, 5));
        v.reset(3, INF);
        assert_eq!(v.get(1), INF);
        assert!(!v.is_set(1));
    }
}
