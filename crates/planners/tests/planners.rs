//! Planner integration tests: route validity on random multi-room plans
//! (checked against the brute-force reference), OMPL-style success-rate
//! bounds over 100 seeds, path-quality ordering, typed failures and
//! reproducibility. No timing asserts.

mod support {
    pub(crate) mod grid_checker;
}

mod grid {
    mod planners;
}

use indoorsim_core::{OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{BruteForceChecker, CheckerKind, CollisionChecker, MapChecker, inflate_grid};
use indoorsim_planners::{
    Bounds, Plan, PlanError, PlanRequest, Planner, RrtStar, RrtStarParams, all_planner_names, by_name,
    grid_planner_names, informed_planner_names, planner_names, route_length, variant_names,
};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use support::grid_checker::{GridChecker, room_centre, rooms};

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Panics unless `plan` is valid for `req` on the brute-force `reference`.
fn assert_route_valid(plan: &Plan, req: &PlanRequest<'_>, reference: &BruteForceChecker) {
    assert_eq!(plan.route.first(), Some(&req.start), "route must start at the start");
    assert_eq!(plan.route.last(), Some(&req.goal), "route must end at the exact goal");
    for w in plan.route.windows(2) {
        assert_ne!(w[0], w[1], "repeated consecutive point in {:?}", plan.route);
        assert!((w[1] - w[0]).norm() <= req.range + 1e-9, "edge {:?} -> {:?} longer than λ", w[0], w[1]);
        assert!(reference.segment_free(w[0], w[1]), "edge {:?} -> {:?} collides", w[0], w[1]);
    }
}

/// The far pair of the statistical tests: 4 × 3 rooms of 40 cells, from the
/// top-left room to the bottom-right one (at least 5 doors apart).
fn far_pair_map() -> OccupancyGrid {
    rooms(4, 3, 40, 5, 7)
}

fn far_request<'a>(checker: &'a dyn CollisionChecker, grid: &OccupancyGrid) -> PlanRequest<'a> {
    PlanRequest::new(checker, room_centre(0, 0, 40), room_centre(3, 2, 40), Bounds::of_map(grid.width(), grid.height()))
}

use indoorsim_core::Occupancy;

/// From the first room's centre to the last one's on a [`rooms`] plan of
/// `cols × rows` rooms of `room` cells, with λ (and the goal tolerance)
/// `range` rounded to whole cells.
fn corner_to_corner<'a>(
    checker: &'a dyn CollisionChecker,
    grid: &OccupancyGrid,
    cols: usize,
    rows: usize,
    room: usize,
    range: Real,
) -> PlanRequest<'a> {
    let (start, goal) = (room_centre(0, 0, room), room_centre(cols - 1, rows - 1, room));
    let mut req = PlanRequest::new(checker, start, goal, Bounds::of_map(grid.width(), grid.height()));
    req.range = range.round();
    req.goal_tolerance = req.range;
    req
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn every_route_is_free_on_the_map_it_was_planned_on(
        cols in 2usize..4, rows in 1usize..3, room in 16usize..36, door in 3usize..6,
        map_seed in 0u64..1000, seed in 0u64..1000,
        radius_index in 0usize..3, planner_index in 0usize..9, range in 8.0..60.0f64,
    ) {
        let radius = [0.0, 0.5, 1.0][radius_index];
        let grid = rooms(cols, rows, room, door, map_seed);
        let checker = GridChecker::new(&grid, radius);
        let reference = BruteForceChecker::new(grid.clone(), radius);
        let req = corner_to_corner(&checker, &grid, cols, rows, room, range);
        // The sampling planners: the source study's, their variants, the informed ones.
        let sampling: Vec<&str> =
            planner_names().iter().chain(variant_names()).chain(informed_planner_names()).copied().collect();
        let name = sampling[planner_index];
        let plan = by_name(name).unwrap().plan(&req, &mut rng(seed)).unwrap();
        assert_route_valid(&plan, &req, &reference);
        prop_assert!(plan.stats.iterations <= req.budget.max_samples);
        prop_assert!(plan.stats.tree_size >= 1);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// No planner returns a route with two equal consecutive points, also
    /// when the start is the goal or within one step of it.
    #[test]
    fn no_two_consecutive_route_points_are_equal(
        room in 16usize..30, map_seed in 0u64..1000, seed in 0u64..1000,
        planner_index in 0usize..9, goal_kind in 0usize..3, dx in -3.0..3.0f64,
    ) {
        let grid = rooms(2, 1, room, 4, map_seed);
        let checker = GridChecker::new(&grid, 0.0);
        let reference = BruteForceChecker::new(grid.clone(), 0.0);
        let start = room_centre(0, 0, room);
        let goal = match goal_kind {
            0 => start,
            1 => Point::new(start.x + dx, start.y),
            _ => room_centre(1, 0, room),
        };
        let req = PlanRequest::new(&checker, start, goal, Bounds::of_map(grid.width(), grid.height()));
        let sampling: Vec<&str> =
            planner_names().iter().chain(variant_names()).chain(informed_planner_names()).copied().collect();
        let plan = by_name(sampling[planner_index]).unwrap().plan(&req, &mut rng(seed)).unwrap();
        assert_route_valid(&plan, &req, &reference);
        prop_assert_eq!(plan.route.len() == 1, start == goal);
    }
}

