//! Planner benchmarks on a deterministic 641 × 481 floor plan
//! (`indoorsim_testkit::rooms`: 8 × 6 rooms of 80 cells, 12-cell doors, plus
//! a few pillars): a same-room pair and a far pair across the plan, λ = 50,
//! default budget, robot radius 1. Each iteration plans with the next seed,
//! so the figures average over seeds.
//!
//! A second group plans the work `benches/compare_ompl.sh` times against
//! OMPL: scenario A's map with full knowledge, the far pair
//! `60.5,200.5 → 400.5,480.5`, a point robot, RRT\* in first-solution mode,
//! a fresh planner and the next seed's planner stream per iteration (as
//! `indoorsim plan`), the checker built once outside the timing.
//!
//! A third group (`rrt-connect-short`) measures RRT-Connect's fixed cost per
//! call: short queries (free start and goal 40–120 cells apart) on 10
//! seeded multi-room plans (`indoorsim_testkit::FloorPlan::offices`), a
//! fresh planner per query as `indoorsim plan` and the OMPL harness make,
//! cycling through the 10 × 20 queries.
//!
//! Run with `cargo bench --bench planners`.

use criterion::{Criterion, criterion_group, criterion_main};
use indoorsim_core::{CellState, Occupancy, OccupancyGrid, Point};
use indoorsim_planners::{Bounds, PlanRequest, Planner, PlannerConfig, RrtStar, RrtStarParams, by_name};
use indoorsim_sim::{PlanQuery, run_seed};
use indoorsim_testkit::{FloorPlan, GridChecker, room_centre, rooms};
use rand::SeedableRng;

/// The plan: [`rooms`] with a few pillars, so rooms are not empty boxes.
fn floor_plan() -> OccupancyGrid {
    let mut grid = rooms(8, 6, 80, 12, 2020);
    for (cx, cy) in [(60, 20), (200, 120), (360, 280), (520, 360), (620, 420), (120, 300)] {
        for y in cy - 6..cy + 6 {
            for x in cx - 6..cx + 6 {
                grid.set_state(x, y, CellState::Occupied);
            }
        }
    }
    grid
}

fn bench_planners(c: &mut Criterion) {
    let grid = floor_plan();
    let checker = GridChecker::new(&grid, 1.0);
    let bounds = Bounds::of_map(grid.width(), grid.height());
    let pairs = [
        ("same-room", Point::new(15.5, 15.5), Point::new(65.5, 65.5)),
        ("far", room_centre(0, 0, 80), room_centre(7, 5, 80)),
    ];
    let mut group = c.benchmark_group("planners");
    group.sample_size(20);
    for (pair, start, goal) in pairs {
        let req = PlanRequest::new(&checker, start, goal, bounds);
        let mut planners: Vec<(String, Box<dyn Planner>)> = ["rrt", "rrt-connect", "rrt-star", "rrt-dynamic"]
            .iter()
            .map(|&n| (n.to_string(), by_name(n).expect("known planner")))
            .collect();
        let first = RrtStar::new(RrtStarParams { refine_samples: 0, ..Default::default() }).expect("valid");
        planners.push(("rrt-star-first".into(), Box::new(first)));
        for (name, mut planner) in planners {
            let mut seed = 0u64;
            group.bench_function(format!("{name}/{pair}"), |b| {
                b.iter(|| {
                    seed += 1;
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                    planner.plan(&req, &mut rng).expect("solvable pair")
                })
            });
        }
    }
    group.finish();
}

fn bench_scenario_a(c: &mut Criterion) {
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenario_a.png");
    let grid = indoorsim_core::load(&map).expect("scenario A's map loads");
    let query =
        PlanQuery::new(&grid, Point::new(60.5, 200.5), Point::new(400.5, 480.5), 0.0).expect("free start and goal");
    let mut group = c.benchmark_group("scenario-a-far");
    group.sample_size(30);
    for name in ["rrt", "rrt-connect", "rrt-star"] {
        let mut i = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                let mut config = PlannerConfig::new(name).expect("known planner");
                config.set_refine_samples(0);
                let mut planner = config.build();
                let outcome = query.run(planner.as_mut(), run_seed(0, i % 100));
                assert_eq!(outcome.status, "solved");
                outcome
            })
        });
    }
    group.finish();
}

/// 20 queries of free poses 40–120 cells apart on each of 10 offices plans.
fn short_queries() -> Vec<PlanQuery> {
    let mut queries = Vec::new();
    for seed in 0..10 {
        let plan = FloorPlan::offices(640, 480, seed);
        let grid = OccupancyGrid::from_cells(plan.width, plan.height, plan.cells.clone()).expect("a generated plan");
        let poses = plan.free_poses(4000, seed + 100);
        let mut pairs = poses.chunks_exact(2).filter_map(|w| {
            let (a, b) = (Point::new(w[0].0, w[0].1), Point::new(w[1].0, w[1].1));
            ((40.0..120.0).contains(&(b - a).norm())).then_some((a, b))
        });
        let mut taken = 0;
        while taken < 20 {
            let (a, b) = pairs.next().expect("enough pairs");
            if let Ok(query) = PlanQuery::new(&grid, a, b, 0.0) {
                queries.push(query);
                taken += 1;
            }
        }
    }
    queries
}

fn bench_short_queries(c: &mut Criterion) {
    let queries = short_queries();
    let mut group = c.benchmark_group("rrt-connect-short");
    group.sample_size(30);
    let mut i = 0u64;
    group.bench_function("fresh-planner", |b| {
        b.iter(|| {
            i += 1;
            let query = &queries[i as usize % queries.len()];
            let mut planner = by_name("rrt-connect").expect("known planner");
            query.run(planner.as_mut(), run_seed(0, i % 100))
        })
    });
    group.finish();
}

criterion_group!(benches, bench_planners, bench_scenario_a, bench_short_queries);
criterion_main!(benches);
