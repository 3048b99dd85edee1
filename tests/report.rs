//! `indoorsim report` and `bench --report`: the HTML file end to end, and
//! opened in headless Chromium (SPEC §13 "Report").

use std::path::Path;
use std::process::Command;

use crate::util::{assert_bad_input_writes_nothing, run, scratch, stderr};

/// The Chromium binary, when installed. CI installs the Debian package and
/// sets `INDOORSIM_REQUIRE_CHROMIUM=1`, so there a missing browser fails.
fn chromium() -> Option<&'static str> {
    let found = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|name| Command::new(name).arg("--version").output().is_ok_and(|o| o.status.success()));
    if found.is_none() {
        assert!(std::env::var_os("INDOORSIM_REQUIRE_CHROMIUM").is_none(), "chromium is required but not installed");
        eprintln!("chromium not installed: the browser checks are skipped");
    }
    found
}

/// Runs headless Chromium on `html` with `args`; returns stdout and stderr.
fn headless(browser: &str, html: &Path, args: &[&str]) -> (String, String) {
    let out = Command::new(browser)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0"])
        .arg(format!("--user-data-dir={}", html.with_extension("profile").display()))
        .args(args)
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("chromium runs");
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn report_opens_in_headless_chromium_with_one_row_per_planner_and_scenario() {
    let dir = scratch("report/chromium");
    let results = dir.join("ab.jsonl");
    let html = dir.join("report.html");
    let bench = run(&[
        "bench",
        "--scenario",
        "A",
        "--scenario",
        "B",
        "--runs",
        "6",
        "--planner",
        "rrt,rrt-star,rrt-connect",
        "--out",
        &results.display().to_string(),
        "--json",
    ]);
    assert_eq!(bench.status.code(), Some(0), "{}", stderr(&bench));
    let out = run(&["report", &results.display().to_string(), "-o", &html.display().to_string(), "--gifs", "1"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(!text.contains("http:") && !text.contains("https:") && !text.contains("<script"), "no external URL");
    assert_eq!(text.matches("data:image/gif;base64,").count(), 6, "one worst run per planner and scenario");
    assert_eq!(text.matches("<details><summary>Scenario parameters").count(), 2, "the built-ins' parameters");
    let Some(browser) = chromium() else { return };
    let (dom, log) = headless(browser, &html, &["--dump-dom"]);
    for scenario in ["A", "B"] {
        let start = dom
            .find(&format!("<table class=\"summary\" data-scenario=\"{scenario}\">"))
            .unwrap_or_else(|| panic!("no summary table of {scenario} in the DOM ({} bytes): {log}", dom.len()));
        let table = &dom[start..start + dom[start..].find("</table>").unwrap()];
        let rows: Vec<&str> = table.split("<tr>").skip(1).filter(|row| row.starts_with("<td>")).collect();
        assert_eq!(rows.len(), 3, "scenario {scenario}: {table}");
        for planner in ["rrt", "rrt-star", "rrt-connect"] {
            assert!(rows.iter().any(|r| r.starts_with(&format!("<td>{planner}</td>"))), "{planner} in {table}");
        }
    }
    assert!(!log.contains("CONSOLE"), "console messages: {log}");
    let shot = dir.join("shot.png");
    let (_, log) = headless(browser, &html, &[&format!("--screenshot={}", shot.display()), "--window-size=1280,2400"]);
    assert!(!log.contains("CONSOLE"), "console messages: {log}");
    let image = image::open(&shot).expect("a screenshot").to_rgb8();
    let mut colours: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "the screenshot looks blank: {} colours", colours.len());
}

#[test]
fn bench_report_writes_the_report_of_its_own_results() {
    let dir = scratch("report/bench");
    let html = dir.join("b.html");
    let out = run(&[
        "bench",
        "--scenario",
        "B",
        "--runs",
        "4",
        "--planner",
        "rrt,rrt-connect",
        "--path-metrics",
        "--param",
        "rrt.goal_bias=0.05,0.5",
        "--report",
        &html.display().to_string(),
        "--gifs",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&html).unwrap();
    for label in ["rrt[goal_bias=0.05]", "rrt[goal_bias=0.5]", "rrt-connect"] {
        assert!(text.contains(&format!("<tr><td>{label}</td>")), "{label}");
    }
    assert!(text.contains("<th>SPL</th>") && text.contains("clearance min"));
    assert!(text.contains("<h3>Planner parameters</h3>") && text.contains("goal_bias = 0.5"), "the sweep's overrides");
    assert_eq!(text.matches("data:image/gif;base64,").count(), 3, "sweep variants replay with their params");
}

#[test]
fn report_bad_input_writes_nothing() {
    let dir = scratch("report/bad");
    let html = dir.join("r.html");
    let missing = dir.join("missing.jsonl").display().to_string();
    assert_bad_input_writes_nothing(&["report", &missing, "-o", &html.display().to_string()], "missing.jsonl", &html);
    let empty = dir.join("empty.jsonl");
    std::fs::write(&empty, "{\"type\":\"meta\"}\n").unwrap();
    let empty = empty.display().to_string();
    assert_bad_input_writes_nothing(&["report", &empty, "-o", &html.display().to_string()], "no run records", &html);
}
