//! The grid planners (`a-star`, `theta-star`, `d-star-lite`, issue 16):
//! routes valid against the brute-force reference on random multi-room
//! plans, A\* equal to an independent Dijkstra, Theta\* never longer than
//! A\*, and D\* Lite equal to A\* from scratch after every map change while
//! repairing only what a change needs.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use indoorsim_core::{LocalMap, Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{BruteForceChecker, CheckerKind, CollisionChecker, GridDda, MapChecker};
use indoorsim_planners::{
    AStar, Bounds, DStarLite, PlanError, PlanRequest, Planner, ThetaStar, by_name, grid_planner_names,
};
use indoorsim_testkit::FloorPlan;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn rng() -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(0)
}

fn grid_of(plan: &FloorPlan) -> OccupancyGrid {
    OccupancyGrid::from_cells(plan.width, plan.height, plan.cells.clone()).unwrap()
}

/// The mission's checker over a fully known `grid` (no movers).
fn map_checker(grid: &OccupancyGrid, radius: Real) -> MapChecker {
    let mut local = LocalMap::new(grid.width(), grid.height(), radius).unwrap();
    local.insert_hits(
        (0..grid.height()).flat_map(|r| (0..grid.width()).map(move |c| (c, r))).filter(|&(c, r)| grid.is_blocked(c, r)),
    );
    MapChecker::from_local_map(local.raw(), local.inflated(), radius, CheckerKind::GridDda, Vec::new(), 0.0).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn every_grid_route_is_free_on_the_map_it_was_planned_on(
        map_seed in 0u64..1000, pose_seed in 0u64..1000, radius_index in 0usize..4, range in 5.0..60.0f64,
    ) {
        let radius = [0.0, 0.5, 1.0, 3.0][radius_index];
        let plan = FloorPlan::offices(320, 240, map_seed);
        let grid = grid_of(&plan);
        let checker = map_checker(&grid, radius);
        let reference = BruteForceChecker::new(grid.clone(), radius);
        let poses: Vec<Point> = plan
            .free_poses(40, pose_seed)
            .into_iter()
            .map(|(x, y, _)| Point::new(x, y))
            .filter(|&p| checker.is_free(p))
            .collect();
        prop_assume!(poses.len() >= 2);
        let (start, goal) = (poses[0], poses[poses.len() - 1]);
        let mut req = PlanRequest::new(&checker, start, goal, Bounds::of_map(grid.width(), grid.height()));
        req.range = range;
        for name in grid_planner_names() {
            match by_name(name).unwrap().plan(&req, &mut rng()) {
                Ok(p) => {
                    prop_assert_eq!(p.route.first(), Some(&start));
                    prop_assert_eq!(p.route.last(), Some(&goal));
                    for w in p.route.windows(2) {
                        prop_assert!(w[0] != w[1], "{} repeats a point", name);
                        prop_assert!((w[1] - w[0]).norm() <= range + 1e-9, "{} edge longer than λ", name);
                        prop_assert!(reference.segment_free(w[0], w[1]), "{} edge {:?} -> {:?} collides", name, w[0], w[1]);
                    }
                }
                Err(err) => prop_assert!(matches!(err, PlanError::NoGridRoute { .. }), "{}: {:?}", name, err),
            }
        }
    }

    #[test]
    fn a_star_equals_dijkstra_and_theta_star_is_never_longer((w, h, cells, ends) in random_grid()) {
        let grid = OccupancyGrid::from_cells(w, h, cells).unwrap();
        for radius in [0.0, 1.0] {
            let checker = GridDda::from_raw(&grid, radius).unwrap();
            let free = |c: usize, r: usize| cell_free(&grid, radius, c, r);
            let centres: Vec<(usize, usize)> = ends.iter().copied().filter(|&(c, r)| free(c, r)).collect();
            for pair in centres.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let centre = |(c, r): (usize, usize)| Point::new(c as Real + 0.5, r as Real + 0.5);
                let req = PlanRequest::new(&checker, centre(a), centre(b), Bounds::of_map(w, h));
                let expected = dijkstra(w, h, &free, a, b);
                let astar = AStar::default().plan(&req, &mut rng());
                let theta = ThetaStar::default().plan(&req, &mut rng());
                match expected {
                    Some(length) => {
                        let (astar, theta) = (astar.unwrap(), theta.unwrap());
                        prop_assert!((astar.length() - length).abs() < 1e-6, "a-star {} dijkstra {}", astar.length(), length);
                        prop_assert!(theta.length() <= astar.length() + 1e-9, "theta-star {} > a-star {}", theta.length(), astar.length());
                    }
                    None => {
                        prop_assert!(matches!(astar, Err(PlanError::NoGridRoute { .. })), "{:?}", astar);
                        prop_assert!(matches!(theta, Err(PlanError::NoGridRoute { .. })), "{:?}", theta);
                    }
                }
            }
        }
    }
}

