//! Tests of the visibility-graph yardstick: hand-computed optima, brute-force
//! references on random maps, and the MovingAI `.scen` cross-check.

use std::collections::BinaryHeap;

use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};
use proptest::prelude::*;

use super::*;

const EPS: Real = 1e-9;

fn grid(text: &str) -> OccupancyGrid {
    OccupancyGrid::from_ascii(text).unwrap()
}

fn p(x: Real, y: Real) -> Point {
    Point::new(x, y)
}

fn length_of(path: &OptimalPath) -> Real {
    path.waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

#[test]
fn shortest_path_open_room_is_the_straight_line() {
    let g = grid("......\n......\n......");
    let path = optimal_path(&g, 0.0, p(0.5, 0.5), p(5.5, 2.5)).unwrap().unwrap();
    assert!((path.length - 29f64.sqrt()).abs() < EPS);
    assert_eq!(path.waypoints, vec![p(0.5, 0.5), p(5.5, 2.5)]);
}

#[test]
fn shortest_path_one_box_goes_over_its_top_face() {
    // A 2x2 box; start and goal level with its middle on either side.
    let g = grid(
        "........
         ........
         ...##...
         ...##...
         ........
         ........",
    );
    let path = optimal_path(&g, 0.0, p(1.0, 3.0), p(7.0, 3.0)).unwrap().unwrap();
    // Up to corner (3, 2), along the top face to (5, 2), down to the goal (or
    // the mirror image below): 2 * sqrt(2^2 + 1^2) + 2.
    let expected = 2.0 * 5f64.sqrt() + 2.0;
    assert!((path.length - expected).abs() < EPS, "{path:?}");
    assert!((length_of(&path) - path.length).abs() < EPS);
    assert_eq!(path.waypoints.len(), 4);
}

#[test]
fn shortest_path_l_shaped_detour_bends_at_the_inner_corner() {
    // An L-shaped corridor: down the left column, then right along the bottom.
    let g = grid(
        "..#####
         ..#####
         ..#####
         .......
         .......",
    );
    let path = optimal_path(&g, 0.0, p(0.5, 0.5), p(6.5, 4.5)).unwrap().unwrap();
    // Bends at the convex corner (2, 3): |(0.5,0.5)-(2,3)| + |(2,3)-(6.5,4.5)|.
    let expected = (1.5f64.powi(2) + 2.5f64.powi(2)).sqrt() + (4.5f64.powi(2) + 1.5f64.powi(2)).sqrt();
    assert!((path.length - expected).abs() < EPS, "{path:?}");
    assert_eq!(path.waypoints[1], p(2.0, 3.0));
}

#[test]
fn shortest_path_diagonal_pair_is_closed() {
    // The only link between the two regions is the vertex (3, 3) between
    // two diagonally placed blocked cells.
    let closed = grid(
        "..#...
         ..#...
         ...###
         ###...
         ...#..
         ...#..",
    );
    let graph = VisibilityGraph::new(&closed, 0.0).unwrap();
    // Vertex (3, 3) is a diagonal pair (cells (2,3) blocked, (3,2) blocked,
    // (2,2) and (3,3) free): not a corner, and no path crosses it.
    assert!(!graph.corners().any(|c| c == p(3.0, 3.0)));
    assert!(graph.shortest_path(p(0.5, 0.5), p(5.5, 5.5)).unwrap().is_none());
    assert!(!graph.is_visible(p(2.5, 2.5), p(3.5, 3.5)));
}

#[test]
fn is_visible_face_between_free_and_blocked_is_allowed() {
    let g = grid(
        "....
         .##.
         ....",
    );
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    // Along the top face of the box, corner to corner and beyond.
    assert!(graph.is_visible(p(1.0, 1.0), p(3.0, 1.0)));
    assert!(graph.is_visible(p(0.0, 1.0), p(4.0, 1.0)));
    // Through the box's interior.
    assert!(!graph.is_visible(p(1.0, 1.5), p(3.0, 1.5)));
    // Along the map border (outside counts as blocked): allowed, a face.
    assert!(graph.is_visible(p(0.0, 0.0), p(4.0, 0.0)));
}

#[test]
fn is_visible_face_between_two_blocked_squares_is_closed() {
    let g = grid(
        "....
         .##.
         .##.
         ....",
    );
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    assert!(!graph.is_visible(p(1.0, 2.0), p(3.0, 2.0)));
    assert!(!graph.is_visible(p(2.0, 1.0), p(2.0, 3.0)));
}

#[test]
fn is_visible_axis_segment_through_pinch_vertex_is_closed() {
    // Horizontal line y = 1 with blocked (1,0) above-left and (2,1) below-right.
    let g = grid(
        ".#..
         ..#.",
    );
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    assert!(!graph.is_visible(p(0.0, 1.0), p(4.0, 1.0)));
    assert!(!graph.is_visible(p(2.0, 0.0), p(2.0, 2.0)));
}

#[test]
fn new_radius_inflates_by_the_closed_square_rule() {
    // r = 2.5: Δ up to 3 per axis, but not (3, 3) (gap (2, 2): 2.83 > 2.5).
    let mut g = OccupancyGrid::new_free(9, 9);
    g.set_state(4, 4, indoorsim_core::CellState::Occupied);
    let graph = VisibilityGraph::new(&g, 2.5).unwrap();
    assert!(graph.is_cell_blocked(1, 4));
    assert!(graph.is_cell_blocked(2, 2));
    assert!(graph.is_cell_blocked(1, 2));
    assert!(!graph.is_cell_blocked(1, 1));
    assert!(!graph.is_cell_blocked(0, 4));
    // r = 3: a full 7x7 square.
    let graph = VisibilityGraph::new(&g, 3.0).unwrap();
    assert!(graph.is_cell_blocked(1, 1));
    assert!(!graph.is_cell_blocked(0, 1));
}

#[test]
fn shortest_path_with_radius_keeps_clear_of_the_pillar() {
    // A pillar in a 20x9 room; with r = 1 it grows to a 3x3 block.
    let mut g = OccupancyGrid::new_free(20, 9);
    g.set_state(10, 4, indoorsim_core::CellState::Occupied);
    let path = optimal_path(&g, 1.0, p(2.5, 4.5), p(17.5, 4.5)).unwrap().unwrap();
    // Corners of the inflated block [9, 12] x [3, 6]: over (9, 3) and (12, 3).
    let expected = (6.5f64.powi(2) + 1.5f64.powi(2)).sqrt() + 3.0 + (5.5f64.powi(2) + 1.5f64.powi(2)).sqrt();
    assert!((path.length - expected).abs() < EPS, "{path:?}");
}

#[test]
fn shortest_path_blocked_start_or_unreachable_goal_is_none() {
    let g = grid(
        "..#..
         ..#..
         ..#..",
    );
    assert_eq!(optimal_path(&g, 0.0, p(2.5, 0.5), p(0.5, 0.5)).unwrap(), None);
    assert_eq!(optimal_path(&g, 0.0, p(0.5, 0.5), p(4.5, 2.5)).unwrap(), None);
    // Touching the wall counts as blocked.
    assert_eq!(optimal_path(&g, 0.0, p(2.0, 0.5), p(0.5, 0.5)).unwrap(), None);
    // Outside the map.
    assert_eq!(optimal_path(&g, 0.0, p(-1.0, 0.5), p(0.5, 0.5)).unwrap(), None);
}

#[test]
fn new_bad_radius_is_a_typed_error() {
    let g = grid("..");
    assert_eq!(VisibilityGraph::new(&g, -1.0).unwrap_err(), OptimalError::InvalidRadius { value: -1.0 });
    assert!(matches!(VisibilityGraph::new(&g, Real::NAN), Err(OptimalError::InvalidRadius { .. })));
    let err = optimal_path(&g, 0.0, p(Real::NAN, 0.5), p(0.5, 0.5)).unwrap_err();
    assert!(matches!(err, OptimalError::NonFinitePoint { name: "start", .. }));
    assert_eq!(err.to_string(), "start must be finite, got (NaN, 0.5)");
}

// ---------------------------------------------------------------------------
// Independent references.

/// Brute-force inflation: the distance between closed squares, per pair.
fn brute_inflated(g: &OccupancyGrid, r: Real) -> Vec<bool> {
    let (w, h) = (g.width(), g.height());
    let mut out = vec![false; w * h];
    for row in 0..h {
        for col in 0..w {
            out[row * w + col] = (0..h).any(|r2| {
                (0..w).any(|c2| {
                    if !g.is_blocked(c2, r2) {
                        return false;
                    }
                    let dx = ((col as Real - c2 as Real).abs() - 1.0).max(0.0);
                    let dy = ((row as Real - r2 as Real).abs() - 1.0).max(0.0);
                    (c2 == col && r2 == row) || (dx * dx + dy * dy).sqrt() < r
                })
            });
        }
    }
    out
}

/// Whether segment `a → b` meets the open square `(c, r) + (0, 1)²`
/// (Liang–Barsky with strict inequalities), by plain clipping.
pub(super) fn meets_open_square(a: Point, b: Point, c: i64, r: i64) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let d = b - a;
    for (start, delta, lo, hi) in [(a.x, d.x, c as Real, c as Real + 1.0), (a.y, d.y, r as Real, r as Real + 1.0)] {
        if delta == 0.0 {
            if start <= lo || start >= hi {
                return false;
            }
        } else {
            let (mut ta, mut tb) = ((lo - start) / delta, (hi - start) / delta);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
        }
    }
    t0 < t1
}

