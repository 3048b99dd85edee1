//! Pictures of one mission (`indoorsim render`): a PNG of the final state
//! or a GIF with one frame per motion command.
//!
//! [`RenderObserver`] attaches to a mission through the observer hooks and
//! only records (poses, routes, trees, and for animations the local map and
//! beams of every scan), so observing never changes the mission.
//! [`render_mission`] draws one [`MissionScene`] into an RGB image, `scale`
//! pixels per cell; [`render_picture`] adds the footer (caption line and
//! legend, see [`caption`]); [`animation::render_gif`] draws the frames and
//! encodes them. Pixel `(px, py)` covers the world square
//! `[px / scale, (px + 1) / scale] × [py / scale, (py + 1) / scale]` in
//! continuous cells (origin top-left, x = column, y = row down), so the
//! picture has the orientation of the map image; the footer lies below it.
//!
//! Layers, bottom to top: global map (light grey obstacles on white), the
//! inflated margin of the local map (faint rose), the local map (black), the
//! last planner tree (thin, light green), moving-obstacle paths (thin violet)
//! and their footprints at the scene's time (violet), the sensor beams of the
//! latest scan (animations only, faint), every planned route (blue, older
//! ones fainter), the control points of every route (cyan dots), the driven
//! trajectory (solid green), the robot footprint and heading (orange), start
//! (red) and goal (yellow).

pub mod animation;
pub mod caption;
mod gif;
mod knowledge;
mod layers;
mod mask;
mod mission_picture;
mod people;
mod recorder;

use image::{Rgb, RgbImage};
use indoorsim_core::{LocalMap, MovingObstacle, Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::TreeSnapshot;

pub use caption::Caption;
pub use knowledge::{KNOWN_FREE_COLOUR, KNOWN_OCCUPIED_COLOUR, KNOWN_UNKNOWN_ALPHA, KNOWN_UNKNOWN_COLOUR, STOP_COLOUR};
pub use mission_picture::{MissionPicture, PictureFormat, render_mission_picture};
pub use recorder::{Beams, RenderObserver};

use crate::trace::{TimedPose, TracedRoute, TracedStop};

/// Largest picture [`render_mission`] draws, pixels (width × height).
pub const MAX_RENDER_PIXELS: u64 = 64 * 1024 * 1024;

/// Background (free cells of the global map).
pub const FREE_COLOUR: Rgb<u8> = Rgb([255, 255, 255]);
/// Occupied cells of the global map.
pub const GLOBAL_COLOUR: Rgb<u8> = Rgb([205, 205, 205]);
/// Unknown cells of the global map.
pub const UNKNOWN_COLOUR: Rgb<u8> = Rgb([225, 225, 232]);
/// The inflated margin of the local map (blended faintly over the map).
pub const INFLATED_COLOUR: Rgb<u8> = Rgb([230, 120, 120]);
/// Occupied cells of the local map (what the robot has seen).
pub const LOCAL_COLOUR: Rgb<u8> = Rgb([0, 0, 0]);
/// Edges of the last planner tree (blended lightly).
pub const TREE_COLOUR: Rgb<u8> = Rgb([120, 190, 120]);
/// Sensor beams of the latest scan (animations; blended faintly).
pub const BEAM_COLOUR: Rgb<u8> = Rgb([255, 170, 60]);
/// Planned routes (the newest opaque, older ones fainter).
pub const ROUTE_COLOUR: Rgb<u8> = Rgb([40, 90, 230]);
/// Control points of the routes.
pub const CONTROL_POINT_COLOUR: Rgb<u8> = Rgb([0, 220, 230]);
/// The driven trajectory.
pub const TRAJECTORY_COLOUR: Rgb<u8> = Rgb([0, 150, 40]);
/// The robot footprint and heading.
pub const ROBOT_COLOUR: Rgb<u8> = Rgb([255, 130, 0]);
/// Moving obstacles and their paths.
pub const MOVER_COLOUR: Rgb<u8> = Rgb([150, 60, 200]);
/// People (SPEC §13) and their trails.
pub const PERSON_COLOUR: Rgb<u8> = Rgb([215, 40, 120]);
/// The start position.
pub const START_COLOUR: Rgb<u8> = Rgb([255, 0, 0]);
/// The goal position.
pub const GOAL_COLOUR: Rgb<u8> = Rgb([255, 255, 0]);
/// Caption and legend text.
pub const TEXT_COLOUR: Rgb<u8> = Rgb([30, 30, 30]);

/// Why a mission picture cannot be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The scale is not a positive finite number.
    #[error("render scale {0}: must be a positive finite number of pixels per cell")]
    BadScale(Real),
    /// The picture would be empty or larger than [`MAX_RENDER_PIXELS`].
    #[error("render size {width}x{height} pixels: must be between 1x1 and {max} pixels in all")]
    BadSize {
        /// Picture width, pixels.
        width: u64,
        /// Picture height, pixels.
        height: u64,
        /// The pixel limit.
        max: u64,
    },
    /// `--every` is zero.
    #[error("frame step {0}: must be at least 1 motion command per frame")]
    BadFrameStep(usize),
    /// Text could not be laid out or drawn (the bundled font failed).
    #[error("cannot draw text: {0}")]
    Text(String),
    /// The GIF encoder failed (e.g. a side longer than 65535 pixels).
    #[error("cannot encode the GIF: {0}")]
    Gif(String),
    /// The PNG encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Png(String),
}

