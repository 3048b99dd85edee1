//! Checks that the shipped scenario maps meet their SPEC §12 constraints
//! ("scenario maps must not be drawn to make acceptance easy"), on the maps
//! as core's loaders read them.

use std::path::{Path, PathBuf};

use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};

use super::tests::{load_map, load_scen, meets_open_square, movingai_dir, segment_square_distance};
use super::*;

fn maps_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps")
}

fn p(x: Real, y: Real) -> Point {
    Point::new(x, y)
}

/// The fields of a scenario file these checks need.
#[derive(Debug)]
struct Scenario {
    map: PathBuf,
    start: Point,
    goal: Point,
    radius: Real,
    movers: Vec<(Real, Vec<Point>)>,
}

fn load_scenario(name: &str) -> Scenario {
    let path = maps_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let value: toml::Table = text.parse().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let point = |v: &toml::Value| {
        let a = v.as_array().unwrap();
        p(a[0].as_float().unwrap(), a[1].as_float().unwrap())
    };
    let radius = value
        .get("robot")
        .and_then(|r| r.get("radius"))
        .and_then(toml::Value::as_float)
        .expect("robot.radius is set in every shipped scenario");
    let movers = value
        .get("movers")
        .and_then(toml::Value::as_array)
        .map(|list| {
            list.iter()
                .map(|m| {
                    let r = m.get("radius").and_then(toml::Value::as_float).unwrap();
                    let path = m.get("path").and_then(toml::Value::as_array).unwrap().iter().map(point).collect();
                    (r, path)
                })
                .collect()
        })
        .unwrap_or_default();
    Scenario {
        map: maps_dir().join(value["map"].as_str().unwrap()),
        start: point(&value["start"]),
        goal: point(&value["goal"]),
        radius,
        movers,
    }
}

/// The door segments of a `<map>.doors.toml` sidecar.
fn load_doors(name: &str) -> Vec<(String, Point, Point)> {
    let path = maps_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let value: toml::Table = text.parse().unwrap();
    value["door"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            let pt = |k: &str| {
                let a = d[k].as_array().unwrap();
                p(a[0].as_float().unwrap(), a[1].as_float().unwrap())
            };
            (d["name"].as_str().unwrap().to_string(), pt("a"), pt("b"))
        })
        .collect()
}

/// Whether segments `a b` and `c d` intersect (touching included).
fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let cross = |o: Point, u: Point, v: Point| (u.x - o.x) * (v.y - o.y) - (u.y - o.y) * (v.x - o.x);
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// Smallest distance from segment `a b` to any occupied square of `grid`.
fn clearance(grid: &OccupancyGrid, a: Point, b: Point, search: i64) -> Real {
    let (x0, x1) = ((a.x.min(b.x).floor() as i64 - search).max(0), (a.x.max(b.x).ceil() as i64 + search));
    let (y0, y1) = ((a.y.min(b.y).floor() as i64 - search).max(0), (a.y.max(b.y).ceil() as i64 + search));
    let mut best = Real::INFINITY;
    for r in y0..y1.min(grid.height() as i64) {
        for c in x0..x1.min(grid.width() as i64) {
            if grid.is_blocked(c as usize, r as usize) {
                best = best.min(segment_square_distance(a, b, c, r).sqrt());
            }
        }
    }
    best
}

fn doors_crossed(path: &OptimalPath, doors: &[(String, Point, Point)]) -> Vec<String> {
    doors
        .iter()
        .filter(|(_, a, b)| path.waypoints.windows(2).any(|w| segments_intersect(w[0], w[1], *a, *b)))
        .map(|(name, _, _)| name.clone())
        .collect()
}

#[test]
fn scenario_a_goal_hidden_detour_and_doors() {
    let s = load_scenario("scenario_a.toml");
    let grid = load_map(&s.map);
    assert_eq!((grid.width(), grid.height()), (800, 600));
    assert_eq!(s.radius, 3.0);
    // Line of sight blocked on the raw global map (brute force over cells).
    let blocked_sight = (0..grid.height() as i64)
        .flat_map(|r| (0..grid.width() as i64).map(move |c| (c, r)))
        .any(|(c, r)| grid.is_blocked(c as usize, r as usize) && meets_open_square(s.start, s.goal, c, r));
    assert!(blocked_sight, "goal visible from the start");
    let graph = VisibilityGraph::new(&grid, s.radius).unwrap();
    let path = graph.shortest_path(s.start, s.goal).unwrap().expect("A is solvable");
    let straight = (s.goal - s.start).norm();
    let ratio = path.length / straight;
    assert!(ratio >= 1.5, "optimal {} / straight {straight} = {ratio}", path.length);
    let crossed = doors_crossed(&path, &load_doors("scenario_a.doors.toml"));
    assert!(crossed.len() >= 3, "doors crossed: {crossed:?}");
}

