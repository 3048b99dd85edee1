//! `indoorsim render`: a PNG of the final state of one mission.

use std::io::{Cursor, Write};

use indoorsim_sim::{MissionScene, RenderObserver, render_mission};

use super::shared::one_mission;
use crate::args::RenderArgs;
use crate::output::{bad_input, write_bytes_atomically};

pub(crate) fn run(args: RenderArgs) -> anyhow::Result<()> {
    let extension = args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("png") => {}
        Some("gif") => {
            return Err(bad_input(format!(
                "-o {}: GIF output is not supported yet; write a .png",
                args.output.display()
            )));
        }
        _ => return Err(bad_input(format!("-o {}: the output must be a .png file", args.output.display()))),
    }
    let (prepared, choice) = one_mission(&args.mission, "render")?;
    let grid = prepared.world().grid();
    // Check the scale before simulating, so a bad one fails fast.
    indoorsim_sim::render::picture_size(
        indoorsim_core::Occupancy::width(grid),
        indoorsim_core::Occupancy::height(grid),
        args.scale,
    )
    .map_err(|err| bad_input(format!("--scale: {err}")))?;
    let built = prepared.planner(&choice)?;
    let mut observer = RenderObserver::new();
    let (record, local_map) = prepared.run_planner(built, &choice.name, 0, args.mission.seed, &mut observer)?;
    let trace = observer.into_trace();
    let scenario = prepared.scenario();
    let scene = MissionScene {
        global: grid,
        local_map: &local_map,
        trace: &trace,
        movers: prepared.world().movers(),
        start: scenario.start,
        goal: scenario.goal,
        robot_radius: scenario.robot.radius,
        end_time_s: record.mission_time_s,
    };
    let image = render_mission(&scene, args.scale).map_err(|err| bad_input(format!("--scale: {err}")))?;
    let mut bytes = Vec::new();
    image.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)?;
    write_bytes_atomically(&args.output, &bytes)?;
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{}: {} × {} pixels, mission {} after {:.1} cells",
        args.output.display(),
        image.width(),
        image.height(),
        record.status.as_str(),
        record.distance
    )?;
    stdout.flush()?;
    Ok(())
}