/// A random grid of 4–30 × 4–30 cells (about `density` of them occupied)
/// and six cells to join, in order.
fn random_grid() -> impl Strategy<Value = (usize, usize, Vec<u8>, Vec<(usize, usize)>)> {
    (4usize..30, 4usize..30, 0.0f64..0.35).prop_flat_map(|(w, h, density)| {
        (
            Just(w),
            Just(h),
            proptest::collection::vec(proptest::bool::weighted(density).prop_map(u8::from), w * h),
            proptest::collection::vec((0..w, 0..h), 6),
        )
    })
}

/// The cell rule written out again: free when no occupied square lies
/// strictly within `radius` of its square and the disc at its centre stays
/// on the map.
fn cell_free(grid: &OccupancyGrid, radius: Real, c: usize, r: usize) -> bool {
    let (w, h) = (grid.width() as Real, grid.height() as Real);
    let (x, y) = (c as Real + 0.5, r as Real + 0.5);
    if x - radius < 0.0 || y - radius < 0.0 || x + radius > w || y + radius > h {
        return false;
    }
    let reach = radius.ceil() as i64 + 1;
    for dr in -reach..=reach {
        for dc in -reach..=reach {
            let (oc, or) = (c as i64 + dc, r as i64 + dr);
            if oc < 0 || or < 0 || oc as usize >= grid.width() || or as usize >= grid.height() {
                continue;
            }
            if grid.is_blocked(oc as usize, or as usize) {
                // Gap between the two unit squares along each axis.
                let gx = (dc.abs() - 1).max(0) as Real;
                let gy = (dr.abs() - 1).max(0) as Real;
                if gx.hypot(gy) < radius || (dc == 0 && dr == 0) {
                    return false;
                }
            }
        }
    }
    true
}

/// The 8-connected shortest path length between the centres of cells `a`
/// and `b` (diagonals need both side cells free), by textbook Dijkstra.
fn dijkstra(
    w: usize,
    h: usize,
    free: &dyn Fn(usize, usize) -> bool,
    a: (usize, usize),
    b: (usize, usize),
) -> Option<Real> {
    let mut dist = vec![Real::INFINITY; w * h];
    let mut heap = BinaryHeap::new();
    dist[a.1 * w + a.0] = 0.0;
    heap.push(Reverse((0u64, a.1 * w + a.0)));
    let ok = |c: i64, r: i64| c >= 0 && r >= 0 && (c as usize) < w && (r as usize) < h && free(c as usize, r as usize);
    while let Some(Reverse((bits, v))) = heap.pop() {
        let d = Real::from_bits(bits);
        if d > dist[v] {
            continue;
        }
        let (c, r) = ((v % w) as i64, (v / w) as i64);
        if (c as usize, r as usize) == b {
            return Some(d);
        }
        for dc in -1i64..=1 {
            for dr in -1i64..=1 {
                let diagonal = dc != 0 && dr != 0;
                if (dc == 0 && dr == 0) || !ok(c + dc, r + dr) || (diagonal && !(ok(c + dc, r) && ok(c, r + dr))) {
                    continue;
                }
                let n = (r + dr) as usize * w + (c + dc) as usize;
                let nd = d + if diagonal { std::f64::consts::SQRT_2 } else { 1.0 };
                if nd < dist[n] {
                    dist[n] = nd;
                    heap.push(Reverse((nd.to_bits(), n)));
                }
            }
        }
    }
    None
}