#[test]
fn scenario_b_long_clear_straight_line() {
    let s = load_scenario("scenario_b.toml");
    let grid = load_map(&s.map);
    assert_eq!(grid, load_map(&maps_dir().join("scenario_a.png")), "B shares A's building");
    let straight = (s.goal - s.start).norm();
    assert!(straight >= 6.0 * 50.0, "B straight line {straight} < 6λ");
    let gap = clearance(&grid, s.start, s.goal, 10);
    assert!(gap >= s.radius + 1.0, "B clearance {gap} < r + 1");
    let path = optimal_path(&grid, s.radius, s.start, s.goal).unwrap().unwrap();
    assert_eq!(path.waypoints.len(), 2, "B's optimum is the straight line");
    // No first λ-step from the goal can cross an interior wall (unseen at the
    // start): within λ = 50 of the goal only the building's outer wall, with
    // nothing beyond it, is occupied.
    let outer = |c: usize, r: usize| c < 4 || r < 4 || c >= grid.width() - 4 || r >= grid.height() - 4;
    for r in 0..grid.height() {
        for c in 0..grid.width() {
            if grid.is_blocked(c, r) && !outer(c, r) {
                let d = segment_square_distance(s.goal, s.goal, c as i64, r as i64).sqrt();
                assert!(d > 50.0, "interior cell ({c}, {r}) is {d} from B's goal");
            }
        }
    }
}

#[test]
fn corridor_people_corridor_is_the_only_way_and_people_stay_in_free_space() {
    let s = load_scenario("corridor_people.toml");
    let mut grid = load_map(&s.map);
    let path = optimal_path(&grid, s.radius, s.start, s.goal).unwrap().expect("solvable");
    assert!(path.length >= (s.goal - s.start).norm() - 1e-9);
    assert_eq!(s.movers.len(), 5);
    for (radius, points) in &s.movers {
        assert!((5.0..=8.0).contains(radius));
        for w in points.windows(2) {
            let gap = clearance(&grid, w[0], w[1], 12);
            assert!(gap > *radius, "mover leg {:?} -> {:?} clears walls by {gap} only", w[0], w[1]);
        }
    }
    // Block the corridor's middle: the goal becomes unreachable.
    for row in 130..190 {
        grid.set_state(320, row, indoorsim_core::CellState::Occupied);
    }
    assert_eq!(optimal_path(&grid, s.radius, s.start, s.goal).unwrap(), None);
}

#[test]
fn real_arena2_pair_is_the_highest_scen_bucket_its_robot_can_solve() {
    let s = load_scenario("real_arena2.toml");
    assert!(s.map.ends_with("tests/data/real/movingai/arena2.map"));
    let grid = load_map(&movingai_dir().join("arena2.map"));
    let rows = load_scen(&movingai_dir().join("arena2.map.scen"));
    let &(bucket, _, _, scen_length) =
        rows.iter().find(|(_, a, b, _)| *a == s.start && *b == s.goal).expect("the pair is a .scen row");
    assert_eq!(bucket, 83);

    // Cross-check at r = 0: the any-angle optimum is never longer than the
    // 8-connected one.
    let point = VisibilityGraph::new(&grid, 0.0).unwrap();
    let any_angle = point.shortest_path(s.start, s.goal).unwrap().expect("reachable");
    assert!(any_angle.length <= scen_length + 1e-6, "{} > {scen_length}", any_angle.length);

    // At the scenario's radius the pair is reachable, and no row of a higher
    // bucket is: they all end behind the 1-cell gap at (35-36, 98).
    assert!(s.radius > 0.0);
    let robot = VisibilityGraph::new(&grid, s.radius).unwrap();
    assert!(robot.shortest_path(s.start, s.goal).unwrap().is_some());
    let higher: Vec<_> = rows.iter().filter(|row| row.0 > bucket).collect();
    assert_eq!(higher.len(), 70);
    for (b, start, goal, _) in higher {
        assert_eq!(robot.shortest_path(*start, *goal).unwrap(), None, "bucket {b}: {start} -> {goal}");
        assert!(point.shortest_path(*start, *goal).unwrap().is_some(), "solvable at r = 0");
    }
}

#[test]
fn real_small_house_pair_is_reachable_across_rooms() {
    let s = load_scenario("real_small_house.toml");
    assert!(s.map.ends_with("tests/data/real/aws_small_house/map.yaml"));
    let grid = load_map(&s.map);
    let graph = VisibilityGraph::new(&grid, s.radius).unwrap();
    let path = graph.shortest_path(s.start, s.goal).unwrap().expect("house pair reachable");
    // Not a straight shot: it bends around furniture and wall ends of three rooms.
    assert!(path.waypoints.len() >= 4, "{path:?}");
    assert!(path.length >= (s.goal - s.start).norm());
    assert!(!graph.is_visible(s.start, s.goal));
}

/// The two cluttered buildings of the realistic-robot checks: reachable at
/// their radius, and neither pair in line of sight (shelving in between).
#[test]
fn real_warehouse_and_depot_pairs_are_reachable_around_the_shelving() {
    for (file, map, min_waypoints) in [
        ("real_warehouse.toml", "tests/data/real/nav2_warehouse/warehouse.yaml", 4),
        ("real_depot.toml", "tests/data/real/nav2_depot/depot.yaml", 3),
    ] {
        let s = load_scenario(file);
        assert!(s.map.ends_with(map), "{file}: {}", s.map.display());
        let grid = load_map(&s.map);
        let graph = VisibilityGraph::new(&grid, s.radius).unwrap();
        let path = graph.shortest_path(s.start, s.goal).unwrap().expect("pair reachable");
        assert!(path.waypoints.len() >= min_waypoints, "{file}: {path:?}");
        assert!(path.length > (s.goal - s.start).norm(), "{file}");
        assert!(!graph.is_visible(s.start, s.goal), "{file}");
    }
}