/// Squared distance from segment `a → b` to the closed square of cell `(c, r)`
/// (0 when they touch), by sampling the analytic point–box distance at the
/// closest parameter found by ternary search (the function is convex in t).
pub(super) fn segment_square_distance(a: Point, b: Point, c: i64, r: i64) -> Real {
    let dist = |t: Real| {
        let q = a + (b - a) * t;
        let dx = (c as Real - q.x).max(q.x - (c as Real + 1.0)).max(0.0);
        let dy = (r as Real - q.y).max(q.y - (r as Real + 1.0)).max(0.0);
        dx * dx + dy * dy
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        if dist(m1) < dist(m2) { hi = m2 } else { lo = m1 }
    }
    dist((lo + hi) / 2.0).min(dist(0.0)).min(dist(1.0))
}

/// 8-connected Dijkstra (diagonal √2, no corner cutting) between cell centres
/// on a blocked mask; outside the map is blocked.
fn grid_dijkstra(w: usize, h: usize, blocked: &[bool], from: (usize, usize), to: (usize, usize)) -> Option<Real> {
    let is_blocked =
        |c: i64, r: i64| c < 0 || r < 0 || c >= w as i64 || r >= h as i64 || blocked[r as usize * w + c as usize];
    let mut dist = vec![Real::INFINITY; w * h];
    let mut heap = BinaryHeap::new();
    dist[from.1 * w + from.0] = 0.0;
    heap.push(Entry { f: 0.0, node: (from.1 * w + from.0) as u32 });
    while let Some(Entry { f, node }) = heap.pop() {
        let node = node as usize;
        if f > dist[node] {
            continue;
        }
        let (c, r) = ((node % w) as i64, (node / w) as i64);
        if (c as usize, r as usize) == to {
            return Some(f);
        }
        for dc in -1..=1i64 {
            for dr in -1..=1i64 {
                if (dc, dr) == (0, 0) || is_blocked(c + dc, r + dr) {
                    continue;
                }
                if dc != 0 && dr != 0 && (is_blocked(c + dc, r) || is_blocked(c, r + dr)) {
                    continue;
                }
                let step = if dc != 0 && dr != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
                let next = ((r + dr) as usize) * w + (c + dc) as usize;
                if f + step < dist[next] {
                    dist[next] = f + step;
                    heap.push(Entry { f: f + step, node: next as u32 });
                }
            }
        }
    }
    None
}

