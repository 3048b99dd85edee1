//! Criterion benchmarks of the range sensor (SPEC §9): one 360-beam sweep at
//! range 300 cells from 100 seeded free poses, on a deterministic 640×480
//! multi-room floor plan (`indoorsim_testkit::FloorPlan::offices`) and on the
//! real `nav2_warehouse` map from `tests/data/real/`.
//!
//! `cargo bench --bench sensor`. Besides criterion's timings it prints the
//! mean work per sweep (cells walked exactly, distance-field look-ups).
//! `INDOORSIM_FORCE_PORTABLE=1` runs the default sweep on the portable jump
//! kernel.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use indoorsim_core::sensor::jump_simd::{SimdPath, jump_path};
use indoorsim_core::sensor::{BeamSensor, BinSensor, Scan};
use indoorsim_core::{Occupancy, OccupancyGrid, Pose};
use indoorsim_testkit::FloorPlan;

const RANGE: f64 = 300.0;
const POSES: usize = 100;
/// The warehouse map, relative to the repository root (`tests/data/real/LICENSES.md`).
const WAREHOUSE: &str = "tests/data/real/nav2_warehouse/warehouse.yaml";

/// A bench input: grid plus 100 seeded free poses.
struct Input {
    name: &'static str,
    grid: OccupancyGrid,
    poses: Vec<Pose>,
}

/// `POSES` seeded free poses of a plan.
fn poses(plan: &FloorPlan) -> Vec<Pose> {
    plan.free_poses(POSES, 2024).into_iter().map(|(x, y, t)| Pose::new(x, y, t)).collect()
}

fn floor_plan_input() -> Input {
    let plan = FloorPlan::offices(640, 480, 7);
    let poses = poses(&plan);
    Input {
        name: "floor640",
        grid: OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).expect("plan"),
        poses,
    }
}

/// The warehouse through the map loader; its poses are drawn on the cells
/// it loads as free (unknown cells block, as on any ground truth).
fn warehouse_input() -> Option<Input> {
    let grid = indoorsim_core::load(Path::new(env!("CARGO_MANIFEST_DIR")).join(WAREHOUSE)).ok()?;
    let (width, height) = (grid.width(), grid.height());
    let cells = (0..height).flat_map(|r| (0..width).map(move |c| (c, r))).map(|(c, r)| u8::from(grid.is_blocked(c, r)));
    let poses = poses(&FloorPlan { width, height, cells: cells.collect() });
    Some(Input { name: "warehouse", grid, poses })
}

/// Mean work per sweep over the input's poses.
fn report_work(input: &Input, label: &str, sweep: impl Fn(Pose, &mut Scan)) {
    let mut scan = Scan::new();
    let (mut cells, mut lookups, mut hits) = (0u64, 0u64, 0usize);
    for &pose in &input.poses {
        sweep(pose, &mut scan);
        cells += scan.stats().cells_visited;
        lookups += scan.stats().field_lookups;
        hits += scan.readings().iter().flatten().count();
    }
    let n = input.poses.len() as f64;
    // Thread CPU time per sweep (immune to other processes taking the cores):
    // median over 15 rounds. The schedstat clock advances in scheduler ticks
    // (a few ms), so each round repeats the poses for at least 40 ms.
    let start = Instant::now();
    for &pose in &input.poses {
        sweep(black_box(pose), &mut scan);
    }
    let passes = (0.04 / start.elapsed().as_secs_f64()).ceil().max(1.0) as usize;
    let mut rounds: Vec<f64> = (0..15)
        .filter_map(|_| {
            let start = thread_cpu_ns()?;
            for _ in 0..passes {
                for &pose in &input.poses {
                    sweep(black_box(pose), &mut scan);
                }
            }
            Some((thread_cpu_ns()? - start) as f64 / (n * passes as f64) / 1000.0)
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    let cpu = rounds.get(rounds.len() / 2).map_or("n/a".to_string(), |us| format!("{us:.1} µs"));
    eprintln!(
        "{}/{label}: {:.0} cells visited, {:.0} field look-ups, {:.1} hits per sweep; median thread CPU time {cpu} per sweep",
        input.name,
        cells as f64 / n,
        lookups as f64 / n,
        hits as f64 / n
    );
}

/// CPU time consumed by this thread, ns (Linux `schedstat`; `None` elsewhere).
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn bench_input(c: &mut Criterion, input: &Input) {
    let beams = BeamSensor::new(&input.grid, RANGE).expect("range");
    let bins = BinSensor::new(&input.grid, RANGE).expect("range");
    report_work(input, "beams", |p, s| beams.sweep(p, &[], s));
    if jump_path() != SimdPath::Portable {
        report_work(input, "beams_portable", |p, s| beams.sweep_with(SimdPath::Portable, p, &[], s));
    }
    report_work(input, "beams_plain", |p, s| beams.sweep_exact(p, &[], s));
    report_work(input, "bins", |p, s| bins.sweep(p, &[], s));

    let mut group = c.benchmark_group(format!("sensor/{}", input.name));
    let mut scan = Scan::new();
    let mut i = 0;
    group.bench_function("beams", |b| {
        b.iter(|| {
            i = (i + 1) % input.poses.len();
            beams.sweep(black_box(input.poses[i]), &[], &mut scan);
        })
    });
    group.bench_function("beams_plain", |b| {
        b.iter(|| {
            i = (i + 1) % input.poses.len();
            beams.sweep_exact(black_box(input.poses[i]), &[], &mut scan);
        })
    });
    group.bench_function("bins", |b| {
        b.iter(|| {
            i = (i + 1) % input.poses.len();
            bins.sweep(black_box(input.poses[i]), &[], &mut scan);
        })
    });
    group.finish();
}

fn sensor_benches(c: &mut Criterion) {
    eprintln!("beams jumps run on {:?}", jump_path());
    bench_input(c, &floor_plan_input());
    match warehouse_input() {
        Some(input) => bench_input(c, &input),
        None => eprintln!("skipping the warehouse bench: {WAREHOUSE} not readable"),
    }
}

criterion_group!(benches, sensor_benches);
criterion_main!(benches);
