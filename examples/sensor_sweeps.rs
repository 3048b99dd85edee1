//! A fixed workload for profiling the beams sensor under callgrind: one
//! 360-beam sweep (range 300 cells) from each of the 100 seeded poses of the
//! sensor bench on the 640×480 floor plan, repeated `ROUNDS` times (first
//! argument, default 1); a second argument `portable` (or the environment
//! variable `INDOORSIM_FORCE_PORTABLE=1`) forces the portable jump kernel. Prints the cells visited and a checksum of the readings, so
//! a faster sweep can be checked against a slower one.
//!
//! `valgrind --tool=callgrind --toggle-collect='*sweep_with*' target/release/examples/sensor_sweeps`

use indoorsim_core::sensor::jump_simd::{SimdPath, jump_path};
use indoorsim_core::sensor::{BeamSensor, Scan};
use indoorsim_core::{OccupancyGrid, Pose};
use indoorsim_testkit::FloorPlan;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::args().nth(1).map_or(Ok(1), |s| s.parse())?;
    let path = if std::env::args().nth(2).as_deref() == Some("portable") { SimdPath::Portable } else { jump_path() };
    let plan = FloorPlan::offices(640, 480, 7);
    let poses: Vec<Pose> = plan.free_poses(100, 2024).into_iter().map(|(x, y, t)| Pose::new(x, y, t)).collect();
    let sensor = BeamSensor::new(&OccupancyGrid::from_cells(plan.width, plan.height, plan.cells)?, 300.0)?;
    let mut scan = Scan::new();
    let (mut cells_visited, mut checksum) = (0u64, 0u64);
    for _ in 0..rounds {
        for &pose in &poses {
            sensor.sweep_with(path, pose, &[], &mut scan);
            cells_visited += scan.stats().cells_visited;
            for hit in scan.readings().iter().flatten() {
                checksum = checksum.rotate_left(5) ^ hit.distance.to_bits();
            }
        }
    }
    let sweeps = (rounds * poses.len()) as f64;
    println!(
        "{path:?}: {sweeps} sweeps, {:.0} cells visited per sweep, checksum {checksum:016x}",
        cells_visited as f64 / sweeps
    );
    Ok(())
}
