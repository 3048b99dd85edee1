//! Social force benchmark: one 0.05 s step of 25 people walking between
//! random points of a 20 m × 15 m hall (0.05 m cells, walls around it),
//! spread out after 10 s of walking, with the robot among them.
//!
//! Run with `cargo bench --bench people` (target: ≤ 5 µs per step).

use criterion::{Criterion, criterion_group, criterion_main};
use indoorsim_core::people::{Body, Crowd, DesiredSpeed, People, PersonSpec, WalkMode};
use indoorsim_core::{OccupancyGrid, Point, Real, Vector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

const M: Real = 0.05;

/// A walled 20 m × 15 m hall.
fn hall() -> OccupancyGrid {
    let (w, h) = ((20.0 / M) as usize, (15.0 / M) as usize);
    let mut grid = OccupancyGrid::new_free(w, h);
    for r in 0..h {
        for c in 0..w {
            if r < 2 || c < 2 || r >= h - 2 || c >= w - 2 {
                grid.cells_mut()[r * w + c] = 1;
            }
        }
    }
    grid
}

fn bench_step(c: &mut Criterion) {
    let grid = hall();
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    let point = |rng: &mut ChaCha8Rng| Point::new(rng.random_range(20.0..380.0), rng.random_range(20.0..280.0));
    let persons: Vec<PersonSpec> = (0..25)
        .map(|_| PersonSpec {
            radius: 0.25 / M,
            waypoints: vec![point(&mut rng), point(&mut rng), point(&mut rng)],
            mode: WalkMode::Loop,
            speed: DesiredSpeed::Random,
            ignores_robot: false,
        })
        .collect();
    let people = People::new(&grid, persons, Some(M), 0).expect("valid people");
    let robot = Some(Body { position: Point::new(200.0, 150.0), velocity: Vector::new(20.0, 0.0), radius: 5.0 });
    let mut crowd = Crowd::new(&people, robot, &mut rng);
    for _ in 0..200 {
        crowd.step(robot);
    }
    // The people walk loops, so stepping on keeps the scene alike.
    c.bench_function("social_force_step_25_people", |b| b.iter(|| crowd.step(black_box(robot))));
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
