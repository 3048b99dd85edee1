//! The exact arc judge (SPEC §13 turn-while-travel): one control step (20
//! cells/s for 1/20 s, ω uniform in ±π/2 rad/s, robot radius 3) judged
//! against the static ground truth of the 640×480 offices floor plan
//! (`indoorsim_testkit::FloorPlan::offices`), from random free start poses.
//! Issue 14's target: ≤ 1 µs per step.
//!
//! Run with `cargo bench --bench arc_judge`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use indoorsim_core::{CollisionJudge, MotionSegment, Occupancy, OccupancyGrid, Pose, Real, World};
use indoorsim_testkit::FloorPlan;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

const RADIUS: Real = 3.0;

/// `n` one-step arcs from random poses whose footprint is free, seeded.
fn arcs(judge: &CollisionJudge, world: &World, n: usize) -> Vec<MotionSegment> {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let grid = world.grid();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let x = rng.random_range(4.0..grid.width() as Real - 4.0);
        let y = rng.random_range(4.0..grid.height() as Real - 4.0);
        if judge.position_blocked(world, indoorsim_core::Point::new(x, y)) {
            continue;
        }
        let theta = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let omega = rng.random_range(-std::f64::consts::FRAC_PI_2..std::f64::consts::FRAC_PI_2);
        out.push(MotionSegment::Arc {
            start: Pose::new(x, y, theta),
            speed: 20.0,
            omega,
            start_s: 0.0,
            duration_s: 0.05,
        });
    }
    out
}

fn arc_judge(c: &mut Criterion) {
    let plan = FloorPlan::offices(640, 480, 7);
    let world = World::from_grid(OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).expect("a plan"));
    let judge = CollisionJudge::new(RADIUS).expect("a radius");
    let steps = arcs(&judge, &world, 1024);
    let mut group = c.benchmark_group("arc_judge");
    group.throughput(Throughput::Elements(steps.len() as u64));
    group.bench_function("one_step_r3_offices", |b| {
        b.iter(|| {
            for step in &steps {
                black_box(judge.first_collision(&world, black_box(step)));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, arc_judge);
criterion_main!(benches);
