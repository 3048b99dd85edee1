//! `indoorsim render` end to end: the written PNG decodes, has the map size
//! times the scale, marks start and goal in their colours, and its
//! trajectory pixels lie on free cells of the global map.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use indoorsim_core::Occupancy;
use indoorsim_sim::PreparedScenario;
use indoorsim_sim::render::{GOAL_COLOUR, START_COLOUR, TRAJECTORY_COLOUR};

fn render(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_indoorsim")).arg("render").args(args).output().expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn render_writes_the_final_state_of_a_mission() {
    let dir = scratch("final_state");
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
    let grid = prepared.world().grid();
    let scale = 2.0;
    assert_eq!(image.dimensions(), ((grid.width() as f64 * scale) as u32, (grid.height() as f64 * scale) as u32));
    let scenario = prepared.scenario();
    let at = |x: f64, y: f64| *image.get_pixel((x * scale) as u32, (y * scale) as u32);
    assert_eq!(at(scenario.start.x, scenario.start.y), START_COLOUR);
    assert_eq!(at(scenario.goal.x, scenario.goal.y), GOAL_COLOUR);

    let mut trajectory = 0usize;
    for (px, py, pixel) in image.enumerate_pixels() {
        if *pixel == TRAJECTORY_COLOUR {
            trajectory += 1;
            let (col, row) = (((px as f64 + 0.5) / scale) as usize, ((py as f64 + 0.5) / scale) as usize);
            assert!(!grid.is_blocked(col, row), "trajectory pixel ({px}, {py}) on blocked cell ({col}, {row})");
        }
    }
    assert!(trajectory > 100, "the trajectory is drawn ({trajectory} pixels)");
    assert!(!dir.read_dir().unwrap().any(|e| e.unwrap().file_name().to_string_lossy().contains(".tmp-")));
}

#[track_caller]
fn assert_bad_input(args: &[&str], needle: &str, output: &Path) {
    let result = render(args);
    let err = String::from_utf8_lossy(&result.stderr).to_string();
    assert_eq!(result.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(err.contains(needle), "{args:?}: stderr {err:?} lacks {needle:?}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
    assert!(!output.exists(), "{args:?}: nothing is written");
}

#[test]
fn render_rejects_gif_other_formats_and_bad_scales() {
    let dir = scratch("bad");
    let gif = dir.join("m.gif");
    assert_bad_input(&["--scenario", "B", "-o", gif.to_str().unwrap()], "GIF output is not supported", &gif);
    let txt = dir.join("m.txt");
    assert_bad_input(&["--scenario", "B", "-o", txt.to_str().unwrap()], "must be a .png", &txt);
    let png = dir.join("m.png");
    for scale in ["0", "-1", "NaN", "1000"] {
        let flag = format!("--scale={scale}");
        assert_bad_input(&["--scenario", "B", &flag, "-o", png.to_str().unwrap()], "--scale", &png);
    }
    assert_bad_input(&["--scenario", "nope", "-o", png.to_str().unwrap()], "nope", &png);
}