/// The planner a `<inner>+shortcut` variant wraps.
fn inner_of(variant: &str) -> &str {
    variant.strip_suffix("+shortcut").expect("a shortcut variant")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// A shortcut variant draws exactly its inner planner's samples and
    /// returns a route no longer than the inner one, planned on the
    /// missions' checker (grid walk over the inflated map).
    #[test]
    fn shortcut_routes_are_valid_no_longer_than_the_inner_route_and_reproducible(
        cols in 2usize..4, rows in 1usize..3, room in 14usize..30, door in 3usize..6,
        map_seed in 0u64..1000, seed in 0u64..1000,
        radius_index in 0usize..3, variant_index in 0usize..3, range in 4.0..40.0f64,
    ) {
        let radius = [0.0, 0.5, 1.0][radius_index];
        let grid = rooms(cols, rows, room, door, map_seed);
        let checker =
            MapChecker::from_local_map(&grid, &inflate_grid(&grid, radius), radius, CheckerKind::GridDda, vec![], 0.0)
                .unwrap();
        let reference = BruteForceChecker::new(grid.clone(), radius);
        let req = corner_to_corner(&checker, &grid, cols, rows, room, range);
        let name = variant_names()[variant_index];
        let inner = by_name(inner_of(name)).unwrap().plan(&req, &mut rng(seed)).unwrap();
        let mut variant = by_name(name).unwrap();
        let plan = variant.plan(&req, &mut rng(seed)).unwrap();
        assert_route_valid(&plan, &req, &reference);
        prop_assert!(route_length(&plan.route) <= route_length(&inner.route) + 1e-9);
        prop_assert!(plan.stats.collision_checks > inner.stats.collision_checks);
        prop_assert_eq!(plan.stats.iterations, inner.stats.iterations);
        let again = variant.plan(&req, &mut rng(seed)).unwrap();
        prop_assert_eq!(&again.route, &plan.route);
        prop_assert_eq!(again.stats.collision_checks, plan.stats.collision_checks);
    }
}

/// Plans the far pair with `name` for seeds `0..100`, validating every
/// route; returns the route lengths of the successes.
fn far_pair_lengths(planner: &mut dyn Planner) -> Vec<Real> {
    let grid = far_pair_map();
    let checker = GridChecker::new(&grid, 0.5);
    let reference = BruteForceChecker::new(grid.clone(), 0.5);
    let req = far_request(&checker, &grid);
    let mut lengths = Vec::new();
    for seed in 0..100 {
        if let Ok(plan) = planner.plan(&req, &mut rng(seed)) {
            assert_route_valid(&plan, &req, &reference);
            lengths.push(route_length(&plan.route));
        }
    }
    lengths
}

fn mean(v: &[Real]) -> Real {
    v.iter().sum::<Real>() / v.len() as Real
}

#[test]
fn far_pair_success_rate_is_at_least_99_percent_for_every_planner() {
    for &name in planner_names() {
        let mut planner = by_name(name).unwrap();
        let lengths = far_pair_lengths(planner.as_mut());
        assert!(lengths.len() >= 99, "{name} solved {} of 100", lengths.len());
    }
}

#[test]
fn rrt_star_routes_are_shorter_than_rrt_and_refinement_helps() {
    let rrt = far_pair_lengths(by_name("rrt").unwrap().as_mut());
    let refined = far_pair_lengths(&mut RrtStar::default());
    let first = far_pair_lengths(&mut RrtStar::new(RrtStarParams { refine_samples: 0, ..Default::default() }).unwrap());
    let (rrt, refined, first) = (mean(&rrt), mean(&refined), mean(&first));
    assert!(refined <= rrt, "RRT* mean {refined:.1} > RRT mean {rrt:.1}");
    assert!(first <= rrt, "RRT* first-solution mean {first:.1} > RRT mean {rrt:.1}");
    assert!(refined < first, "refined mean {refined:.1} not below first-solution mean {first:.1}");
}

