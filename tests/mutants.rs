//! A mutation fuzzer over the shipped scenarios (issue 13): seeded mutants
//! of every `maps/*.toml` (but the warehouse, [`LARGE_MAP_SCENARIOS`]) — extreme and out-of-range numbers, wrong types,
//! wrong array lengths, removed and unknown keys, added movers, goals moved
//! anywhere or sealed in by a wall ring — each run through the binary under
//! a 20 s wall limit and a 1 GB address space.
//!
//! The oracle: every run ends with exit 0 or 2 (never a panic, a signal or
//! a timeout), an exit 2 prints one line, a mutant that is certainly
//! invalid (a value outside its key's documented range in the bounds table,
//! a non-finite number, a wrong type, a wrong length, an unknown key, a
//! missing required key) is refused, and every accepted mutant then runs
//! `bench --runs 2` and `render -o x.gif` to the end. Values inside a range
//! are only drawn up to ten times the scenario's own value for the work
//! counts (`max_samples`, `refine_samples`, `max_steps`), and sealed goals
//! come with a 20,000-sample budget: a plan that cannot succeed spends its
//! whole budget, and the upper bounds keep a mission's work finite, not
//! within this test's 20 s.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use indoorsim_sim::scenario::bounds::bound_of;
use indoorsim_sim::{Occupancy, PreparedScenario};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use toml::{Table, Value};

/// Mutants generated and run.
const MUTANTS: usize = 640;

/// Shipped scenarios left out because their animations alone take seconds,
/// so the 20 s limit would measure the machine's load, not a hang: the
/// warehouse's 1006 × 1674 map makes every GIF frame 1.7 M pixels, and
/// office-people (scenario A's file plus eight `[[people]]`) draws 150+
/// frames of 800 × 600. Their keys are mutated in the other scenarios
/// (real maps; people's ranges are covered by `bounds.rs` and `tests/people.rs`).
const LARGE_MAP_SCENARIOS: [&str; 2] = ["real_warehouse.toml", "office_people.toml"];

/// Wall time one invocation may take before it counts as a hang.
const WALL_LIMIT: Duration = Duration::from_secs(20);

/// Address-space limit of the child, KiB (1 GB).
const ADDRESS_SPACE_KIB: u64 = 1 << 20;

/// Worker threads running mutants side by side (each child runs one thread).
const WORKERS: usize = 2;

/// What a mutant must give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    /// Refused as bad input (exit 2).
    Invalid,
    /// Either accepted or refused; map-dependent checks decide.
    Either,
}

impl Expect {
    fn and(self, other: Expect) -> Expect {
        if self == Expect::Invalid || other == Expect::Invalid { Expect::Invalid } else { Expect::Either }
    }
}

/// One shipped scenario to mutate.
struct Base {
    name: String,
    table: Table,
    width: f64,
    height: f64,
    /// The map as a PNG (for sealed goals), when it is one.
    png: Option<PathBuf>,
}

/// A mutated scenario and what it must give.
struct Mutant {
    label: String,
    text: String,
    expect: Expect,
}

fn bases() -> Vec<Base> {
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&maps)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && !p.to_string_lossy().ends_with(".doors.toml"))
        .filter(|p| !LARGE_MAP_SCENARIOS.iter().any(|name| p.ends_with(name)))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "the shipped scenarios: {files:?}");
    files
        .into_iter()
        .map(|file| {
            let prepared = PreparedScenario::load_file(&file).unwrap();
            let grid = prepared.world().grid();
            let mut table: Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
            let map = maps.join(table["map"].as_str().unwrap());
            table.insert("map".into(), Value::String(map.display().to_string()));
            Base {
                name: file.file_stem().unwrap().to_string_lossy().into_owned(),
                width: grid.width() as f64,
                height: grid.height() as f64,
                png: map.extension().is_some_and(|e| e == "png").then_some(map),
                table,
            }
        })
        .collect()
}

