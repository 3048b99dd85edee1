//! Grid planner benchmarks (issue 16) on scenario A's 800 × 600 map, robot
//! radius 3 (the scenario's), the far pair `60.5,200.5 → 400.5,480.5`:
//!
//! - `a-star/full-map`: A\* from scratch with the map fully known (the
//!   checker built once outside the timing);
//! - `d-star-lite/replan-after-one-scan`: the mission's situation on A —
//!   scan at the start, plan, drive to the route's first control point,
//!   scan again — and only the replan after that second scan is timed (a
//!   repair of the kept search; the setup builds a fresh planner each time);
//! - `a-star/replan-after-one-scan`: the same replan by A\* from scratch,
//!   for comparison.
//!
//! Run with `cargo bench --bench grid_planners`.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use indoorsim_core::{LocalMap, Occupancy, OccupancyGrid, Point, Pose, RangeSensor, Scan, SensorModel};
use indoorsim_planners::collision::{CheckerKind, MapChecker};
use indoorsim_planners::{AStar, Bounds, DStarLite, PlanRequest, Planner};
use rand::SeedableRng;

const RADIUS: f64 = 3.0;
const START: Point = Point::new(60.5, 200.5);
const GOAL: Point = Point::new(400.5, 480.5);

fn scenario_a_map() -> OccupancyGrid {
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenario_a.png");
    indoorsim_core::load(&map).expect("scenario A's map loads")
}

fn rng() -> rand_chacha::ChaCha8Rng {
    rand_chacha::ChaCha8Rng::seed_from_u64(0)
}

/// The mission's local map and checker after one scan from each pose.
struct Sensing {
    sensor: RangeSensor,
    scan: Scan,
    local: LocalMap,
    checker: MapChecker,
}

impl Sensing {
    fn new(grid: &OccupancyGrid) -> Self {
        Self {
            sensor: RangeSensor::new(grid, 150.0, SensorModel::Beams).expect("valid range"),
            scan: Scan::new(),
            local: LocalMap::new(grid.width(), grid.height(), RADIUS).expect("valid radius"),
            checker: MapChecker::for_empty_map(grid.width(), grid.height(), RADIUS, CheckerKind::GridDda)
                .expect("valid radius"),
        }
    }

    fn sense(&mut self, at: Point) {
        self.sensor.sweep(Pose::new(at.x, at.y, 0.0), &[], &mut self.scan);
        self.local.insert_hits(self.scan.static_cells());
        self.checker.update_map(self.local.changed_raw(), self.local.changed_inflated());
    }
}

fn bench_grid_planners(c: &mut Criterion) {
    let grid = scenario_a_map();
    let bounds = Bounds::of_map(grid.width(), grid.height());
    let mut group = c.benchmark_group("grid-planners");
    group.sample_size(50);

    let mut full = Sensing::new(&grid);
    let blocked: Vec<(usize, usize)> = (0..grid.height())
        .flat_map(|r| (0..grid.width()).map(move |c| (c, r)))
        .filter(|&(c, r)| grid.is_blocked(c, r))
        .collect();
    full.local.insert_hits(blocked);
    full.checker.update_map(full.local.changed_raw(), full.local.changed_inflated());
    let req = PlanRequest::new(&full.checker, START, GOAL, bounds);
    let mut astar = AStar::default();
    group.bench_function("a-star/full-map", |b| b.iter(|| astar.plan(&req, &mut rng()).expect("solvable")));

    // Scan, plan, drive to the first control point, scan: the replan's input.
    let second_scan = || {
        let mut sensing = Sensing::new(&grid);
        sensing.sense(START);
        let mut planner = DStarLite::default();
        let first = planner.plan(&PlanRequest::new(&sensing.checker, START, GOAL, bounds), &mut rng()).expect("plan");
        let next = first.route[1];
        sensing.sense(next);
        (sensing, planner, next)
    };
    group.bench_function("d-star-lite/replan-after-one-scan", |b| {
        b.iter_batched(
            second_scan,
            |(sensing, mut planner, at)| {
                let plan = planner.plan(&PlanRequest::new(&sensing.checker, at, GOAL, bounds), &mut rng());
                assert!(!planner.last_repair().fresh);
                // Returned, so their memory is freed outside the timing.
                (plan.expect("replan"), sensing, planner)
            },
            BatchSize::LargeInput,
        )
    });
    let (sensing, _, at) = second_scan();
    let req = PlanRequest::new(&sensing.checker, at, GOAL, bounds);
    group.bench_function("a-star/replan-after-one-scan", |b| b.iter(|| astar.plan(&req, &mut rng()).expect("replan")));
    group.finish();
}

criterion_group!(benches, bench_grid_planners);
criterion_main!(benches);