/// Dijkstra over the *full* visibility graph on every grid vertex (no corner
/// selection, no tangent or ellipse pruning) using the same edge test.
fn full_graph_dijkstra(graph: &VisibilityGraph, start: Point, goal: Point) -> Option<Real> {
    let mut nodes = vec![start, goal];
    for y in 0..=graph.height() as i64 {
        for x in 0..=graph.width() as i64 {
            // Every vertex but a diagonal pair (which no free path can cross).
            let b = |c: i64, r: i64| graph.is_cell_blocked(c, r);
            let pair = (b(x - 1, y - 1) && b(x, y) && !b(x, y - 1) && !b(x - 1, y))
                || (b(x, y - 1) && b(x - 1, y) && !b(x - 1, y - 1) && !b(x, y));
            if !pair {
                nodes.push(p(x as Real, y as Real));
            }
        }
    }
    let n = nodes.len();
    let mut dist = vec![Real::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let u = (0..n).filter(|&i| !done[i]).min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
        if dist[u].is_infinite() {
            return None;
        }
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && graph.is_visible(nodes[u], nodes[v]) {
                let d = dist[u] + (nodes[v] - nodes[u]).norm();
                if d < dist[v] {
                    dist[v] = d;
                }
            }
        }
    }
    None
}

fn random_map() -> impl Strategy<Value = OccupancyGrid> {
    (4usize..11, 4usize..9).prop_flat_map(|(w, h)| {
        prop::collection::vec(prop::bool::weighted(0.3), w * h)
            .prop_map(move |cells| OccupancyGrid::from_cells(w, h, cells.into_iter().map(u8::from).collect()).unwrap())
    })
}