#[test]
fn unreachable_goal_exhausts_the_budget_for_every_planner() {
    // The goal room has no door.
    let mut grid = rooms(2, 1, 30, 4, 3);
    let width = grid.width();
    for y in 1..30 {
        grid.cells_mut()[y * width + 30] = 1;
    }
    let checker = GridChecker::new(&grid, 0.0);
    for &name in planner_names() {
        let mut req = PlanRequest::new(
            &checker,
            room_centre(0, 0, 30),
            room_centre(1, 0, 30),
            Bounds::of_map(grid.width(), grid.height()),
        );
        req.budget.max_samples = if name == "rrt" { 100_000 } else { 20_000 };
        let err = by_name(name).unwrap().plan(&req, &mut rng(1)).unwrap_err();
        assert_eq!(err, PlanError::BudgetExhausted { samples: req.budget.max_samples }, "{name}");
    }
}

#[test]
fn start_or_goal_inside_an_obstacle_is_a_typed_error_for_every_planner() {
    let grid = rooms(2, 1, 30, 4, 3);
    let checker = GridChecker::new(&grid, 0.5);
    let wall = Point::new(30.5, 1.5);
    for &name in planner_names() {
        let mut planner = by_name(name).unwrap();
        let mut req =
            PlanRequest::new(&checker, wall, room_centre(1, 0, 30), Bounds::of_map(grid.width(), grid.height()));
        assert_eq!(planner.plan(&req, &mut rng(0)), Err(PlanError::StartBlocked), "{name}");
        req.start = room_centre(0, 0, 30);
        req.goal = Point::new(10.0, 0.4); // within 0.5 of the outer wall
        assert_eq!(planner.plan(&req, &mut rng(0)), Err(PlanError::GoalBlocked), "{name}");
        req.goal = Point::new(-3.0, 5.0); // outside the map
        assert_eq!(planner.plan(&req, &mut rng(0)), Err(PlanError::GoalBlocked), "{name}");
    }
}

#[test]
fn same_seed_gives_the_identical_route_for_every_planner() {
    let grid = far_pair_map();
    let checker = GridChecker::new(&grid, 0.5);
    let req = far_request(&checker, &grid);
    for name in all_planner_names() {
        let a = by_name(name).unwrap().plan(&req, &mut rng(42)).unwrap();
        let mut reused = by_name(name).unwrap();
        reused.plan(&req, &mut rng(7)).unwrap(); // buffers reused from another call
        let b = reused.plan(&req, &mut rng(42)).unwrap();
        assert_eq!(a.route, b.route, "{name}");
        if name == "d-star-lite" {
            // It keeps its search: the same request again repairs nothing.
            assert_eq!(b.stats.iterations, 0);
            continue;
        }
        assert_eq!((a.stats.iterations, a.stats.tree_size), (b.stats.iterations, b.stats.tree_size), "{name}");
        assert_eq!(a.stats.collision_checks, b.stats.collision_checks, "{name}");
    }
}

/// The inflated map (radius 2) covers the start, the exact footprint
/// (radius 0.5) does not: SPEC §12 start handling.
#[derive(Debug)]
struct MarginChecker {
    inflated: GridChecker,
    exact: GridChecker,
}

impl CollisionChecker for MarginChecker {
    fn is_free(&self, p: Point) -> bool {
        self.inflated.is_free(p)
    }
    fn resolution(&self) -> Real {
        1.0
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.inflated.segment_free(a, b)
    }
    fn is_free_exact(&self, p: Point) -> bool {
        self.exact.is_free(p)
    }
    fn segment_free_exact(&self, a: Point, b: Point) -> bool {
        self.exact.segment_free(a, b)
    }
    fn grid_cells(&self) -> Option<&dyn indoorsim_planners::collision::GridCells> {
        self.inflated.grid_cells()
    }
}

