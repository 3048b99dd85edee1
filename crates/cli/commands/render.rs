//! `indoorsim render`: a PNG of the final state of one mission, or a GIF
//! with one frame per motion command (or every K).

use std::io::{Cursor, Write};

use indoorsim_sim::render::animation::render_gif;
use indoorsim_sim::{Caption, MissionScene, RenderObserver, render_picture};

use super::shared::one_mission;
use crate::args::RenderArgs;
use crate::output::{bad_input, write_bytes_atomically};

/// What `-o` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Picture {
    Png,
    Gif,
}

pub(crate) fn run(args: RenderArgs) -> anyhow::Result<()> {
    let extension = args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let picture = match extension.as_deref() {
        Some("png") => Picture::Png,
        Some("gif") => Picture::Gif,
        _ => return Err(bad_input(format!("-o {}: the output must be a .png or .gif file", args.output.display()))),
    };
    if picture == Picture::Png && args.every.is_some() {
        return Err(bad_input(format!("--every: only for GIF output, not {}", args.output.display())));
    }
    let (mut prepared, choice) = one_mission(&args.mission, "render")?;
    let grid = prepared.world().grid();
    // Check the scale before simulating, so a bad one fails fast.
    indoorsim_sim::render::picture_size(
        indoorsim_sim::Occupancy::width(grid),
        indoorsim_sim::Occupancy::height(grid),
        args.scale,
    )
    .map_err(|err| bad_input(format!("--scale: {err}")))?;
    // Trees are drawn; recording them changes no result (tested).
    prepared.config_mut().record_trees = true;
    let built = prepared.planner(&choice)?;
    let mut observer = if picture == Picture::Gif { RenderObserver::animated() } else { RenderObserver::new() };
    let (record, local_map) = prepared.run_planner(built, &choice.name, 0, args.mission.seed, &mut observer)?;
    let scenario = prepared.scenario();
    let base = MissionScene {
        global: prepared.world().grid(),
        local_map: &local_map,
        poses: &[],
        routes: &[],
        tree: None,
        beams: None,
        movers: prepared.world().movers(),
        start: scenario.start,
        goal: scenario.goal,
        robot_radius: scenario.robot.radius,
        time_s: record.mission_time_s,
    };
    let caption = Caption::from_record(&record).text();
    let (bytes, size) = match picture {
        Picture::Png => {
            let image = render_picture(&observer.final_scene(base), args.scale, &caption)?;
            let mut bytes = Vec::new();
            image.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)?;
            (bytes, format!("{} × {} pixels", image.width(), image.height()))
        }
        Picture::Gif => {
            let every = args.every.map_or(1, |k| usize::try_from(k).unwrap_or(usize::MAX));
            let animation = render_gif(&observer, base, args.scale, &caption, every)?;
            let size = format!(
                "{} frames (every {} of {} motion commands) × {:.2} s",
                animation.frames,
                animation.step,
                observer.motion_commands(),
                f64::from(animation.delay_cs) / 100.0
            );
            (animation.bytes, size)
        }
    };
    write_bytes_atomically(&args.output, &bytes)?;
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{}: {size}, mission {} after {:.1} cells",
        args.output.display(),
        record.status.as_str(),
        record.distance
    )?;
    stdout.flush()?;
    Ok(())
}
