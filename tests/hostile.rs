//! Hostile input (issue 13): every reproducer of the red-team pass, run
//! through the binary under a hang guard (10 s wall) and a 1 GB address
//! space. Each ends in exit 2 with one line naming the key, or a correct
//! result. Outputs are FIFOs and symbolic links made in scratch directories
//! (never the system's `/dev/null`).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::util::repo;

/// Wall time a reproducer may take before it counts as a hang.
const HANG_GUARD: Duration = Duration::from_secs(10);

/// Address-space limit of the child, KiB (1 GB).
const ADDRESS_SPACE_KIB: u64 = 1 << 20;

/// A fresh scratch directory `hostile/NAME` under the target dir.
fn scratch(name: &str) -> PathBuf {
    crate::util::scratch(&format!("hostile/{name}"))
}

/// The binary under `ulimit -v`, its output going to files in `dir`.
fn limited(dir: &Path, args: &[&str]) -> (Command, PathBuf, PathBuf) {
    let (out, err) = (dir.join("stdout"), dir.join("stderr"));
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!("ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_indoorsim"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(std::fs::File::create(&err).unwrap());
    (command, out, err)
}

/// Runs the binary with `args` under the hang guard and the memory limit.
#[track_caller]
fn guarded(args: &[&str]) -> Output {
    let dir = scratch(&format!("run-{}", std::thread::current().name().unwrap_or("x").replace("::", "-")));
    let (mut command, out, err) = limited(&dir, args);
    let mut child = command.spawn().expect("the binary starts");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > HANG_GUARD {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?} did not finish within {HANG_GUARD:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Output { status, stdout: std::fs::read(out).unwrap(), stderr: std::fs::read(err).unwrap() }
}

/// Waits for `child` to exit, failing with `hang` after [`HANG_GUARD`].
#[track_caller]
fn exit_within_guard(child: &mut std::process::Child, hang: &str) -> std::process::ExitStatus {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        assert!(started.elapsed() < HANG_GUARD, "{hang}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Exit 2 and exactly one stderr line containing every needle.
#[track_caller]
fn assert_bad_input(args: &[&str], needles: &[&str]) {
    let out = guarded(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: one line expected, got {err:?}");
    assert!(err.len() < 400, "{args:?}: a short line, got {} bytes", err.len());
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: stderr {err:?} lacks {needle:?}");
    }
}

/// Exit 0, with stdout.
#[track_caller]
fn assert_ok(args: &[&str]) -> String {
    let out = guarded(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{args:?}: stderr {err}");
    String::from_utf8(out.stdout).unwrap()
}

/// `maps/corridor_people.toml` (five people) with each `(from, to)` text
/// replacement, written into `dir`; returns its path.
fn corridor(dir: &Path, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(repo("maps/corridor_people.toml")).unwrap();
    text = text.replace("map = \"corridor_people.png\"", &format!("map = {:?}", repo("maps/corridor_people.png")));
    for (from, to) in edits {
        assert!(text.contains(from), "the corridor scenario has {from:?}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join("corridor.toml");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// A scenario on scenario A's map with `extra` appended.
fn on_map_a(dir: &Path, extra: &str) -> String {
    let text =
        format!("map = {:?}\nstart = [60.5, 200.5]\ngoal = [400.5, 480.5]\n{extra}", repo("maps/scenario_a.png"));
    let path = dir.join("a.toml");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn temp_files_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

#[test]
fn issue_13_atomic_output_to_a_symlink_writes_its_target_and_keeps_the_link() {
    let dir = scratch("symlink");
    let target = dir.join("real.jsonl");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.jsonl");
    std::os::unix::fs::symlink("real.jsonl", &link).unwrap();
    let trace_link = dir.join("trace.json");
    std::os::unix::fs::symlink("trace-target.json", &trace_link).unwrap();
    let (link_s, trace_s) = (link.to_str().unwrap(), trace_link.to_str().unwrap());
    assert_ok(&["bench", "--scenario", "B", "--planner", "rrt", "--runs", "1", "--out", link_s]);
    assert_ok(&["run", "--scenario", "B", "--planner", "rrt", "--trace", trace_s]);
    for (link, target) in [(&link, &target), (&trace_link, &dir.join("trace-target.json"))] {
        assert!(std::fs::symlink_metadata(link).unwrap().file_type().is_symlink(), "{link:?} stays a link");
        let text = std::fs::read_to_string(target).unwrap();
        assert!(text.starts_with("{\"type\":"), "{target:?} holds the output: {text:.40}");
    }
    assert!(temp_files_in(&dir).is_empty());
}

#[test]
fn issue_13_atomic_output_to_a_fifo_is_written_straight() {
    let dir = scratch("fifo-out");
    let fifo = dir.join("out.jsonl");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(fifo).unwrap().read_to_string(&mut text).unwrap();
            text
        })
    };
    assert_ok(&["bench", "--scenario", "B", "--planner", "rrt", "--runs", "1", "--out", fifo.to_str().unwrap()]);
    let text = reader.join().unwrap();
    assert!(text.starts_with("{\"type\":\"meta\""), "the reader got the records: {text:.40}");
    assert!(!std::fs::metadata(&fifo).unwrap().is_file(), "the FIFO is still a FIFO");
    assert!(temp_files_in(&dir).is_empty());
}

#[test]
fn issue_13_sigterm_leaves_no_temp_file() {
    let dir = scratch("sigterm");
    let out = dir.join("o.jsonl");
    let work = scratch("sigterm-run");
    let (mut command, _, _) = limited(
        &work,
        &["bench", "--scenario", "B", "--runs", "100000", "--threads", "1", "--out", out.to_str().unwrap()],
    );
    let mut child = command.spawn().unwrap();
    // `--out` is opened before the first mission: wait for its temp file.
    let started = Instant::now();
    while temp_files_in(&dir).is_empty() {
        assert!(started.elapsed() < HANG_GUARD, "no temp file appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let status = exit_within_guard(&mut child, "SIGTERM did not end the bench");
    assert!(!status.success());
    assert!(temp_files_in(&dir).is_empty(), "left behind: {:?}", temp_files_in(&dir));
    assert!(!out.exists(), "an interrupted bench writes no --out file");
}

#[test]
fn issue_13_gif_of_one_frame_renders() {
    let dir = scratch("gif-one-frame");
    let gif = dir.join("x.gif");
    let said = assert_ok(&["render", "--scenario", "B", "-o", gif.to_str().unwrap(), "--every", "100000"]);
    assert!(said.contains("1 frames"), "{said}");
    assert!(std::fs::read(&gif).unwrap().starts_with(b"GIF89a"));
}

#[test]
fn issue_13_placement_with_a_huge_radius_is_bad_input_at_once() {
    let dir = scratch("radius");
    for radius in ["5000", "200000", "1e10", "1e12", "1e19", "1e300"] {
        let scenario = on_map_a(&dir, &format!("[robot]\nradius = {radius}\n"));
        // Scenario A's map is 1000 cells across the diagonal.
        let range = if radius.contains('e') { "in [0, 1e7]" } else { "diagonal" };
        assert_bad_input(&["run", "--scenario", &scenario], &["robot.radius", radius, range]);
        let map = repo("maps/scenario_a.png");
        let args = ["plan", "--map", &map, "--start", "60.5,200.5", "--goal", "400.5,480.5", "--radius", radius];
        assert_bad_input(&args, &["radius", radius, "diagonal"]);
    }
}

#[test]
fn issue_13_fast_movers_slow_robots_and_tiny_legs_finish() {
    let dir = scratch("movers");
    // Out of the documented ranges: bad input naming the key and the range.
    for (edit, key) in [
        (("speed = 14.0", "speed = 1e7"), "movers[0].speed"),
        (("speed = 14.0", "speed = 1e308"), "movers[0].speed"),
        (("speed = 20.0", "speed = 1e-300"), "robot.speed"),
        (("angular_speed = 1.5707963267948966", "angular_speed = 1e-300"), "robot.angular_speed"),
    ] {
        let scenario = corridor(&dir, &[edit]);
        assert_bad_input(&["run", "--scenario", &scenario], &[key, "in ["]);
    }
    // At the edges of the ranges the mission runs to an outcome.
    let tiny_legs: String =
        (0..1000).map(|i| format!("[{}, 100.5]", 200.5 + 0.001 * f64::from(i))).collect::<Vec<_>>().join(", ");
    let tiny = format!("path = [{tiny_legs}]");
    for edits in [
        vec![("speed = 14.0", "speed = 1e6"), ("speed = 18.0", "speed = 1e6")],
        vec![("speed = 20.0", "speed = 0.001"), ("speed = 14.0", "speed = 1e6")],
        vec![("angular_speed = 1.5707963267948966", "angular_speed = 0.001"), ("speed = 14.0", "speed = 1e6")],
        vec![
            ("speed = 14.0", "speed = 1e6"),
            ("path = [[200.5, 60.5], [200.5, 118.5], [210.5, 202.5], [210.5, 260.5]]", &tiny),
        ],
    ] {
        let scenario = corridor(&dir, &edits);
        let said = assert_ok(&["run", "--scenario", &scenario, "--json"]);
        assert!(said.contains("\"type\":\"run\""), "{edits:?}: {said}");
    }
}

#[test]
fn issue_13_fifos_devices_and_directories_as_inputs_are_refused_at_once() {
    let dir = scratch("inputs");
    let fifo = dir.join("map.yaml");
    mkfifo(&fifo);
    let fifo_s = fifo.to_str().unwrap();
    let scenario = dir.join("s.toml");
    let write = |map: &str| {
        std::fs::write(&scenario, format!("map = {map:?}\nstart = [1.5, 1.5]\ngoal = [5.5, 5.5]\n")).unwrap();
        scenario.to_str().unwrap().to_string()
    };
    assert_bad_input(&["run", "--scenario", &write(fifo_s)], &["not a regular file"]);
    assert_bad_input(&["run", "--scenario", &write("/dev/zero")], &["not a regular file"]);
    assert_bad_input(&["map", "info", "/dev/zero"], &["not a regular file"]);
    let fifo_scenario = dir.join("fifo.toml");
    mkfifo(&fifo_scenario);
    assert_bad_input(&["run", "--scenario", fifo_scenario.to_str().unwrap()], &["not a regular file"]);
    assert_bad_input(&["plot", "/dev/zero", "-o", dir.join("p.png").to_str().unwrap()], &["not a regular file"]);
    // A ROS yaml whose image is a directory says so.
    std::fs::create_dir_all(dir.join("pictures")).unwrap();
    let yaml = dir.join("m.yaml");
    std::fs::write(
        &yaml,
        "image: pictures\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
    )
    .unwrap();
    assert_bad_input(&["map", "info", yaml.to_str().unwrap()], &["pictures", "is a directory"]);
}

#[test]
fn issue_13_contract_breaks_are_bad_input_with_compact_escaped_messages() {
    let dir = scratch("contract");
    let three = corridor(&dir, &[("[[200.5, 60.5], [200.5, 118.5]", "[[200.5, 60.5, 7.0], [200.5, 118.5]")]);
    assert_bad_input(&["run", "--scenario", &three], &["movers[0].path[0]", "2 coordinates", "[200.5, 60.5, 7]"]);
    let sense =
        corridor(&dir, &[("sense_every = 10.0", "sense_every = 1e-300"), ("max_steps = 10000", "max_steps = 900000")]);
    assert_bad_input(&["run", "--scenario", &sense], &["sensor.sense_every", "1e-300", "0 (off) or in [0.01, 1e7]"]);
    let steps = corridor(&dir, &[("max_steps = 10000", "max_steps = 1000000000000000000")]);
    assert_bad_input(&["run", "--scenario", &steps], &["limits.max_steps", "in [1, 1e6]"]);
    let huge = on_map_a(&dir, "[robot]\nspeed = 1e300\n");
    assert_bad_input(&["run", "--scenario", &huge], &["robot.speed", "1e300"]);
    let long = on_map_a(&dir, &format!("[planner]\nmax_samples = 1{}.0\n", "0".repeat(300)));
    assert_bad_input(&["run", "--scenario", &long], &["max_samples", "1e300"]);
    // A NUL in a yaml's image name reaches the message escaped, not raw.
    let nul = dir.join("nul.yaml");
    std::fs::write(&nul, "image: \"a\\0b.pgm\"\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")
        .unwrap();
    let out = guarded(&["map", "info", nul.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!out.stderr.contains(&0u8), "no raw NUL byte in {:?}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a\\0b.pgm"), "{}", String::from_utf8_lossy(&out.stderr));
    let pgm = dir.join("m.pgm");
    std::fs::write(&pgm, b"P5\n4 4\n255\n\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff").unwrap();
    let yaml = dir.join("huge.yaml");
    std::fs::write(
        &yaml,
        "image: m.pgm\nresolution: 1e308\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
    )
    .unwrap();
    assert_bad_input(&["map", "info", yaml.to_str().unwrap()], &["resolution", "1e308", "metres per cell"]);
}

#[test]
fn issue_13_a_fast_robot_reaches_the_goal() {
    let dir = scratch("fast-robot");
    let scenario = on_map_a(&dir, "[robot]\nradius = 2.0\nspeed = 1e6\n");
    let said = assert_ok(&["run", "--scenario", &scenario, "--planner", "rrt-connect", "--json"]);
    assert!(said.contains("\"status\":\"reached\""), "{said}");
}

#[test]
fn issue_13_thread_counts_beyond_the_cap_are_refused_before_any_thread_starts() {
    assert_bad_input(
        &["bench", "--scenario", "B", "--runs", "1", "--threads", "100000000"],
        &["threads 100000000", "1024"],
    );
}

#[test]
fn issue_13_plan_repeats_beyond_the_cap_are_refused_before_any_planning() {
    let map = repo("maps/scenario_b.png");
    let args = ["plan", "--map", &map, "--start", "60.5,30.5", "--goal", "700.5,300.5", "--repeats"];
    assert_bad_input(&[&args[..], &["1000000000000000000"]].concat(), &["repeats 1000000000000000000", "1000"]);
}

#[test]
fn issue_13_a_hundred_million_runs_stream_at_once_and_ctrl_c_ends_them_cleanly() {
    let work = scratch("stream-1e8");
    let (mut command, out, err) = limited(&work, &["bench", "--scenario", "B", "--runs", "100000000", "--json"]);
    let mut child = command.spawn().unwrap();
    let started = Instant::now();
    // Records arrive while the benchmark runs: no job list, no waiting for the end.
    while std::fs::read_to_string(&out).unwrap().lines().count() < 20 {
        assert!(started.elapsed() < HANG_GUARD, "no records within {HANG_GUARD:?}");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the bench ended early: {}",
            std::fs::read_to_string(&err).unwrap()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let status = exit_within_guard(&mut child, "Ctrl-C did not end the bench");
    let err = std::fs::read_to_string(&err).unwrap();
    assert_eq!(status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.contains("interrupted") && err.contains("of 400000000 missions done"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.ends_with('\n'), "whole lines only");
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with(r#"{"type":"meta""#));
    for (i, line) in lines.enumerate() {
        let record: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!((record["type"].as_str(), record["run_index"].as_u64()), (Some("run"), Some(i as u64)));
    }
}

#[test]
fn issue_13_a_start_or_goal_with_three_coordinates_is_refused() {
    // Found by the mutation fuzzer (tests/mutants.rs): the third value was dropped.
    let dir = scratch("three-coordinates");
    for key in ["start", "goal"] {
        let path = corridor(&dir, &[(&format!("{key} = [")[..], &format!("{key} = [7.0, ")[..])]);
        assert_bad_input(&["run", "--scenario", &path], &[key, "a point [x, y] of 2 coordinates"]);
    }
}
