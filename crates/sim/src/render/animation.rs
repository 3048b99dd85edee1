//! A GIF of a mission: one frame per motion command (or every `k`-th, the
//! last command always included), each the picture of the state right after
//! that command with the beams of the latest scan drawn faintly, and the
//! simulated time in the caption. The frame delay makes the whole animation
//! last between 5 and 15 seconds (about 10).

use image::RgbImage;
use indoorsim_core::Real;

use super::caption::{legend_for, with_footer};
use super::gif::GifWriter;
use super::recorder::RenderObserver;
use super::{
    BEAM_COLOUR, CONTROL_POINT_COLOUR, FREE_COLOUR, GLOBAL_COLOUR, GOAL_COLOUR, LOCAL_COLOUR, MOVER_COLOUR,
    MissionScene, ROBOT_COLOUR, ROUTE_COLOUR, RenderError, START_COLOUR, TEXT_COLOUR, TRAJECTORY_COLOUR,
    render_mission,
};

/// Most frames an animation has; longer missions get a larger frame step.
pub const MAX_FRAMES: usize = 250;

/// Shortest and longest frame delay, hundredths of a second.
const DELAY_CS: (u16, u16) = (2, 500);

/// Intended length of an animation, hundredths of a second.
const TARGET_CS: f64 = 1000.0;

/// The frame step actually used: `every` (≥ 1), raised so that
/// `motion_commands` give at most [`MAX_FRAMES`] frames.
///
/// ```
/// use indoorsim_sim::render::animation::frame_step;
/// assert_eq!(frame_step(100, 1), Ok(1));
/// assert_eq!(frame_step(1600, 1), Ok(7));
/// assert!(frame_step(10, 0).is_err());
/// ```
pub fn frame_step(motion_commands: usize, every: usize) -> Result<usize, RenderError> {
    if every == 0 {
        return Err(RenderError::BadFrameStep(every));
    }
    Ok(every.max(motion_commands.div_ceil(MAX_FRAMES)))
}

/// The motion commands (0-based) that get a frame with step `step`: every
/// `step`-th, and the last one.
///
/// ```
/// use indoorsim_sim::render::animation::frame_indices;
/// assert_eq!(frame_indices(7, 3), vec![2, 5, 6]);
/// assert_eq!(frame_indices(6, 3), vec![2, 5]);
/// assert_eq!(frame_indices(2, 5), vec![1]);
/// ```
pub fn frame_indices(motion_commands: usize, step: usize) -> Vec<usize> {
    let step = step.max(1);
    let mut indices: Vec<usize> = (step - 1..motion_commands).step_by(step).collect();
    if motion_commands > 0 && indices.last() != Some(&(motion_commands - 1)) {
        indices.push(motion_commands - 1);
    }
    indices
}

/// Delay per frame, hundredths of a second, for `frames` frames: about 10 s
/// in all, within 2–500 cs per frame. With at most [`MAX_FRAMES`] frames
/// the animation lasts 5–15 s.
///
/// ```
/// use indoorsim_sim::render::animation::frame_delay_cs;
/// assert_eq!(frame_delay_cs(100), 10);
/// assert_eq!(frame_delay_cs(1), 500);
/// assert_eq!(frame_delay_cs(700), 2);
/// ```
pub fn frame_delay_cs(frames: usize) -> u16 {
    let ideal = (TARGET_CS / frames.max(1) as f64).round();
    ideal.clamp(f64::from(DELAY_CS.0), f64::from(DELAY_CS.1)) as u16
}

/// An encoded animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// The GIF file.
    pub bytes: Vec<u8>,
    /// Frames in it.
    pub frames: usize,
    /// Delay of every frame, hundredths of a second.
    pub delay_cs: u16,
    /// Motion commands per frame (after [`frame_step`]).
    pub step: usize,
}