/// A path to a value: table keys and array indices.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every leaf (non-table value) of `table` with its path.
fn leaves(table: &Table) -> Vec<(Vec<Step>, Value)> {
    fn walk(value: &Value, path: &mut Vec<Step>, out: &mut Vec<(Vec<Step>, Value)>) {
        match value {
            Value::Table(t) => {
                for (k, v) in t {
                    path.push(Step::Key(k.clone()));
                    walk(v, path, out);
                    path.pop();
                }
            }
            Value::Array(items) if items.iter().all(Value::is_table) && !items.is_empty() => {
                for (i, v) in items.iter().enumerate() {
                    path.push(Step::Index(i));
                    walk(v, path, out);
                    path.pop();
                }
            }
            leaf => out.push((path.clone(), leaf.clone())),
        }
    }
    let mut out = Vec::new();
    walk(&Value::Table(table.clone()), &mut Vec::new(), &mut out);
    out
}

/// The dotted key of a path as the bounds table writes it (`robot.speed`,
/// `movers[2].speed`).
fn dotted(path: &[Step]) -> String {
    let mut text = String::new();
    for step in path {
        match step {
            Step::Key(k) if text.is_empty() => text.push_str(k),
            Step::Key(k) => {
                text.push('.');
                text.push_str(k);
            }
            Step::Index(i) => text.push_str(&format!("[{i}]")),
        }
    }
    text
}

fn slot<'a>(table: &'a mut Table, path: &[Step]) -> &'a mut Value {
    let Step::Key(first) = &path[0] else { unreachable!("paths start at a key") };
    let mut value = table.get_mut(first).unwrap();
    for step in &path[1..] {
        value = match step {
            Step::Key(k) => value.as_table_mut().unwrap().get_mut(k).unwrap(),
            Step::Index(i) => &mut value.as_array_mut().unwrap()[*i],
        };
    }
    value
}

fn remove(table: &mut Table, path: &[Step]) {
    let (last, parent) = path.split_last().unwrap();
    let container = if parent.is_empty() { table } else { slot(table, parent).as_table_mut().unwrap() };
    if let Step::Key(k) = last {
        container.remove(k);
    }
}

/// Keys whose value is text (a wrong type for them is a number).
fn is_text_key(key: &str) -> bool {
    matches!(key.rsplit('.').next(), Some("name" | "description" | "map" | "model" | "shape" | "mode"))
}

/// Integer-valued keys: a float there is a wrong type.
fn is_count_key(key: &str) -> bool {
    matches!(key.rsplit('.').next(), Some("max_samples" | "refine_samples" | "max_steps"))
}

/// What a number written at `key` must give.
fn number_expect(key: &str, value: f64, is_float: bool) -> Expect {
    if !value.is_finite() || (is_float && is_count_key(key)) {
        return Expect::Invalid;
    }
    match bound_of(key) {
        Some(bound) if !bound.accepts(value) => Expect::Invalid,
        _ => Expect::Either,
    }
}

/// A number for `key` whose current value is `current`: extremes, edges of
/// its range on both sides, and plausible rescalings.
fn pick_number(rng: &mut ChaCha8Rng, key: &str, current: f64) -> (Value, f64, bool) {
    if is_count_key(key) && rng.random_bool(0.8) {
        let scale = current.max(1.0);
        let options =
            [0.0, -1.0, 1.0, i64::MAX as f64, i64::MIN as f64, scale * 2.0, (scale / 2.0).floor(), scale * 10.0];
        let mut v = options[rng.random_range(0..options.len())];
        if let Some(bound) = bound_of(key)
            && rng.random_bool(0.2)
        {
            v = bound.max + 1.0;
        }
        let int = if v >= i64::MAX as f64 {
            i64::MAX
        } else if v <= i64::MIN as f64 {
            i64::MIN
        } else {
            v as i64
        };
        return (Value::Integer(int), int as f64, false);
    }
    let mut options = vec![
        0.0,
        -1.0,
        -0.0,
        1e-300,
        1e300,
        -1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.5,
        current * 2.0,
        current * 0.5,
        current * 10.0,
        current + 0.25,
    ];
    if let Some(bound) = bound_of(key) {
        options.extend([bound.min, bound.max, bound.min - 1e-9 * bound.min.abs().max(1.0), bound.max * (1.0 + 1e-9)]);
    }
    let v = options[rng.random_range(0..options.len())];
    (Value::Float(v), v, true)
}

fn wrong_type(rng: &mut ChaCha8Rng, key: &str) -> Value {
    if is_text_key(key) {
        return [Value::Integer(7), Value::Float(2.5), Value::Boolean(true), Value::Array(vec![])]
            [rng.random_range(0..4)]
        .clone();
    }
    let mut inline = Table::new();
    inline.insert("x".into(), Value::Integer(1));
    [
        Value::String("fast".into()),
        Value::Boolean(false),
        Value::Array(vec![Value::Integer(1), Value::Integer(2)]),
        Value::Table(inline),
        Value::String(String::new()),
    ][rng.random_range(0..5)]
    .clone()
}

