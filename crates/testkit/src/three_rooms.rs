//! The floor plan the planner examples (`examples/rrt*.rs`) share, and how
//! they print a plan.

use indoorsim_core::{Occupancy, OccupancyGrid, Point};
use indoorsim_planners::collision::BruteForceChecker;
use indoorsim_planners::{Bounds, MotionLimits, PlanRequest, Planner};
use rand::SeedableRng;

/// Three rooms; `S` and `G` mark the start and the goal (free cells).
const MAP: &str = "
    ##############################
    #S.......#...........#.......#
    #........#...........#.......#
    #........#....###....#.......#
    #........#....###....#.......#
    #..................#.#.......#
    #........#.........#.........#
    #........#.........#.#.......#
    #####.####.........#.#...G...#
    #........#.........#.#.......#
    #........#...........#.......#
    ##############################
";

/// Plans from `S` to `G` with `planner` (robot radius 0.3 cells, λ = 5
/// cells, seed 1) and prints the route and the statistics.
pub fn plan_and_print(planner: &mut dyn Planner) -> Result<(), Box<dyn std::error::Error>> {
    let grid = OccupancyGrid::from_ascii(&MAP.replace(['S', 'G'], "."))?;
    let checker = BruteForceChecker::new(grid.clone(), 0.3);
    let (start, goal) = (Point::new(1.5, 1.5), Point::new(25.5, 8.5));
    let mut req = PlanRequest::new(&checker, start, goal, Bounds::of_map(grid.width(), grid.height()));
    req.range = 5.0;
    req.goal_tolerance = 5.0;
    req.motion = MotionLimits { speed: 5.0, angular_speed: 2.0 };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let plan = planner.plan(&req, &mut rng)?;
    println!("{}: {} control points, length {:.2} cells", planner.name(), plan.route.len(), plan.length());
    for (i, p) in plan.route.iter().enumerate() {
        println!("  {i:2}: ({:6.2}, {:6.2})", p.x, p.y);
    }
    let s = plan.stats;
    println!(
        "iterations {}, tree size {}, collision checks {}, {:.3} ms",
        s.iterations,
        s.tree_size,
        s.collision_checks,
        s.time_s * 1e3
    );
    Ok(())
}