/// Draws the animation of the recorded mission (`recording` must come from
/// [`RenderObserver::animated`]) over `base` (the final state's maps,
/// movers and markers), `scale` pixels per cell, with `caption` and the
/// frame's time under each frame. A mission without motion gives one frame
/// of the final state.
///
/// Frames are drawn one at a time and handed to the encoder as they are
/// drawn (the first and the last are drawn first, for the palette), so
/// memory holds three frames whatever the number of frames.
pub fn render_gif(
    recording: &RenderObserver,
    base: MissionScene<'_>,
    scale: Real,
    caption: &str,
    every: usize,
) -> Result<Animation, RenderError> {
    let step = frame_step(recording.motion_commands(), every)?;
    let indices = frame_indices(recording.motion_commands(), step);
    // One legend for all frames (beams included when any frame has them).
    let mut legend_scene = recording.final_scene(base);
    legend_scene.beams = indices.iter().find_map(|&i| recording.frame_beams(i));
    let legend = legend_for(&legend_scene);
    let mut replay = recording.replay(base);
    // Frame `k` of `frames` (the final scene when there is no motion).
    let frames = indices.len().max(1);
    let mut draw = |k: usize| -> Result<RgbImage, RenderError> {
        let scene = match indices.get(k) {
            Some(&index) => replay.scene(index).unwrap_or_else(|| recording.final_scene(base)),
            None => recording.final_scene(base),
        };
        let map = render_mission(&scene, scale)?;
        with_footer(&map, &format!("{caption} · t = {:.1} s", scene.time_s), &legend)
    };
    let first = draw(0)?;
    let last = if frames > 1 { Some(draw(frames - 1)?) } else { None };
    let mut fixed = vec![
        FREE_COLOUR,
        GLOBAL_COLOUR,
        LOCAL_COLOUR,
        TEXT_COLOUR,
        START_COLOUR,
        GOAL_COLOUR,
        TRAJECTORY_COLOUR,
        ROUTE_COLOUR,
        CONTROL_POINT_COLOUR,
        ROBOT_COLOUR,
        MOVER_COLOUR,
        BEAM_COLOUR,
    ];
    // People's colour only where there are people (other palettes stay as they were).
    if !recording.trace().people.is_empty() {
        fixed.push(super::PERSON_COLOUR);
    }
    let samples: Vec<&RgbImage> = std::iter::once(&first).chain(last.as_ref()).collect();
    let (width, height) = first.dimensions();
    let mut writer = GifWriter::new(width, height, &fixed, &samples)?;
    let delay_cs = frame_delay_cs(frames);
    writer.push(&first, delay_cs)?;
    for k in 1..frames.saturating_sub(1) {
        writer.push(&fit_height(draw(k)?, height), delay_cs)?;
    }
    if let Some(last) = last {
        writer.push(&fit_height(last, height), delay_cs)?;
    }
    Ok(Animation { bytes: writer.finish()?, frames, delay_cs, step })
}

/// `image` cropped or padded (with the background) to `height` rows, in
/// case a frame's caption wrapped differently from the first one's.
fn fit_height(image: RgbImage, height: u32) -> RgbImage {
    if image.height() == height {
        return image;
    }
    let mut fitted = RgbImage::from_pixel(image.width(), height, FREE_COLOUR);
    image::imageops::replace(&mut fitted, &image, 0, 0);
    fitted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn animations_last_five_to_fifteen_seconds() {
        for commands in [0, 1, 2, 3, 7, 40, 333, 499, 500, 749, 750, 751, 2000, 100_000] {
            let step = frame_step(commands, 1).unwrap();
            let frames = frame_indices(commands, step).len().max(1);
            assert!(frames <= MAX_FRAMES, "{commands} commands: {frames} frames");
            let total = frames * usize::from(frame_delay_cs(frames));
            assert!((500..=1500).contains(&total), "{commands} commands: {frames} frames last {total} cs");
        }
    }

    #[test]
    fn frame_indices_end_with_the_last_command_and_respect_the_step() {
        for (commands, step) in [(10, 1), (10, 3), (9, 3), (1, 4), (25, 7)] {
            let indices = frame_indices(commands, step);
            assert_eq!(indices.len(), commands.div_ceil(step), "{commands} / {step}");
            assert_eq!(indices.last(), Some(&(commands - 1)));
            assert!(indices.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] <= step));
        }
        assert!(frame_indices(0, 2).is_empty());
    }
}