/// D\* Lite along a mission-like sequence: the robot senses the plan's walls
/// near it (and some random clutter appears), moves a few route points on,
/// and replans; after every change its route is A\*'s from scratch, point
/// for point, and every call after the first repairs the kept search.
#[test]
fn d_star_lite_after_each_map_change_returns_a_star_s_route() {
    for seed in 0..4u64 {
        let plan = FloorPlan::offices(360, 260, seed);
        let truth = grid_of(&plan);
        let radius = 2.0;
        let mut local = LocalMap::new(truth.width(), truth.height(), radius).unwrap();
        let mut checker =
            MapChecker::for_empty_map(truth.width(), truth.height(), radius, CheckerKind::GridDda).unwrap();
        let mut d_star = DStarLite::default();
        let mut clutter = ChaCha8Rng::seed_from_u64(seed);
        let poses = plan.free_poses(200, seed + 10);
        let ok = |p: &Point| map_checker(&truth, radius).is_free(*p);
        let ends: Vec<Point> = poses.iter().map(|&(x, y, _)| Point::new(x, y)).filter(ok).take(2).collect();
        let (mut start, goal) = (ends[0], ends[1]);
        let mut repairs = 0;
        let mut steps = 0;
        for step in 0..12 {
            steps = step;
            let bounds = Bounds::of_map(truth.width(), truth.height());
            let req = PlanRequest::new(&checker, start, goal, bounds);
            let expected = AStar::default().plan(&req, &mut rng());
            let got = d_star.plan(&req, &mut rng());
            repairs += usize::from(!d_star.last_repair().fresh);
            assert!(step > 0 || d_star.last_repair().fresh);
            match (&expected, &got) {
                (Ok(a), Ok(d)) => {
                    assert_eq!(a.route, d.route, "seed {seed} step {step}");
                }
                (Err(a), Err(d)) => {
                    assert_eq!(std::mem::discriminant(a), std::mem::discriminant(d), "seed {seed} step {step}");
                    break;
                }
                _ => panic!("seed {seed} step {step}: a-star {expected:?}, d-star-lite {got:?}"),
            }
            let route = got.unwrap().route;
            // Sense: the true walls within 40 cells, plus three random blocks.
            let (cx, cy) = (start.x as i64, start.y as i64);
            let mut hits: Vec<(usize, usize)> = Vec::new();
            for r in (cy - 40).max(0)..(cy + 40).min(truth.height() as i64) {
                for c in (cx - 40).max(0)..(cx + 40).min(truth.width() as i64) {
                    if truth.is_blocked(c as usize, r as usize) {
                        hits.push((c as usize, r as usize));
                    }
                }
            }
            use rand::RngExt;
            for _ in 0..3 {
                let (c, r) = (clutter.random_range(0..truth.width()), clutter.random_range(0..truth.height()));
                hits.extend(
                    (0..3)
                        .flat_map(|d| [(c + d, r), (c, r + d)])
                        .filter(|&(c, r)| c < truth.width() && r < truth.height()),
                );
            }
            local.insert_hits(hits);
            checker.update_map(local.changed_raw(), local.changed_inflated());
            // Move on along the route, while the new map lets us stay there.
            let next = route[route.len().min(2) - 1];
            if checker.is_free(next) && next != goal {
                start = next;
            }
        }
        // Fresh only at the start and when a change came near the goal.
        assert!(repairs * 2 >= steps, "seed {seed}: {repairs} repairs in {steps} replans");
    }
}