/// Everything one mission picture shows, at one moment of the mission.
/// Positions in continuous cells.
#[derive(Debug, Clone, Copy)]
pub struct MissionScene<'a> {
    /// The ground-truth global map.
    pub global: &'a OccupancyGrid,
    /// The robot's local map at that moment (same size as `global`).
    pub local_map: &'a LocalMap,
    /// Robot poses at the motion-command boundaries so far (the last one is
    /// where the robot is drawn).
    pub poses: &'a [TimedPose],
    /// Routes planned so far, oldest first.
    pub routes: &'a [TracedRoute],
    /// The tree of the latest plan, when the planner recorded one.
    pub tree: Option<&'a TreeSnapshot>,
    /// The beams of the latest scan (drawn in animations).
    pub beams: Option<&'a Beams>,
    /// The moving obstacles of the world (drawn at [`MissionScene::time_s`]).
    pub movers: &'a [MovingObstacle],
    /// The people the trace recorded at each scan (drawn as of
    /// [`MissionScene::time_s`] with a short trail; empty without people).
    pub people: &'a [crate::trace::TracedPeople],
    /// Start position, cells.
    pub start: Point,
    /// Goal position, cells.
    pub goal: Point,
    /// Robot footprint radius, cells.
    pub robot_radius: Real,
    /// Simulated time of the scene, seconds.
    pub time_s: Real,
    /// Where sensing while moving stopped the robot so far (empty without
    /// `rate_hz`).
    pub stops: &'a [TracedStop],
}

/// Picture size in pixels for a `width × height` cell map at `scale`
/// pixels per cell: each side is `round(cells × scale)`.
///
/// ```
/// use indoorsim_sim::render::picture_size;
/// assert_eq!(picture_size(40, 30, 2.0), Ok((80, 60)));
/// assert!(picture_size(40, 30, 0.0).is_err());
/// ```
pub fn picture_size(width: usize, height: usize, scale: Real) -> Result<(u32, u32), RenderError> {
    if !scale.is_finite() || scale <= 0.0 {
        return Err(RenderError::BadScale(scale));
    }
    let w = (width as Real * scale).round();
    let h = (height as Real * scale).round();
    let bad = || RenderError::BadSize { width: w as u64, height: h as u64, max: MAX_RENDER_PIXELS };
    if w < 1.0 || h < 1.0 || w * h > MAX_RENDER_PIXELS as Real {
        return Err(bad());
    }
    Ok((w as u32, h as u32))
}

/// Draws the map area of `scene` at `scale` pixels per cell (see the module
/// doc for the layers and colours). The picture is `round(width × scale) ×
/// round(height × scale)` pixels.
///
/// Errors: a scale that is not positive and finite, or a picture that would
/// be empty or exceed [`MAX_RENDER_PIXELS`].
pub fn render_mission(scene: &MissionScene<'_>, scale: Real) -> Result<RgbImage, RenderError> {
    let (width, height) = picture_size(Occupancy::width(scene.global), Occupancy::height(scene.global), scale)?;
    let mut image = RgbImage::from_pixel(width, height, FREE_COLOUR);
    layers::draw_scene(&mut image, scene, scale);
    Ok(image)
}

/// [`render_mission`] with the footer below the map: `caption` on the first
/// line(s), then a legend of the layers the scene shows. The map keeps its
/// size and lies at the top; [`caption::footer_height`] gives the footer's.
///
/// ```
/// use indoorsim_core::{LocalMap, OccupancyGrid, Point};
/// use indoorsim_sim::render::{MissionScene, render_picture, caption::footer_height};
/// let global = OccupancyGrid::from_ascii("....\n.##.\n....\n").unwrap();
/// let local = LocalMap::new(4, 3, 0.5).unwrap();
/// let scene = MissionScene {
///     global: &global, local_map: &local, poses: &[], routes: &[], tree: None, beams: None,
///     movers: &[], people: &[], start: Point::new(0.5, 0.5), goal: Point::new(3.5, 2.5), robot_radius: 0.5, time_s: 0.0,
///     stops: &[],
/// };
/// let image = render_picture(&scene, 100.0, "a caption").unwrap();
/// assert_eq!(image.dimensions(), (400, 300 + footer_height(400, "a caption", &scene).unwrap()));
/// ```
pub fn render_picture(scene: &MissionScene<'_>, scale: Real, caption: &str) -> Result<RgbImage, RenderError> {
    let map = render_mission(scene, scale)?;
    caption::with_footer(&map, caption, &caption::legend_for(scene))
}

#[cfg(test)]
mod tests;
