//! `indoorsim render`: a PNG of the final state of one mission, or a GIF
//! with one frame per motion command (or every K).

use std::io::Write;

use indoorsim_sim::{PictureFormat, RenderError, SimError, render_mission_picture};

use super::shared::one_mission;
use crate::args::RenderArgs;
use crate::output::{bad_input, write_bytes_atomically};

pub(crate) fn run(args: RenderArgs) -> anyhow::Result<()> {
    let extension = args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let format = match extension.as_deref() {
        Some("png") if args.every.is_some() => {
            return Err(bad_input(format!("--every: only for GIF output, not {}", args.output.display())));
        }
        Some("png") => PictureFormat::Png,
        Some("gif") => PictureFormat::Gif { every: args.every.map_or(1, |k| usize::try_from(k).unwrap_or(usize::MAX)) },
        _ => return Err(bad_input(format!("-o {}: the output must be a .png or .gif file", args.output.display()))),
    };
    let (mut prepared, choice) = one_mission(&args.mission, "render")?;
    let drawn = render_mission_picture(&mut prepared, &choice, args.mission.seed, format, args.scale).map_err(
        |err| match err {
            SimError::Render(scale @ (RenderError::BadScale(_) | RenderError::BadSize { .. })) => {
                bad_input(format!("--scale: {scale}"))
            }
            other => other.into(),
        },
    )?;
    let (bytes, size, record) = (drawn.bytes, drawn.description, drawn.record);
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
