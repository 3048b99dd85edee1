//! Collision checker benchmarks: 50-cell segment checks on a 640×480
//! multi-room floor plan (`indoorsim_testkit::FloorPlan::offices`) at robot radius 0 and 3 for the grid traversal
//! checker, parry's BVH walk and parry's generic compound query, plus the
//! incremental map update after ~360 new occupied cells (one scan's worth).
//!
//! Run with `cargo bench --bench collision`. Before the timings it prints the
//! grid checker's false-block rate at radius 3 against the exact capsule.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use indoorsim_core::{CellState, Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::{
    BruteForceChecker, CollisionChecker, GridDda, ParryChecker, ParryQuery, inflate_grid,
};
use indoorsim_testkit::FloorPlan;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

const WIDTH: usize = 640;
const HEIGHT: usize = 480;

/// The sensor bench's 640 × 480 offices plan (jittered rooms, 2-cell walls,
/// doors, furniture).
fn floor_plan() -> OccupancyGrid {
    let plan = FloorPlan::offices(WIDTH, HEIGHT, 7);
    OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).expect("a generated plan")
}

/// `n` segments of length 50 with both ends inside the map (margin 4),
/// random position and direction, seeded.
fn segments(n: usize, seed: u64) -> Vec<(Point, Point)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let a = Point::new(rng.random_range(4.0..WIDTH as Real - 4.0), rng.random_range(4.0..HEIGHT as Real - 4.0));
        let theta: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let b = a + indoorsim_core::Vector::new(theta.cos(), theta.sin()) * 50.0;
        if b.x >= 4.0 && b.y >= 4.0 && b.x <= WIDTH as Real - 4.0 && b.y <= HEIGHT as Real - 4.0 {
            out.push((a, b));
        }
    }
    out
}

/// ~360 new occupied cells: one scan's worth of hits on a new ring of
/// wall fragments around (320, 240) (the update a sensing step makes).
fn new_cells(raw: &OccupancyGrid) -> Vec<(usize, usize)> {
    let mut cells = Vec::new();
    let mut step = 0;
    while cells.len() < 360 {
        let t = (step as Real * 0.5).to_radians();
        let radius = if (step / 4) % 2 == 0 { 40.0 } else { 55.0 } + (step / 720) as Real * 3.0;
        let (c, r) = ((320.0 + radius * t.cos()) as usize, (240.0 + radius * t.sin()) as usize);
        if !raw.is_blocked(c, r) && !cells.contains(&(c, r)) {
            cells.push((c, r));
        }
        step += 1;
    }
    cells
}

fn report_false_blocks(raw: &OccupancyGrid) {
    for radius in [1.0, 3.0] {
        let grid = GridDda::from_raw(raw, radius).unwrap();
        let exact = BruteForceChecker::new(raw.clone(), radius);
        let (mut exact_free, mut false_blocked, mut optimistic) = (0usize, 0usize, 0usize);
        let segs = segments(20_000, 99);
        for &(a, b) in &segs {
            let (fast, truth) = (grid.segment_free(a, b), exact.segment_free(a, b));
            exact_free += usize::from(truth);
            false_blocked += usize::from(truth && !fast);
            optimistic += usize::from(fast && !truth);
        }
        eprintln!(
            "grid-dda r = {radius}: {} of {} random 50-cell segments exactly free; {false_blocked} falsely blocked \
             ({:.2} % of free, {:.2} % of all); {optimistic} optimistic",
            exact_free,
            segs.len(),
            100.0 * false_blocked as Real / exact_free as Real,
            100.0 * false_blocked as Real / segs.len() as Real,
        );
    }
}

fn bench_segments(c: &mut Criterion) {
    let raw = floor_plan();
    report_false_blocks(&raw);
    let segs = segments(1000, 1);
    let mut group = c.benchmark_group("segment_50");
    group.throughput(Throughput::Elements(segs.len() as u64));
    for radius in [0.0, 3.0] {
        let checkers: Vec<(&str, Box<dyn CollisionChecker>)> = vec![
            ("grid-dda", Box::new(GridDda::from_raw(&raw, radius).unwrap())),
            ("parry-bvh", Box::new(ParryChecker::with_query(&raw, radius, ParryQuery::BvhWalk).unwrap())),
            ("parry-generic", Box::new(ParryChecker::with_query(&raw, radius, ParryQuery::Generic).unwrap())),
        ];
        for (name, checker) in &checkers {
            let blocked = segs.iter().filter(|(a, b)| !checker.segment_free(*a, *b)).count();
            eprintln!("{name} r = {radius}: {blocked} of {} benchmark segments blocked", segs.len());
            group.bench_function(format!("{name}/r{radius}"), |bench| {
                bench.iter(|| segs.iter().filter(|(a, b)| checker.segment_free(black_box(*a), black_box(*b))).count())
            });
        }
    }
    group.finish();
}

fn bench_update(c: &mut Criterion) {
    let before = floor_plan();
    let cells = new_cells(&before);
    let mut after = before.clone();
    for &(col, row) in &cells {
        after.set_state(col, row, CellState::Occupied);
    }
    eprintln!("map update: {} new occupied cells", cells.len());
    let mut group = c.benchmark_group("map_update_360");
    for radius in [0.0, 3.0] {
        let inflated_after = inflate_grid(&after, radius);
        let inflated_before = inflate_grid(&before, radius);
        // What the local map reports after the scan: the cells that became
        // blocked in its inflated view.
        let newly_inflated: Vec<(usize, usize)> = (0..after.height())
            .flat_map(|r| (0..after.width()).map(move |c| (c, r)))
            .filter(|&(c, r)| inflated_after.is_blocked(c, r) && !inflated_before.is_blocked(c, r))
            .collect();
        let grid = GridDda::from_raw(&before, radius).unwrap();
        group.bench_function(format!("grid-dda-mark/r{radius}"), |bench| {
            bench.iter_batched_ref(
                || grid.clone(),
                |g| g.mark_blocked(black_box(&newly_inflated)),
                BatchSize::SmallInput,
            )
        });
        group.bench_function(format!("grid-dda-rebuild/r{radius}"), |bench| {
            bench.iter(|| GridDda::new(black_box(&inflated_after), radius).unwrap())
        });
        let parry = ParryChecker::new(&before, radius).unwrap();
        group.bench_function(format!("parry-insert/r{radius}"), |bench| {
            bench.iter_batched_ref(|| parry.clone(), |p| p.mark_occupied(black_box(&cells)), BatchSize::SmallInput)
        });
        group.bench_function(format!("parry-rebuild/r{radius}"), |bench| {
            bench.iter(|| ParryChecker::new(black_box(&after), radius).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_segments, bench_update);
criterion_main!(benches);