#[test]
fn start_in_the_inflated_margin_plans_with_an_exact_first_edge() {
    let grid = rooms(2, 1, 30, 8, 3); // doors wide enough for the radius-2 disc
    let checker = MarginChecker { inflated: GridChecker::new(&grid, 2.0), exact: GridChecker::new(&grid, 0.5) };
    let start = Point::new(1.6, 15.0); // 0.6 from the outer wall
    for name in all_planner_names() {
        let req = PlanRequest::new(&checker, start, room_centre(1, 0, 30), Bounds::of_map(grid.width(), grid.height()));
        let plan = by_name(name).unwrap().plan(&req, &mut rng(5)).unwrap();
        assert_eq!(plan.route[0], start);
        assert!(checker.exact.segment_free(plan.route[0], plan.route[1]), "{name}");
        if variant_names().contains(&name) {
            let inner = by_name(inner_of(name)).unwrap().plan(&req, &mut rng(5)).unwrap();
            assert_eq!(plan.route[..2], inner.route[..2], "{name} keeps its inner planner's exact first edge");
        }
        for w in plan.route[1..].windows(2) {
            assert!(checker.inflated.segment_free(w[0], w[1]), "{name}: later edges use the inflated map");
        }
        let mut blocked = req;
        blocked.start = Point::new(1.2, 15.0); // within 0.5 of the wall: blocked for both
        assert_eq!(by_name(name).unwrap().plan(&blocked, &mut rng(5)), Err(PlanError::StartBlocked), "{name}");
    }
}

#[test]
fn grid_checker_agrees_with_brute_force() {
    let grid = rooms(3, 2, 20, 3, 9);
    let mut r = rng(3);
    for radius in [0.0, 0.5, 1.5] {
        let fast = GridChecker::new(&grid, radius);
        let slow = BruteForceChecker::new(grid.clone(), radius);
        for _ in 0..2000 {
            use rand::RngExt;
            let a = Point::new(r.random_range(0..=61) as Real, r.random_range(0..=41) as Real * 0.5 + 10.0);
            let b = a + indoorsim_core::Vector::new(r.random_range(-20.0..20.0), r.random_range(-20.0..20.0));
            assert_eq!(fast.segment_free(a, b), slow.segment_free(a, b), "{a:?} -> {b:?} r = {radius}");
        }
    }
}

/// A 200 × 200 map, free but for a sealed room (walls two cells thick)
/// around `sealed_start()`; the goal outside it is unreachable.
fn sealed_room() -> OccupancyGrid {
    let mut grid = OccupancyGrid::new_free(200, 200);
    for y in 20..81 {
        for x in 20..81 {
            if [20, 21, 79, 80].contains(&x) || [20, 21, 79, 80].contains(&y) {
                grid.cells_mut()[y * 200 + x] = 1;
            }
        }
    }
    grid
}

fn sealed_request(checker: &dyn CollisionChecker, max_samples: u64) -> PlanRequest<'_> {
    let mut req = PlanRequest::new(checker, Point::new(50.5, 50.5), Point::new(150.5, 150.5), Bounds::of_map(200, 200));
    req.budget.max_samples = max_samples;
    req
}

/// Issue #13: planning cost grew quadratically with `max_samples` in a sealed
/// room (the tree crowds a few buckets of the nearest index, and every query
/// scanned them). A large budget now completes quickly and still draws every
/// sample. No timing assert: a regression shows as a test that takes minutes.
#[test]
fn issue_13_sealed_room_with_a_large_sample_budget_draws_every_sample() {
    let grid = sealed_room();
    let checker = GridChecker::new(&grid, 0.0);
    for (name, max_samples) in [
        ("rrt", 150_000),
        ("rrt-connect", 150_000),
        ("rrt-star", 40_000),
        ("rrt-dynamic", 40_000),
        ("bit-star", 40_000),
    ] {
        let req = sealed_request(&checker, max_samples);
        let err = by_name(name).unwrap().plan(&req, &mut rng(3)).unwrap_err();
        assert_eq!(err, PlanError::BudgetExhausted { samples: max_samples }, "{name}");
    }
}

/// Issue #13: `Budget::max_time_s` caps a call's wall time; a sealed room
/// with a sample budget no machine exhausts ends with the typed `TimeLimit`.
#[test]
fn issue_13_time_cap_stops_every_planner_with_a_typed_error() {
    let grid = sealed_room();
    let checker = GridChecker::new(&grid, 0.0);
    for name in all_planner_names() {
        let mut req = sealed_request(&checker, u64::MAX);
        req.budget.max_time_s = Some(0.05);
        let err = by_name(name).unwrap().plan(&req, &mut rng(3)).unwrap_err();
        // A grid search may empty its open list before the cap.
        let exhausted = grid_planner_names().contains(&name) && matches!(err, PlanError::NoGridRoute { .. });
        assert!(
            exhausted
                || matches!(err, PlanError::TimeLimit { max_time_s, samples } if max_time_s == 0.05 && samples > 0),
            "{name}: {err:?}"
        );
    }
    let mut req = sealed_request(&checker, 10);
    for bad in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        req.budget.max_time_s = Some(bad);
        let err = by_name("rrt").unwrap().plan(&req, &mut rng(3)).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { ref name, .. } if name == "max_time_s"), "{bad}: {err:?}");
    }
}