/// A point inside, near or far outside the map (cells).
fn pick_coordinate(rng: &mut ChaCha8Rng, extent: f64) -> f64 {
    match rng.random_range(0..10) {
        0 => -1.5,
        1 => extent + 3.0,
        2 => 1e12,
        _ => rng.random_range(0.0..extent).floor() + 0.5,
    }
}

fn point(x: f64, y: f64) -> Value {
    Value::Array(vec![Value::Float(x), Value::Float(y)])
}

/// A mover with random (possibly invalid) values.
fn random_mover(rng: &mut ChaCha8Rng, base: &Base) -> (Table, Expect) {
    let mut mover = Table::new();
    let mut expect = Expect::Either;
    let disc = rng.random_bool(0.6);
    mover.insert("shape".into(), Value::String(if disc { "disc" } else { "box" }.into()));
    let sizes: Vec<&str> = if disc { vec!["radius"] } else { vec!["half_width", "half_height"] };
    for key in sizes {
        let (value, v, float) = pick_number(rng, &format!("movers[0].{key}"), 5.0);
        expect = expect.and(number_expect(&format!("movers[0].{key}"), v, float));
        mover.insert(key.into(), value);
    }
    let (speed, v, float) = pick_number(rng, "movers[0].speed", 15.0);
    expect = expect.and(number_expect("movers[0].speed", v, float));
    mover.insert("speed".into(), speed);
    let waypoints = rng.random_range(1..5);
    let mut path = Vec::new();
    for _ in 0..waypoints {
        let (x, y) = (pick_coordinate(rng, base.width), pick_coordinate(rng, base.height));
        if rng.random_bool(0.05) {
            path.push(Value::Array(vec![Value::Float(x), Value::Float(y), Value::Float(1.0)]));
            expect = Expect::Invalid;
        } else {
            path.push(point(x, y));
        }
    }
    mover.insert("path".into(), Value::Array(path));
    let modes = ["ping-pong", "loop", "ping-pong", "bounce"];
    let mode = modes[rng.random_range(0..modes.len())];
    if mode == "bounce" {
        expect = Expect::Invalid;
    }
    mover.insert("mode".into(), Value::String(mode.into()));
    if rng.random_bool(0.3) {
        let (phase, v, float) = pick_number(rng, "movers[0].phase", 3.0);
        expect = expect.and(number_expect("movers[0].phase", v, float));
        mover.insert("phase".into(), phase);
    }
    (mover, expect)
}

/// Writes `base`'s PNG map with a closed square wall ring around the goal
/// (the goal itself stays free) into `dir`; returns its path.
fn sealed_map(base: &Base, dir: &Path, index: usize) -> PathBuf {
    let png = base.png.as_ref().unwrap();
    let mut image = image::open(png).unwrap().to_luma8();
    let goal = base.table["goal"].as_array().unwrap();
    let (gx, gy) = (goal[0].as_float().unwrap() as i64, goal[1].as_float().unwrap() as i64);
    let radius = base.table.get("robot").and_then(|r| r.get("radius")).and_then(Value::as_float).unwrap_or(3.0);
    let ring = radius.ceil() as i64 + 6;
    for y in gy - ring - 1..=gy + ring + 1 {
        for x in gx - ring - 1..=gx + ring + 1 {
            let edge = (x - gx).abs() >= ring || (y - gy).abs() >= ring;
            if edge && x >= 0 && y >= 0 && (x as u32) < image.width() && (y as u32) < image.height() {
                image.put_pixel(x as u32, y as u32, image::Luma([0]));
            }
        }
    }
    let path = dir.join(format!("sealed-{index}.png"));
    image.save(&path).unwrap();
    path
}