/// D\* Lite when cells become free as well as blocked (a log-odds local
/// map clears phantoms and re-opens doors): after random sequences of
/// blocking and freeing blocks of cells, told through `GridDda::sync_cells`,
/// its route is A\*'s from scratch, and the kept search is repaired, not redone.
#[test]
fn d_star_lite_after_blocking_and_freeing_returns_a_star_s_route() {
    use rand::RngExt;
    for seed in 0..6u64 {
        let plan = FloorPlan::offices(200, 150, seed);
        let mut cells = grid_of(&plan);
        let mut checker = GridDda::new(&cells, 0.0).unwrap();
        let poses = plan.free_poses(100, seed + 20);
        let ends: Vec<Point> = poses.iter().map(|&(x, y, _)| Point::new(x, y)).take(2).collect();
        let (mut start, goal) = (ends[0], ends[1]);
        let mut changes = ChaCha8Rng::seed_from_u64(seed);
        let (mut repairs, mut freed) = (0, 0);
        let mut d_star = DStarLite::default();
        for step in 0..25 {
            let req = PlanRequest::new(&checker, start, goal, Bounds::of_map(cells.width(), cells.height()));
            let expected = AStar::default().plan(&req, &mut rng());
            let got = d_star.plan(&req, &mut rng());
            repairs += usize::from(!d_star.last_repair().fresh);
            match (&expected, &got) {
                (Ok(a), Ok(d)) => assert_eq!(a.route, d.route, "seed {seed} step {step}"),
                (Err(a), Err(d)) => {
                    assert_eq!(std::mem::discriminant(a), std::mem::discriminant(d), "seed {seed} step {step}")
                }
                _ => panic!("seed {seed} step {step}: a-star {expected:?}, d-star-lite {got:?}"),
            }
            // Block a 3 × 3 block or free a 7 × 7 one (walls included), then
            // tell the checker the cells that changed.
            let (block, size) = if changes.random_bool(0.5) { (true, 3) } else { (false, 7) };
            let mut corner =
                || (changes.random_range(0..cells.width() - size), changes.random_range(0..cells.height() - size));
            // A freeing change goes where something is blocked (walls are thin).
            let (mut c0, mut r0) = corner();
            for _ in 0..100 {
                if block || cells.is_blocked(c0 + size / 2, r0 + size / 2) {
                    break;
                }
                (c0, r0) = corner();
            }
            let mut changed = Vec::new();
            for (c, r) in (r0..r0 + size).flat_map(|r| (c0..c0 + size).map(move |c| (c, r))) {
                if cells.is_blocked(c, r) != block {
                    let width = cells.width();
                    cells.cells_mut()[r * width + c] = u8::from(block);
                    changed.push((c, r));
                }
            }
            freed += usize::from(!block && !changed.is_empty());
            checker.sync_cells(&changed, &cells);
            if let Ok(plan) = got {
                let next = plan.route[plan.route.len().min(2) - 1];
                if checker.is_free(next) && next != goal {
                    start = next;
                }
            }
            if !checker.is_free(start) || !checker.is_free(goal) {
                break;
            }
        }
        assert!(freed > 3 && repairs > 3, "seed {seed}: {freed} freeing changes, {repairs} repairs");
    }
}

