//! `indoorsim plot` and `bench --plot` end to end: charts of `bench --json`
//! output decode (PNG) or parse as XML (SVG) with the expected size; bad
//! input is one clear line, exit 2, nothing written.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::util::{assert_bad_input_writes_nothing, run, scratch};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `bench --json` output of two planners on scenario B and corridor-people, once.
fn results() -> &'static Path {
    static RESULTS: OnceLock<PathBuf> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let dir = scratch("plot/results");
        let out = dir.join("bench.jsonl");
        let args = [
            "bench",
            "--scenario",
            "B",
            "--scenario",
            "corridor-people",
            "--runs",
            "3",
            "--planner",
            "rrt,rrt-connect",
        ];
        let result = run(&[&args[..], &["--seed", "1", "--json", "--out", path(&out)]].concat());
        assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
        out
    })
}

#[test]
fn plot_all_metrics_is_a_png_grid() {
    let dir = scratch("plot/all");
    let out = dir.join("all.png");
    let result = run(&["plot", path(results()), "-o", path(&out), "--metric", "all"]);
    assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
    let image = image::open(&out).expect("a decodable PNG").to_rgb8();
    assert_eq!(image.dimensions(), (1800, 960));
    // One bar colour per scenario (the first two of the palette).
    for colour in [[31, 119, 180], [255, 127, 14]] {
        assert!(image.pixels().filter(|p| p.0 == colour).count() > 1000, "bars of {colour:?}");
    }
    assert!(!dir.read_dir().unwrap().any(|e| e.unwrap().file_name().to_string_lossy().contains(".tmp-")));
}

#[test]
fn plot_one_metric_as_svg_parses_as_xml() {
    let dir = scratch("plot/svg");
    let out = dir.join("plans.svg");
    let result = run(&["plot", path(results()), "-o", path(&out), "--metric", "planning_time_s"]);
    assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let document = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = document.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!((root.attribute("width"), root.attribute("height")), (Some("960"), Some("600")));
    let texts: Vec<&str> = document.descendants().filter(|n| n.is_text()).filter_map(|n| n.text()).collect();
    for needle in ["rrt-connect", "B", "corridor-people", "planning time per mission (ms)"] {
        assert!(texts.iter().any(|t| t.contains(needle)), "{needle:?} in {texts:?}");
    }
    let bars = document.descendants().filter(|n| n.tag_name().name() == "rect").count();
    assert!(bars >= 4, "two planners × two scenarios: {bars} rects");
}

#[test]
fn bench_plot_writes_the_chart_of_its_results() {
    let dir = scratch("plot/bench");
    let out = dir.join("chart.png");
    let result = run(&["bench", "--scenario", "B", "--runs", "2", "--planner", "rrt", "--plot", path(&out)]);
    assert_eq!(result.status.code(), Some(0), "stderr {}", String::from_utf8_lossy(&result.stderr));
    assert!(String::from_utf8_lossy(&result.stdout).contains("scenario B"), "the table is still printed");
    let image = image::open(&out).expect("a decodable PNG").to_rgb8();
    assert_eq!(image.dimensions(), (1800, 960));
    let jpg = dir.join("chart.jpg");
    let result = run(&["bench", "--scenario", "B", "--runs", "2", "--plot", path(&jpg)]);
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains(".png or .svg"));
    assert!(!jpg.exists());
}

#[test]
fn plot_bad_input_names_the_problem_and_writes_nothing() {
    let dir = scratch("plot/bad");
    let out = dir.join("c.png");
    let missing = dir.join("missing.jsonl");
    assert_bad_input_writes_nothing(&["plot", path(&missing), "-o", path(&out)], "missing.jsonl", &out);
    let broken = dir.join("broken.jsonl");
    let good = std::fs::read_to_string(results()).unwrap();
    let first = good.lines().next().unwrap();
    std::fs::write(&broken, format!("{first}\n{{\"type\": \"run\", \n")).unwrap();
    assert_bad_input_writes_nothing(&["plot", path(&broken), "-o", path(&out)], "broken.jsonl:2:", &out);
    let meta_only = dir.join("meta.jsonl");
    std::fs::write(&meta_only, format!("{first}\n")).unwrap();
    assert_bad_input_writes_nothing(&["plot", path(&meta_only), "-o", path(&out)], "no run records", &out);
    assert_bad_input_writes_nothing(&["plot", path(results()), "-o", path(&out), "--metric", "speed"], "speed", &out);
    let jpg = dir.join("c.jpg");
    assert_bad_input_writes_nothing(&["plot", path(results()), "-o", path(&jpg)], ".png or .svg", &jpg);
}
