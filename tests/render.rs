//! `indoorsim render` end to end: the written PNG or GIF decodes, its map
//! area has the map size times the scale with the caption and legend below,
//! it marks start and goal in their colours, and its trajectory pixels lie
//! on free cells of the global map; a GIF has one frame per motion command
//! (or every K) and lasts 5–15 s.

use std::path::Path;
use std::process::Output;

use image::{AnimationDecoder, RgbImage};
use indoorsim_core::Occupancy;
use indoorsim_sim::render::{GOAL_COLOUR, START_COLOUR, TRAJECTORY_COLOUR, TREE_COLOUR};
use indoorsim_sim::{MissionEvent, MissionObserver, PlannerChoice, PreparedScenario};

use crate::util::{assert_bad_input_writes_nothing, run, scratch};

/// Runs `indoorsim render` with `args`.
fn render(args: &[&str]) -> Output {
    run(&[&["render"][..], args].concat())
}

#[test]
fn render_writes_the_final_state_of_a_mission() {
    let dir = scratch("render/final_state");
    let out = dir.join("b.png");
    let result = render(
        &["--scenario", "B", "--planner", "rrt-star", "--seed", "3", "--scale", "2", "-o"]
            .iter()
            .copied()
            .chain([out.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
    let image = image::open(&out).expect("a decodable PNG").to_rgb8();
    let prepared = PreparedScenario::load("B").unwrap();
    assert_map_picture(&image, &prepared, 2.0);
    // The last tree is drawn: light green pixels, blended over white.
    let tree = image.pixels().filter(|p| p.0[1] > p.0[0] && p.0[1] > p.0[2] && p.0[0] >= TREE_COLOUR.0[0]).count();
    assert!(tree > 200, "tree pixels: {tree}");
    assert!(!dir.read_dir().unwrap().any(|e| e.unwrap().file_name().to_string_lossy().contains(".tmp-")));
}

/// The map area of `image` (the top `height × scale` rows) has the map's
/// size times `scale` with a footer below it, start and goal in their
/// colours, and trajectory pixels only on free cells.
#[track_caller]
fn assert_map_picture(image: &RgbImage, prepared: &PreparedScenario, scale: f64) {
    let grid = prepared.world().grid();
    let (map_w, map_h) = ((grid.width() as f64 * scale) as u32, (grid.height() as f64 * scale) as u32);
    assert_eq!(image.width(), map_w);
    assert!(image.height() > map_h + 20, "a footer below the map: {} rows", image.height());
    assert!(image.height() < map_h + 120, "a small footer: {} rows", image.height());
    let scenario = prepared.scenario();
    let at = |x: f64, y: f64| *image.get_pixel((x * scale) as u32, (y * scale) as u32);
    assert_eq!(at(scenario.start.x, scenario.start.y), START_COLOUR);
    assert_eq!(at(scenario.goal.x, scenario.goal.y), GOAL_COLOUR);
    let mut trajectory = 0usize;
    for (px, py, pixel) in image.enumerate_pixels().filter(|(_, py, _)| *py < map_h) {
        if *pixel == TRAJECTORY_COLOUR {
            trajectory += 1;
            let (col, row) = (((px as f64 + 0.5) / scale) as usize, ((py as f64 + 0.5) / scale) as usize);
            assert!(!grid.is_blocked(col, row), "trajectory pixel ({px}, {py}) on blocked cell ({col}, {row})");
        }
    }
    assert!(trajectory > 50, "the trajectory is drawn ({trajectory} pixels)");
}

/// Counts the motion commands of a mission.
#[derive(Default)]
struct MotionCounter(usize);

impl MissionObserver for MotionCounter {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        if matches!(event, MissionEvent::Moved { .. }) {
            self.0 += 1;
        }
    }
}

fn gif_frames(path: &Path) -> Vec<image::Frame> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    image::codecs::gif::GifDecoder::new(file).expect("a GIF").into_frames().collect_frames().expect("decodable frames")
}

#[test]
fn render_gif_has_a_frame_per_motion_command_or_every_k() {
    let dir = scratch("render/gif");
    let prepared = PreparedScenario::load("B").unwrap();
    let mut counter = MotionCounter::default();
    let record = prepared.run(&PlannerChoice::named("rrt-connect"), 0, 3, &mut counter).unwrap();
    let commands = counter.0;
    assert!(commands > 4, "{commands} motion commands");
    for every in [1usize, 3] {
        let out = dir.join(format!("b_every{every}.gif"));
        let flag = format!("--every={every}");
        let result =
            render(&["--scenario", "B", "--planner", "rrt-connect", "--seed", "3", &flag, "-o", out.to_str().unwrap()]);
        assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
        let said = String::from_utf8_lossy(&result.stdout).to_string();
        let same = format!("mission {} after {:.1} cells", record.status.as_str(), record.distance);
        assert!(said.contains(&same), "the animated mission is the plain one: {said:?} lacks {same:?}");
        let frames = gif_frames(&out);
        assert_eq!(frames.len(), commands.div_ceil(every), "every {every} of {commands} commands");
        let total_ms: u32 = frames.iter().map(|f| f.delay().numer_denom_ms()).map(|(n, d)| n / d).sum();
        assert!((5000..=15000).contains(&total_ms), "the animation lasts {total_ms} ms");
        let size = frames[0].buffer().dimensions();
        assert!(frames.iter().all(|f| f.buffer().dimensions() == size), "every frame has one size");
        let last = image::DynamicImage::ImageRgba8(frames.last().unwrap().buffer().clone()).to_rgb8();
        assert_map_picture(&last, &prepared, 1.0);
        let bytes = std::fs::metadata(&out).unwrap().len();
        // Frame deltas: far below a whole compressed frame (~50 kB) per frame.
        assert!(bytes < 100_000 + 20_000 * frames.len() as u64, "{bytes} bytes for {} frames", frames.len());
    }
    assert!(!dir.read_dir().unwrap().any(|e| e.unwrap().file_name().to_string_lossy().contains(".tmp-")));
}

/// Bad input to `render` (see [`assert_bad_input_writes_nothing`]).
#[track_caller]
fn assert_bad_render(args: &[&str], needle: &str, output: &Path) {
    assert_bad_input_writes_nothing(&[&["render"][..], args].concat(), needle, output);
}

#[test]
fn render_rejects_other_formats_bad_scales_and_bad_frame_steps() {
    let dir = scratch("render/bad");
    let txt = dir.join("m.txt");
    assert_bad_render(&["--scenario", "B", "-o", txt.to_str().unwrap()], "must be a .png or .gif", &txt);
    let png = dir.join("m.png");
    for scale in ["0", "-1", "NaN", "1000"] {
        let flag = format!("--scale={scale}");
        assert_bad_render(&["--scenario", "B", &flag, "-o", png.to_str().unwrap()], "--scale", &png);
    }
    assert_bad_render(&["--scenario", "nope", "-o", png.to_str().unwrap()], "nope", &png);
    assert_bad_render(&["--scenario", "B", "--every", "2", "-o", png.to_str().unwrap()], "--every", &png);
    let gif = dir.join("m.gif");
    // clap's own usage error (several lines) for a zero step.
    let result = render(&["--scenario", "B", "--every", "0", "-o", gif.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("--every"));
    assert!(!gif.exists());
    assert_bad_render(&["--scenario", "B", "--scale", "0", "-o", gif.to_str().unwrap()], "--scale", &gif);
}