fn mutate(rng: &mut ChaCha8Rng, base: &Base, dir: &Path, index: usize) -> Mutant {
    let mut table = base.table.clone();
    let mut expect = Expect::Either;
    let mut what = Vec::new();
    let edits = if rng.random_bool(0.2) { 2 } else { 1 };
    let mut edited: Vec<String> = Vec::new();
    for _ in 0..edits {
        // A second edit takes another key, so it cannot undo the first.
        let all: Vec<_> = leaves(&table).into_iter().filter(|(path, _)| !edited.contains(&dotted(path))).collect();
        let (path, value) = all[rng.random_range(0..all.len())].clone();
        let key = dotted(&path);
        edited.push(key.clone());
        match rng.random_range(0..10) {
            0..=2 if value.is_float() || value.is_integer() => {
                let current = value.as_float().or(value.as_integer().map(|i| i as f64)).unwrap();
                let (new, v, float) = pick_number(rng, &key, current);
                what.push(format!("{key} = {new}"));
                expect = expect.and(number_expect(&key, v, float));
                *slot(&mut table, &path) = new;
            }
            0..=3 => {
                let new = wrong_type(rng, &key);
                what.push(format!("{key} = {new} (type)"));
                expect = Expect::Invalid;
                *slot(&mut table, &path) = new;
            }
            4 => {
                what.push(format!("no {key}"));
                if matches!(key.as_str(), "map" | "start" | "goal") || key.ends_with("].path") {
                    expect = Expect::Invalid;
                }
                remove(&mut table, &path);
            }
            5 => {
                let section = ["", "robot", "sensor", "planner", "limits"][rng.random_range(0..5)];
                what.push(format!("unknown key in [{section}]"));
                expect = Expect::Invalid;
                let target = if section.is_empty() {
                    &mut table
                } else {
                    table.entry(section).or_insert_with(|| Value::Table(Table::new())).as_table_mut().unwrap()
                };
                target.insert("colour".into(), Value::String("red".into()));
            }
            6 => {
                let which = ["start", "goal"][rng.random_range(0..2)];
                let (x, y) = (pick_coordinate(rng, base.width), pick_coordinate(rng, base.height));
                let new = match rng.random_range(0..6) {
                    0 => Value::Array(vec![Value::Float(x)]),
                    1 => Value::Array(vec![Value::Float(x), Value::Float(y), Value::Float(0.0)]),
                    2 => Value::Array(vec![]),
                    _ => point(x, y),
                };
                if new.as_array().unwrap().len() != 2 {
                    expect = Expect::Invalid;
                }
                what.push(format!("{which} = {new}"));
                table.insert(which.into(), new);
            }
            7 => {
                let (mover, e) = random_mover(rng, base);
                let copies = if rng.random_bool(0.1) { 257 } else { rng.random_range(1..4) };
                if copies > 256 {
                    expect = Expect::Invalid;
                }
                what.push(format!("{copies} × mover {}", Value::Table(mover.clone())));
                expect = expect.and(e);
                let movers = table.entry("movers").or_insert_with(|| Value::Array(Vec::new()));
                movers.as_array_mut().unwrap().extend(std::iter::repeat_n(Value::Table(mover), copies));
            }
            8 if base.png.is_some()
                && table["map"] == base.table["map"]
                && table.get("goal") == base.table.get("goal") =>
            {
                what.push("goal sealed in, 20,000 samples".to_string());
                let sealed = sealed_map(base, dir, index);
                table.insert("map".into(), Value::String(sealed.display().to_string()));
                // Every plan after the ring is seen fails only once its whole
                // sample budget is spent (RRT* about 4 s at the shipped
                // 100,000): a smaller budget keeps eight missions within the
                // wall limit.
                let planner = table.entry("planner").or_insert_with(|| Value::Table(Table::new()));
                planner.as_table_mut().unwrap().insert("max_samples".into(), Value::Integer(20_000));
            }
            _ => {
                if let Some(array) = value.as_array()
                    && array.first().is_some_and(Value::is_array)
                {
                    // A mover's path: one waypoint with three coordinates.
                    let mut items = array.clone();
                    items[0] = Value::Array(vec![Value::Float(1.5), Value::Float(1.5), Value::Float(9.0)]);
                    what.push(format!("{key}[0] has 3 coordinates"));
                    expect = Expect::Invalid;
                    *slot(&mut table, &path) = Value::Array(items);
                } else {
                    let new = Value::String("x\u{0}\u{1b}[31m\ny".into());
                    what.push(format!("{key} = control characters"));
                    if !key.ends_with("description") {
                        expect = Expect::Invalid;
                    }
                    *slot(&mut table, &path) = new;
                }
            }
        }
    }
    Mutant {
        label: format!("{} #{index}: {}", base.name, what.join("; ")),
        text: toml::to_string(&table).unwrap(),
        expect,
    }
}

