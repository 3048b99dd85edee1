//! The exact optimal-path yardstick (`optimality_ratio`, SPEC §12): building
//! the visibility graph and answering one far query, as a scenario load does.
//!
//! - `maze_512`: a 512 × 512 perfect maze with 1-cell corridors (the shape of
//!   MovingAI's `maze512-1-*`), robot radius 0, corner to corner.
//! - `warehouse`: the largest real map (`tests/data/real/nav2_warehouse`,
//!   1006 × 1674 cells of 3 cm), robot radius 0.2 m, across the building.
//! - `scenario_a`: the built-in scenario A's pair on its map.
//!
//! Run with `cargo bench --bench optimal`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};
use indoorsim_sim::{PreparedScenario, VisibilityGraph};
use indoorsim_testkit::FloorPlan;

/// A query: the map, the robot radius (cells), start and goal (cells).
struct Query {
    grid: OccupancyGrid,
    radius: Real,
    start: Point,
    goal: Point,
}

fn maze() -> Query {
    let plan = FloorPlan::maze(512, 512, 1, 1, 1);
    let grid = OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).expect("maze cells");
    Query { grid, radius: 0.0, start: Point::new(1.5, 1.5), goal: Point::new(509.5, 509.5) }
}

/// The warehouse with the first free cell centre from the top and from the
/// bottom that the radius leaves room for and that are connected.
fn warehouse() -> Query {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/real/nav2_warehouse/warehouse.yaml");
    let grid = indoorsim_core::load(&path).expect("warehouse loads");
    let radius = 0.2 / 0.03;
    let graph = VisibilityGraph::new(&grid, radius).expect("graph");
    let (w, h) = (grid.width(), grid.height());
    let centre = |i: usize| Point::new((i % w) as Real + 0.5, (i / w) as Real + 0.5);
    let free = |i: &usize| graph.is_point_free(centre(*i));
    let start = (0..w * h).find(free).map(centre).expect("a free cell");
    let goal = (0..w * h)
        .rev()
        .filter(free)
        .map(centre)
        .find(|&goal| graph.shortest_path(start, goal).expect("finite").is_some())
        .expect("a connected goal");
    Query { grid, radius, start, goal }
}

fn scenario_a() -> Query {
    let prepared = PreparedScenario::load_builtin("A").expect("built-in A");
    let scenario = prepared.scenario();
    Query {
        grid: prepared.world().grid().clone(),
        radius: scenario.robot.radius,
        start: scenario.start,
        goal: scenario.goal,
    }
}

fn bench_optimal(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimal");
    group.sample_size(10);
    for (name, query) in [("maze_512", maze()), ("warehouse", warehouse()), ("scenario_a", scenario_a())] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let graph = VisibilityGraph::new(black_box(&query.grid), query.radius).expect("graph");
                graph.shortest_path(query.start, query.goal).expect("finite").expect("reachable").length
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_optimal);
criterion_main!(benches);
