//! Local-map update after one 360-hit scan (hits; and a log-odds update
//! of one 360-beam scan at range 150), and the exact collision judge on
//! 50-cell segments.
//!
//! Run with `cargo bench --bench local_map`.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use indoorsim_core::{
    CollisionJudge, LocalMap, LocalMapModel, MotionSegment, MoverShape, MovingObstacle, Occupancy, OccupancyGrid,
    PathMode, Point, Pose, RangeSensor, Scan, SensorModel, UnknownCells, Vector, World,
};
use indoorsim_testkit::FloorPlan;

const SIZE: usize = 400;

/// 360 hit cells on a ring of radius 40 around the map centre, like one scan
/// of a room seen from its middle.
fn scan_hits() -> Vec<(usize, usize)> {
    (0..360)
        .map(|i| {
            let angle = TAU * i as f64 / 360.0;
            let x = 200.0 + 40.0 * angle.cos();
            let y = 200.0 + 40.0 * angle.sin();
            (x as usize, y as usize)
        })
        .collect()
}

fn local_map(c: &mut Criterion) {
    let hits = scan_hits();
    let mut group = c.benchmark_group("local_map");
    for radius in [0.0, 2.0, 5.0] {
        let empty = LocalMap::new(SIZE, SIZE, radius).unwrap();
        group.bench_function(format!("insert_360_new_hits_r{radius}"), |b| {
            b.iter_batched_ref(
                || empty.clone(),
                |map| black_box(map.insert_hits(hits.iter().copied())),
                BatchSize::LargeInput,
            )
        });
        let mut known = empty.clone();
        known.insert_hits(hits.iter().copied());
        group.bench_function(format!("insert_360_known_hits_r{radius}"), |b| {
            b.iter(|| black_box(known.insert_hits(hits.iter().copied())))
        });
    }
    group.finish();
}

/// One log-odds update (SPEC §13) from a 360-beam scan at range 150 on
/// scenario A's map, from the start and from the corridor (long beams),
/// onto a map that has seen that scan before (the steady state of a
/// mission) and onto a fresh one.
fn log_odds(c: &mut Criterion) {
    let grid = indoorsim_core::load(concat!(env!("CARGO_MANIFEST_DIR"), "/maps/scenario_a.png")).unwrap();
    let sensor = RangeSensor::new(&grid, 150.0, SensorModel::Beams).unwrap();
    let model = LocalMapModel::LogOdds { unknown: UnknownCells::Blocked };
    let empty = LocalMap::with_model(grid.width(), grid.height(), 3.0, model).unwrap();
    let mut group = c.benchmark_group("local_map");
    for (name, pose) in [("start", Pose::new(60.5, 200.5, 0.0)), ("corridor", Pose::new(300.5, 297.5, 0.0))] {
        let mut scan = Scan::new();
        sensor.sweep(pose, &[], &mut scan);
        let mut seen = empty.clone();
        seen.update(&scan);
        group.bench_function(format!("log_odds_360_beams_range_150_{name}"), |b| {
            b.iter(|| black_box(seen.update(black_box(&scan))))
        });
        group.bench_function(format!("log_odds_360_beams_range_150_{name}_fresh_map"), |b| {
            b.iter_batched_ref(|| empty.clone(), |map| black_box(map.update(&scan)), BatchSize::LargeInput)
        });
    }
    group.finish();
}

/// A 200×200 world with a 10 % scatter of blocked cells (a fixed pattern)
/// and four people walking across it.
fn world() -> World {
    let grid = OccupancyGrid::from_cells(200, 200, FloorPlan::scatter(200, 200, 10, 1).cells).unwrap();
    let movers = (0..4)
        .map(|i| {
            let y = 40.0 + 30.0 * i as f64;
            MovingObstacle::new(
                i,
                MoverShape::Disc { radius: 1.0 },
                vec![Point::new(10.0, y), Point::new(190.0, y + 5.0)],
                1.5,
                PathMode::PingPong,
            )
            .unwrap()
        })
        .collect();
    World::new(grid, movers)
}

/// 64 straight segments of 50 cells in all directions from the map centre.
fn segments() -> Vec<MotionSegment> {
    (0..64)
        .map(|i| {
            let angle = TAU * i as f64 / 64.0;
            let start = Point::new(100.0, 100.0);
            let end = start + Vector::new(angle.cos(), angle.sin()) * 50.0;
            MotionSegment::Straight { start, end, heading: angle, start_s: 0.0, duration_s: 50.0 / 3.0 }
        })
        .collect()
}

fn collision_judge(c: &mut Criterion) {
    let with_movers = world();
    let static_only = World::from_grid(with_movers.grid().clone());
    let segments = segments();
    let mut group = c.benchmark_group("collision_judge");
    for radius in [0.0, 2.0] {
        let judge = CollisionJudge::new(radius).unwrap();
        for (name, w) in [("static", &static_only), ("movers", &with_movers)] {
            group.bench_function(format!("segment_50_cells_{name}_r{radius}"), |b| {
                b.iter(|| {
                    for s in &segments {
                        black_box(judge.first_collision(w, s));
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, local_map, log_odds, collision_judge);
criterion_main!(benches);
