//! `indoorsim map info|convert`.

use std::io::Write;
use std::path::Path;

use indoorsim_sim::{CellState, Line, MapInfo, Occupancy, OccupancyGrid, load_map};

use crate::args::{ImageFormat, MapCommand};
use crate::output::{bad_input, write_bytes_atomically};

pub(crate) fn run(command: MapCommand) -> anyhow::Result<()> {
    match command {
        MapCommand::Info { file, json } => info(&file, json),
        MapCommand::Convert { input, output, format } => convert(&input, &output, format),
    }
}

fn info(file: &Path, json: bool) -> anyhow::Result<()> {
    let grid = load_map(file)?;
    let info = MapInfo::of(file.display().to_string(), &grid);
    let (free, occupied, unknown) = (info.free, info.occupied, info.unknown);
    let georef = grid.georef();
    let mut stdout = std::io::stdout().lock();
    if json {
        writeln!(stdout, "{}", Line::Map(&info).to_json())?;
    } else {
        let total = (grid.width() * grid.height()).max(1) as f64;
        let pct = |n: usize| 100.0 * n as f64 / total;
        writeln!(stdout, "file      {}", file.display())?;
        writeln!(stdout, "size      {} x {} cells (width x height)", grid.width(), grid.height())?;
        match georef {
            Some(g) => {
                writeln!(
                    stdout,
                    "metres    {:.2} x {:.2} m",
                    grid.width() as f64 * g.resolution,
                    grid.height() as f64 * g.resolution
                )?;
                writeln!(stdout, "resolution {} m/cell", g.resolution)?;
                writeln!(stdout, "origin    ({}, {}, {}) (m, m, rad)", g.origin_x, g.origin_y, g.origin_yaw)?;
            }
            None => writeln!(stdout, "resolution unknown (no georeference)")?,
        }
        writeln!(stdout, "free      {free} ({:.1} %)", pct(free))?;
        writeln!(stdout, "occupied  {occupied} ({:.1} %)", pct(occupied))?;
        writeln!(stdout, "unknown   {unknown} ({:.1} %)", pct(unknown))?;
    }
    stdout.flush()?;
    Ok(())
}

/// The format `--format` names, else the one `output`'s extension names.
fn output_format(output: &Path, format: Option<ImageFormat>) -> anyhow::Result<ImageFormat> {
    if let Some(format) = format {
        return Ok(format);
    }
    match output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("png") => Ok(ImageFormat::Png),
        Some("pgm") => Ok(ImageFormat::Pgm),
        _ => Err(bad_input(format!(
            "{}: cannot tell the format from the extension; pass --format png|pgm",
            output.display()
        ))),
    }
}

/// 0/255 ground truth: white = free, black = occupied or unknown.
pub(crate) fn encode(grid: &OccupancyGrid, format: ImageFormat) -> anyhow::Result<Vec<u8>> {
    let pixels: Vec<u8> =
        grid.cells().iter().map(|&v| if CellState::from_u8(v) == CellState::Free { 255 } else { 0 }).collect();
    let (w, h) = (u32::try_from(grid.width())?, u32::try_from(grid.height())?);
    let image = image::GrayImage::from_raw(w, h, pixels)
        .ok_or_else(|| anyhow::anyhow!("map of {w}x{h} cells does not fit an image buffer"))?;
    let mut bytes = Vec::new();
    match format {
        ImageFormat::Png => image.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)?,
        ImageFormat::Pgm => {
            use image::ImageEncoder;
            use image::codecs::pnm::{PnmEncoder, PnmSubtype, SampleEncoding};
            PnmEncoder::new(&mut bytes).with_subtype(PnmSubtype::Graymap(SampleEncoding::Binary)).write_image(
                image.as_raw(),
                w,
                h,
                image::ExtendedColorType::L8,
            )?
        }
    }
    Ok(bytes)
}

fn convert(input: &Path, output: &Path, format: Option<ImageFormat>) -> anyhow::Result<()> {
    let format = output_format(output, format)?;
    let grid = load_map(input)?;
    let bytes = encode(&grid, format)?;
    write_bytes_atomically(output, &bytes)?;
    let (free, occupied, unknown) = grid.counts();
    eprintln!(
        "wrote {} ({} x {} cells, {free} free, {} blocked incl. {unknown} unknown)",
        output.display(),
        grid.width(),
        grid.height(),
        occupied + unknown
    );
    Ok(())
}