/// A point on the quarter-cell lattice, so corner-grazing cases are frequent.
fn lattice_point(w: usize, h: usize) -> impl Strategy<Value = Point> {
    (0..=(4 * w), 0..=(4 * h)).prop_map(|(x, y)| p(x as Real / 4.0, y as Real / 4.0))
}

fn map_and_points() -> impl Strategy<Value = (OccupancyGrid, Point, Point)> {
    random_map().prop_flat_map(|g| {
        let (w, h) = (g.width(), g.height());
        (Just(g), lattice_point(w, h), lattice_point(w, h))
    })
}

#[test]
fn zero_length_segment_is_visible_unless_strictly_inside_a_blocked_square() {
    let g = OccupancyGrid::from_ascii("...\n.#.\n...").unwrap();
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    assert!(!graph.is_visible(p(1.5, 1.25), p(1.5, 1.25)));
    assert!(graph.is_visible(p(1.0, 1.5), p(1.0, 1.5)), "on the square's face: touching only");
    assert!(graph.is_visible(p(0.5, 0.5), p(0.5, 0.5)));
    assert!(!graph.is_visible(p(-0.5, 0.5), p(-0.5, 0.5)), "outside the map");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn new_inflation_matches_brute_force(g in random_map(), r in prop::sample::select(vec![0.0, 0.5, 1.0, 1.5, 2.2, 3.0])) {
        let graph = VisibilityGraph::new(&g, r).unwrap();
        let reference = brute_inflated(&g, r);
        for row in 0..g.height() {
            for col in 0..g.width() {
                prop_assert_eq!(graph.is_cell_blocked(col as i64, row as i64), reference[row * g.width() + col]);
            }
        }
    }

    #[test]
    fn is_visible_agrees_with_brute_force_on_clear_cases((g, a, b) in map_and_points()) {
        let graph = VisibilityGraph::new(&g, 0.0).unwrap();
        let (w, h) = (g.width() as i64, g.height() as i64);
        let blocked: Vec<(i64, i64)> = (-1..=h)
            .flat_map(|r| (-1..=w).map(move |c| (c, r)))
            .filter(|&(c, r)| graph.is_cell_blocked(c, r))
            .collect();
        let enters = blocked.iter().any(|&(c, r)| meets_open_square(a, b, c, r));
        let clear = blocked.iter().all(|&(c, r)| segment_square_distance(a, b, c, r) > 1e-12);
        let visible = graph.is_visible(a, b);
        if enters {
            prop_assert!(!visible, "segment enters a blocked square but was visible");
        }
        if clear {
            prop_assert!(visible, "segment clear of every blocked square but not visible");
        }
    }

    #[test]
    fn shortest_path_is_bounded_by_line_and_grid_dijkstra(
        (g, a, b) in map_and_points(),
        r in prop::sample::select(vec![0.0, 0.5, 1.0]),
    ) {
        let graph = VisibilityGraph::new(&g, r).unwrap();
        let result = graph.shortest_path(a, b).unwrap();
        if !graph.is_point_free(a) || !graph.is_point_free(b) {
            prop_assert!(result.is_none());
            return Ok(());
        }
        let (w, h) = (g.width(), g.height());
        let blocked = brute_inflated(&g, r);
        let cell = |q: Point| ((q.x.floor() as usize).min(w - 1), (q.y.floor() as usize).min(h - 1));
        let centre = |c: (usize, usize)| p(c.0 as Real + 0.5, c.1 as Real + 0.5);
        let grid_len = grid_dijkstra(w, h, &blocked, cell(a), cell(b))
            .map(|d| d + (centre(cell(a)) - a).norm() + (b - centre(cell(b))).norm());
        match (result, grid_len) {
            (None, None) => {}
            (Some(path), Some(upper)) => {
                prop_assert!(path.length >= (b - a).norm() - EPS);
                prop_assert!(path.length <= upper + EPS, "{} > grid {}", path.length, upper);
                prop_assert!((length_of(&path) - path.length).abs() < 1e-6);
                for seg in path.waypoints.windows(2) {
                    for row in 0..h as i64 {
                        for col in 0..w as i64 {
                            if blocked[row as usize * w + col as usize] {
                                prop_assert!(!meets_open_square(seg[0], seg[1], col, row));
                            }
                        }
                    }
                }
            }
            (found, upper) => prop_assert!(false, "reachability differs: {:?} vs grid {:?}", found, upper),
        }
    }

    #[test]
    fn shortest_path_equals_full_vertex_graph((g, a, b) in map_and_points()) {
        let graph = VisibilityGraph::new(&g, 0.0).unwrap();
        let ours = graph.shortest_path(a, b).unwrap().map(|path| path.length);
        let reference = if graph.is_point_free(a) && graph.is_point_free(b) {
            full_graph_dijkstra(&graph, a, b)
        } else {
            None
        };
        match (ours, reference) {
            (Some(x), Some(y)) => prop_assert!((x - y).abs() < 1e-9, "ours {x} vs full graph {y}"),
            (x, y) => prop_assert_eq!(x, y),
        }
    }
}

