//! The `indoorsim render` use case: run one mission with a recorder and
//! draw it as a PNG of the final state or a GIF animation, encoded in
//! memory so the caller can write the file whole or not at all.

use std::io::Cursor;

use indoorsim_core::{Occupancy, Real};

use super::animation::render_gif;
use super::{Caption, MissionScene, RenderError, RenderObserver, picture_size, render_picture};
use crate::error::SimError;
use crate::metrics::RunMetrics;
use crate::runner::{PlannerChoice, PreparedScenario};

/// The picture to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PictureFormat {
    /// A PNG of the final state.
    Png,
    /// A GIF with a frame every `every` motion commands (raised when the
    /// mission would exceed the frame cap; the last command always gets one).
    Gif {
        /// Motion commands per frame, at least 1.
        every: usize,
    },
}

/// A drawn mission: the encoded file, the mission's record and a one-line
/// description of the picture (pixels, or frames and their delay).
#[derive(Debug, Clone, PartialEq)]
pub struct MissionPicture {
    /// The encoded PNG or GIF.
    pub bytes: Vec<u8>,
    /// The mission's record (as run 0).
    pub record: RunMetrics,
    /// `W × H pixels`, or `N frames (every K of M motion commands) × D s`.
    pub description: String,
}

impl MissionPicture {
    /// The picture's pixels as `(width, height, RGB bytes row by row)`: a
    /// PNG decoded, a GIF's first frame (for arrays, e.g. Python's numpy).
    ///
    /// ```
    /// use indoorsim_sim::{PictureFormat, PlannerChoice, PreparedScenario, render_mission_picture};
    /// let mut b = PreparedScenario::load("B").unwrap();
    /// let picture = render_mission_picture(&mut b, &PlannerChoice::named("rrt"), 1, PictureFormat::Png, 0.25).unwrap();
    /// let (width, height, rgb) = picture.to_rgb().unwrap();
    /// assert_eq!(rgb.len(), width as usize * height as usize * 3);
    /// assert!(picture.description.starts_with(&format!("{width} × {height}")));
    /// ```
    pub fn to_rgb(&self) -> Result<(u32, u32, Vec<u8>), RenderError> {
        let image = image::load_from_memory(&self.bytes).map_err(|err| RenderError::Png(err.to_string()))?.to_rgb8();
        Ok((image.width(), image.height(), image.into_raw()))
    }
}

/// Runs one mission of `prepared` with `choice` and `seed` (as run 0) and
/// draws it in `format`, `scale` pixels per cell. The scale is checked
/// before the mission runs. Trees are recorded for the picture, which
/// changes no result.
pub fn render_mission_picture(
    prepared: &mut PreparedScenario,
    choice: &PlannerChoice,
    seed: u64,
    format: PictureFormat,
    scale: Real,
) -> Result<MissionPicture, SimError> {
    let grid = prepared.world().grid();
    picture_size(grid.width(), grid.height(), scale)?;
    prepared.config_mut().record_trees = true;
    let built = prepared.planner(choice)?;
    let mut observer = match format {
        PictureFormat::Png => RenderObserver::new(),
        PictureFormat::Gif { .. } => RenderObserver::animated(),
    };
    let (record, local_map) = prepared.run_planner(built, &choice.name, 0, seed, &mut observer)?;
    let scenario = prepared.scenario();
    let base = MissionScene {
        global: prepared.world().grid(),
        local_map: &local_map,
        poses: &[],
        routes: &[],
        tree: None,
        beams: None,
        movers: prepared.world().movers(),
        people: &[],
        start: scenario.start,
        goal: scenario.goal,
        robot_radius: scenario.robot.radius,
        time_s: record.mission_time_s,
        stops: &[],
    };
    let caption = Caption::from_record(&record).text();
    let (bytes, description) = match format {
        PictureFormat::Png => {
            let image = render_picture(&observer.final_scene(base), scale, &caption)?;
            let mut bytes = Vec::new();
            image
                .write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)
                .map_err(|err| RenderError::Png(err.to_string()))?;
            (bytes, format!("{} × {} pixels", image.width(), image.height()))
        }
        PictureFormat::Gif { every } => {
            let animation = render_gif(&observer, base, scale, &caption, every)?;
            let description = format!(
                "{} frames (every {} of {} motion commands) × {:.2} s",
                animation.frames,
                animation.step,
                observer.motion_commands(),
                f64::from(animation.delay_cs) / 100.0
            );
            (animation.bytes, description)
        }
    };
    Ok(MissionPicture { bytes, record, description })
}