/// How one invocation ended.
struct Ended {
    code: Option<i32>,
    stderr: String,
    took: Duration,
}

/// Runs the binary with `args` under the wall limit and the address-space
/// limit; a run past the limit is killed and reported as `code: None`.
fn invoke(dir: &Path, args: &[&str]) -> Ended {
    let err = dir.join("stderr");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_indoorsim"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code();
        }
        if started.elapsed() > WALL_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Ended { code, stderr: std::fs::read_to_string(&err).unwrap_or_default(), took: started.elapsed() }
}

/// Whether `ended` is a success; anything but a success or (when allowed)
/// one line of bad input goes to `problems`.
fn judge(what: &str, ended: &Ended, allow_bad_input: bool, problems: &mut Vec<String>) -> bool {
    let one_line = ended.stderr.trim_end().lines().count() == 1;
    match ended.code {
        None => problems.push(format!("{what}: no end within {WALL_LIMIT:?}")),
        Some(0) => return true,
        Some(2) if allow_bad_input && one_line && !ended.stderr.contains("panicked") => {}
        Some(code) => problems.push(format!("{what}: exit {code} after {:?}: {}", ended.took, ended.stderr.trim_end())),
    }
    false
}

/// Runs one mutant; returns its problems (empty when it behaved) and whether
/// it was accepted.
fn check(mutant: &Mutant, dir: &Path) -> (Vec<String>, bool) {
    let file = dir.join("m.toml");
    std::fs::write(&file, &mutant.text).unwrap();
    let file = file.display().to_string();
    let gif = dir.join("x.gif").display().to_string();
    let mut problems = Vec::new();
    let bench = invoke(dir, &["bench", "--scenario", &file, "--runs", "2", "--threads", "1", "--json"]);
    let accepted = judge("bench --runs 2", &bench, true, &mut problems);
    if accepted && mutant.expect == Expect::Invalid {
        problems.push("an invalid mutant was accepted".to_string());
    }
    if accepted {
        let render = invoke(dir, &["render", "--scenario", &file, "-o", &gif]);
        judge("render -o x.gif", &render, false, &mut problems);
    }
    (problems, accepted)
}

#[test]
fn issue_13_mutants_of_the_shipped_scenarios_never_panic_hang_or_get_through() {
    let bases = bases();
    let root = crate::util::scratch("mutants");
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mutants: Vec<Mutant> = (0..MUTANTS)
        .map(|i| {
            let base = &bases[rng.random_range(0..bases.len())];
            mutate(&mut rng, base, &root, i)
        })
        .collect();
    let results: Vec<(usize, Vec<String>, bool)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..WORKERS)
            .map(|w| {
                let (mutants, root) = (&mutants, &root);
                scope.spawn(move || {
                    let dir = root.join(format!("worker-{w}"));
                    std::fs::create_dir_all(&dir).unwrap();
                    (w..mutants.len())
                        .step_by(WORKERS)
                        .map(|i| {
                            let (problems, accepted) = check(&mutants[i], &dir);
                            (i, problems, accepted)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    let accepted = results.iter().filter(|r| r.2).count();
    let invalid = mutants.iter().filter(|m| m.expect == Expect::Invalid).count();
    let failures: Vec<String> = results
        .iter()
        .filter(|r| !r.1.is_empty())
        .map(|(i, problems, _)| format!("{}\n    {}", mutants[*i].label, problems.join("\n    ")))
        .collect();
    assert!(failures.is_empty(), "{} of {MUTANTS} mutants misbehaved:\n{}", failures.len(), failures.join("\n"));
    // The mix exercises both sides of the oracle.
    assert!(accepted >= MUTANTS / 10 && invalid >= MUTANTS / 3, "{accepted} accepted, {invalid} certainly invalid");
    eprintln!("{MUTANTS} mutants: {accepted} accepted and run, {invalid} certainly invalid and refused");
}

#[test]
fn mutants_are_reproducible_from_the_seed() {
    let bases = bases();
    let root = crate::util::scratch("mutants-seed");
    let texts = |seed: u64| -> Vec<String> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..50).map(|i| mutate(&mut rng, &bases[i % bases.len()], &root, i).text).collect()
    };
    assert_eq!(texts(5), texts(5));
    assert_ne!(texts(5), texts(6));
}