// ---------------------------------------------------------------------------
// The candidate sweep against looking at every corner.

/// The search of [`VisibilityGraph::shortest_path`] with every corner as a
/// candidate of every expansion (no sweep), the graph's reference.
fn every_corner_length(graph: &VisibilityGraph, start: Point, goal: Point) -> Option<Real> {
    if !graph.is_point_free(start) || !graph.is_point_free(goal) {
        return None;
    }
    if graph.is_visible(start, goal) {
        return Some((goal - start).norm());
    }
    let bound = graph.grid_upper_bound(start, goal)?;
    let all: Vec<u32> = (0..graph.corner_count() as u32).collect();
    graph.search(start, goal, bound, |_, _, out| out.extend_from_slice(&all)).map(|path| path.length)
}

/// Maps with walls as well as clutter: `walls` random wall segments (1–2
/// cells thick, axis-aligned) over random clutter of density `percent`.
fn walled_map() -> impl Strategy<Value = OccupancyGrid> {
    (6usize..48, 6usize..40, 0u32..12, prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0..4u8), 0..12))
        .prop_flat_map(|(w, h, percent, walls)| {
            prop::collection::vec(0u32..100, w * h).prop_map(move |noise| {
                let mut cells: Vec<u8> = noise.iter().map(|&n| u8::from(n < percent)).collect();
                for &(fx, fy, fl, kind) in &walls {
                    let (x0, y0) = ((fx * w as f64) as usize, (fy * h as f64) as usize);
                    let thick = 1 + usize::from(kind & 1);
                    let (cw, ch) = if kind & 2 == 0 {
                        (((fl * w as f64) as usize).max(1), thick)
                    } else {
                        (thick, ((fl * h as f64) as usize).max(1))
                    };
                    for r in y0..(y0 + ch).min(h) {
                        for c in x0..(x0 + cw).min(w) {
                            cells[r * w + c] = 1;
                        }
                    }
                }
                OccupancyGrid::from_cells(w, h, cells).unwrap()
            })
        })
}

