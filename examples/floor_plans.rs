//! Writes seeded multi-room floor plans (the test kit's `offices` layout,
//! 640 × 480 cells) as PGM images with a far pair for each: the maps
//! `benches/compare_ompl_plans.sh` compares planners on, none of them a
//! shipped scenario.
//!
//! `cargo run --release --example floor_plans -- OUT_DIR [COUNT] [FIRST_SEED]`
//! writes `OUT_DIR/plan-<seed>.pgm` (white free, black occupied, 1 px = 1
//! cell) and `OUT_DIR/plan-<seed>.pair` (`x0,y0 x1,y1`, cells, x = column,
//! y = row down) for COUNT (default 10) seeds from FIRST_SEED (default 1000,
//! away from the seeds the tests and benches use).
//!
//! The far pair: of 4,000 seeded free points, the one nearest the top-left
//! corner (smallest x + y) and the one nearest the bottom-right (largest
//! x + y), moved to its cell's centre, so start and goal lie several rooms
//! apart.

use std::io::Write;
use std::path::PathBuf;

use indoorsim_testkit::FloorPlan;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().unwrap_or_else(|| "target/floor-plans".into()));
    let count: u64 = args.next().map_or(Ok(10), |a| a.parse())?;
    let first: u64 = args.next().map_or(Ok(1000), |a| a.parse())?;
    std::fs::create_dir_all(&out)?;
    for seed in first..first + count {
        let plan = FloorPlan::offices(640, 480, seed);
        let mut pgm = format!("P5\n{} {}\n255\n", plan.width, plan.height).into_bytes();
        pgm.extend(plan.cells.iter().map(|&c| if c == 0 { 255 } else { 0 }));
        std::fs::write(out.join(format!("plan-{seed}.pgm")), pgm)?;
        let points = plan.free_poses(4000, seed);
        let diagonal = |p: &&(f64, f64, f64)| p.0 + p.1;
        let start = points.iter().min_by(|a, b| diagonal(a).total_cmp(&diagonal(b))).expect("free points");
        let goal = points.iter().max_by(|a, b| diagonal(a).total_cmp(&diagonal(b))).expect("free points");
        let mut pair = std::fs::File::create(out.join(format!("plan-{seed}.pair")))?;
        let centre = |v: f64| v.floor() + 0.5;
        writeln!(pair, "{},{} {},{}", centre(start.0), centre(start.1), centre(goal.0), centre(goal.1))?;
    }
    println!("wrote {count} plans to {}", out.display());
    Ok(())
}