/// Changes near the robot (where its scans find them) on a building's far
/// pair are repaired by touching a small part of what a fresh search on the
/// changed map touches: a block beside the route only its own neighbourhood,
/// a block on the route a region around the start.
#[test]
fn d_star_lite_repairs_a_local_change_touching_few_vertices() {
    let plan = FloorPlan::offices(800, 600, 3);
    let grid = grid_of(&plan);
    let radius = 3.0;
    let checker = map_checker(&grid, radius);
    let poses: Vec<Point> =
        plan.free_poses(400, 5).into_iter().map(|(x, y, _)| Point::new(x, y)).filter(|p| checker.is_free(*p)).collect();
    // The farthest pair of the first poses.
    let (start, goal) = poses[..40]
        .iter()
        .flat_map(|&a| poses[..40].iter().map(move |&b| (a, b)))
        .max_by(|x, y| (x.1 - x.0).norm().total_cmp(&(y.1 - y.0).norm()))
        .unwrap();
    let bounds = Bounds::of_map(grid.width(), grid.height());
    let first = AStar::default().plan(&PlanRequest::new(&checker, start, goal, bounds), &mut rng()).unwrap();
    // The route's point 8 cells along, and a point 8 cells beside it.
    let (mut left, mut at) = (8.0, start);
    for w in first.route.windows(2) {
        let d = (w[1] - w[0]).norm();
        if d >= left {
            at = w[0] + (w[1] - w[0]) * (left / d);
            break;
        }
        left -= d;
    }
    let towards = (at - start).normalize();
    let side = indoorsim_core::Vector::new(-towards.y, towards.x);
    for (what, at) in [("beside the route", at + side * 8.0), ("on the route", at)] {
        let mut checker = map_checker(&grid, radius);
        let mut planner = DStarLite::default();
        planner.plan(&PlanRequest::new(&checker, start, goal, bounds), &mut rng()).unwrap();
        let (c, r) = (at.x as usize, at.y as usize);
        let block: Vec<(usize, usize)> = (c - 1..=c + 1).flat_map(|c| (r - 1..=r + 1).map(move |r| (c, r))).collect();
        checker.map_mut().update(&block, &block);
        let req = PlanRequest::new(&checker, start, goal, bounds);
        let repaired = planner.plan(&req, &mut rng()).unwrap();
        let repair = planner.last_repair();
        assert!(!repair.fresh && repair.changed_cells > 0, "{what}: {repair:?}");
        assert_eq!(repaired.route, AStar::default().plan(&req, &mut rng()).unwrap().route, "{what}");
        let mut scratch = DStarLite::default();
        scratch.plan(&req, &mut rng()).unwrap();
        let fresh = scratch.last_repair();
        assert!(
            repair.touched * 4 < fresh.touched,
            "{what}: repair touched {} vertices, a fresh search {}",
            repair.touched,
            fresh.touched
        );
        // The same request again: nothing changed, nothing to expand.
        planner.plan(&req, &mut rng()).unwrap();
        assert_eq!(planner.last_repair().expanded, 0);
    }
}

/// A new goal, or another grid (a rebuilt checker), starts afresh.
#[test]
fn d_star_lite_starts_afresh_on_a_new_goal_or_grid() {
    let checker = GridDda::new(&OccupancyGrid::new_free(60, 40), 0.0).unwrap();
    let bounds = Bounds::of_map(60, 40);
    let mut planner = DStarLite::default();
    let start = Point::new(5.5, 5.5);
    planner.plan(&PlanRequest::new(&checker, start, Point::new(50.5, 30.5), bounds), &mut rng()).unwrap();
    planner.plan(&PlanRequest::new(&checker, start, Point::new(50.5, 20.5), bounds), &mut rng()).unwrap();
    assert!(planner.last_repair().fresh, "new goal");
    let rebuilt = checker.clone();
    planner.plan(&PlanRequest::new(&rebuilt, start, Point::new(50.5, 20.5), bounds), &mut rng()).unwrap();
    assert!(planner.last_repair().fresh, "another grid");
}

/// Checkers without cells are refused with a typed error naming the planner.
#[test]
fn grid_planners_refuse_a_checker_without_cells() {
    let grid = OccupancyGrid::new_free(20, 20);
    let parry = MapChecker::from_local_map(&grid, &grid, 1.0, CheckerKind::Parry, Vec::new(), 0.0).unwrap();
    let req = PlanRequest::new(&parry, Point::new(3.5, 3.5), Point::new(15.5, 15.5), Bounds::of_map(20, 20));
    for name in grid_planner_names() {
        let err = by_name(name).unwrap().plan(&req, &mut rng()).unwrap_err();
        assert_eq!(err, PlanError::NoGrid { planner: (*name).into() });
        assert!(err.to_string().contains(name), "{err}");
    }
}