fn walled_map_and_points() -> impl Strategy<Value = (OccupancyGrid, Point, Point)> {
    walled_map().prop_flat_map(|g| {
        let (w, h) = (g.width(), g.height());
        (Just(g), lattice_point(w, h), lattice_point(w, h))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn sweep_lists_every_visible_corner(
        (g, origin, _) in walled_map_and_points(),
        r in prop::sample::select(vec![0.0, 0.5, 1.0, 1.5]),
        range in 1.0..60.0f64,
        on_corner in any::<prop::sample::Index>(),
        use_corner in any::<bool>(),
    ) {
        let graph = VisibilityGraph::new(&g, r).unwrap();
        let corners: Vec<Point> = graph.corners().collect();
        let origin = if use_corner && !corners.is_empty() { corners[on_corner.index(corners.len())] } else { origin };
        let mut listed = Vec::new();
        graph.sight.candidates(origin, range, &mut SweepScratch::default(), &mut listed);
        for (id, &corner) in corners.iter().enumerate() {
            let near = (corner.x - origin.x).abs().max((corner.y - origin.y).abs()) <= range;
            if near && corner != origin && graph.is_visible(origin, corner) {
                prop_assert!(listed.contains(&(id as u32)), "visible corner {corner:?} from {origin:?} not listed");
            }
        }
    }

    #[test]
    fn shortest_path_equals_the_every_corner_search(
        (g, a, b) in walled_map_and_points(),
        r in prop::sample::select(vec![0.0, 0.5, 1.0]),
    ) {
        let graph = VisibilityGraph::new(&g, r).unwrap();
        let ours = graph.shortest_path(a, b).unwrap().map(|path| path.length);
        match (ours, every_corner_length(&graph, a, b)) {
            (Some(x), Some(y)) => prop_assert!((x - y).abs() <= 1e-9 * y.max(1.0), "sweep {x} vs every corner {y}"),
            (x, y) => prop_assert_eq!(x, y),
        }
    }
}

#[test]
fn shortest_path_on_a_maze_equals_the_every_corner_search() {
    // A 1-cell-corridor maze drawn by a depth-first backtracker: the sweep's
    // hard case for correctness (every corner is a grazing tangent) and the
    // one it is fastest on.
    let (w, h) = (61, 41);
    let mut cells = vec![1u8; w * h];
    let (cols, rows) = ((w - 1) / 2, (h - 1) / 2);
    let mut visited = vec![false; cols * rows];
    let mut stack = vec![(0usize, 0usize)];
    let mut state = 7u64;
    visited[0] = true;
    cells[w + 1] = 0;
    while let Some(&(i, j)) = stack.last() {
        let next: Vec<(usize, usize)> = [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)]
            .into_iter()
            .filter(|&(a, b)| a < cols && b < rows && !visited[b * cols + a])
            .collect();
        if next.is_empty() {
            stack.pop();
            continue;
        }
        state = crate::run_seed(state, 1);
        let (a, b) = next[(state % next.len() as u64) as usize];
        visited[b * cols + a] = true;
        cells[(2 * b + 1) * w + 2 * a + 1] = 0;
        cells[(j + b + 1) * w + i + a + 1] = 0;
        stack.push((a, b));
    }
    let graph = VisibilityGraph::new(&OccupancyGrid::from_cells(w, h, cells).unwrap(), 0.0).unwrap();
    for (a, b) in [((1.5, 1.5), (59.5, 39.5)), ((1.5, 39.5), (59.5, 1.5)), ((29.5, 19.5), (1.5, 1.5))] {
        let (a, b) = (p(a.0, a.1), p(b.0, b.1));
        let ours = graph.shortest_path(a, b).unwrap().unwrap().length;
        let reference = every_corner_length(&graph, a, b).unwrap();
        assert!((ours - reference).abs() <= 1e-9 * reference, "{ours} vs {reference}");
    }
}

// ---------------------------------------------------------------------------
// MovingAI cross-check.

/// The repository's copies of the MovingAI files (`tests/data/real/movingai/`).
pub(super) fn movingai_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/real/movingai")
}

/// A map file through core's loader (any format it knows).
pub(super) fn load_map(path: &std::path::Path) -> OccupancyGrid {
    indoorsim_core::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// `(bucket, start, goal, optimal)` rows of a `.scen` file through core's
/// importer, start and goal at cell centres (SPEC §12: index + 0.5).
pub(super) fn load_scen(path: &std::path::Path) -> Vec<(u32, Point, Point, Real)> {
    let problems = indoorsim_core::grid::movingai::load_scen(path).unwrap_or_else(|e| panic!("{e}"));
    problems.into_iter().map(|p| (p.bucket, p.start(), p.goal(), p.optimal_length)).collect()
}

#[test]
fn shortest_path_8room_never_longer_than_scen_optimum() {
    let dir = movingai_dir();
    let g = load_map(&dir.join("8room_000.map"));
    let rows = load_scen(&dir.join("8room_000.map.scen"));
    assert_eq!((g.width(), g.height(), rows.len()), (512, 512, 2140));
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    // Every 25th row among buckets <= 60 (lengths up to ~240 cells), plus the
    // first and the last of them: short and medium paths through many doors.
    let sample: Vec<_> = rows.iter().filter(|r| r.0 <= 60).step_by(25).collect();
    assert!(sample.len() >= 20);
    for (bucket, start, goal, optimal8) in sample {
        let path = graph
            .shortest_path(*start, *goal)
            .unwrap()
            .unwrap_or_else(|| panic!("bucket {bucket}: {start:?} -> {goal:?} unreachable"));
        assert!(path.length <= optimal8 + 1e-6, "bucket {bucket}: {} > scen {optimal8}", path.length);
        assert!(path.length >= (goal - start).norm() - 1e-9);
        let reference = every_corner_length(&graph, *start, *goal).unwrap();
        assert!((path.length - reference).abs() <= 1e-9 * reference, "bucket {bucket}: {} vs {reference}", path.length);
    }
}

#[test]
fn shortest_path_arena2_equals_the_every_corner_search_on_every_row() {
    let dir = movingai_dir();
    let g = load_map(&dir.join("arena2.map"));
    let graph = VisibilityGraph::new(&g, 0.0).unwrap();
    let rows = load_scen(&dir.join("arena2.map.scen"));
    for (bucket, start, goal, optimal8) in &rows {
        let ours = graph.shortest_path(*start, *goal).unwrap().map(|path| path.length);
        let reference = every_corner_length(&graph, *start, *goal);
        match (ours, reference) {
            (Some(x), Some(y)) => {
                assert!((x - y).abs() <= 1e-9 * y, "bucket {bucket}: {x} vs {y}");
                assert!(x <= optimal8 + 1e-6, "bucket {bucket}: {x} > scen {optimal8}");
            }
            (x, y) => assert_eq!(x, y, "bucket {bucket}: {start:?} -> {goal:?}"),
        }
    }
}
