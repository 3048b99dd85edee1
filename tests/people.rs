//! People (issue 15): scenario keys, a mission among people walking across
//! the robot's route, collisions with people, replay by seed.

use indoorsim_core::OccupancyGrid;
use indoorsim_core::people::{DesiredSpeed, WalkMode};
use indoorsim_sim::{CollisionKind, NoObserver, PlannerChoice, PreparedScenario, RunStatus, ScenarioFile};

/// A walled 160 × 60 hall; people walk up and down across the robot's
/// straight route from x = 10 to x = 150.
fn hall(people: &str) -> PreparedScenario {
    let (w, h) = (160, 60);
    let mut grid = OccupancyGrid::new_free(w, h);
    for r in 0..h {
        for c in 0..w {
            if r == 0 || c == 0 || r == h - 1 || c == w - 1 {
                grid.cells_mut()[r * w + c] = 1;
            }
        }
    }
    let text =
        format!("map = \"hall.png\"\nstart = [10.5, 30.5]\ngoal = [150.5, 30.5]\n[robot]\nradius = 3.0\n{people}");
    let scenario = ScenarioFile::parse(&text, "hall.toml").unwrap().resolve(None).unwrap();
    PreparedScenario::new(scenario, grid).unwrap()
}

const CROSSING: &str = "
[[people]]
path = [[60.5, 5.5], [60.5, 54.5]]
mode = \"ping-pong\"
speed = \"random\"

[[people]]
path = [[100.5, 54.5], [100.5, 5.5]]
mode = \"ping-pong\"
ignores_robot = true
";

#[test]
fn people_keys_resolve_with_the_cell_defaults() {
    let prepared = hall(CROSSING);
    let people = &prepared.scenario().people;
    assert_eq!(people.len(), 2);
    assert_eq!((people[0].radius, people[0].speed, people[0].mode), (3.0, DesiredSpeed::Random, WalkMode::PingPong));
    assert_eq!((people[1].speed, people[1].ignores_robot), (DesiredSpeed::Fixed(15.0), true));
    assert_eq!(prepared.scenario().sensor.sense_every, 10.0, "people sense like movers");
    let again = ScenarioFile::parse(&prepared.scenario().to_toml(), "hall.toml").unwrap().resolve(None).unwrap();
    assert_eq!(again.people, *people, "the rendering reads back");
}

#[test]
fn people_keys_with_bad_values_name_the_field() {
    for (table, expected) in [
        ("[[people]]\npath = [[5.5, 5.5]]\nspeed = \"fast\"\n", "people[0].speed"),
        ("[[people]]\npath = [[5.5, 5.5]]\nradius = -1.0\n", "people[0].radius"),
        ("[[people]]\npath = []\n", "people[0].path"),
        ("[[people]]\npath = [[5.5, 5.5]]\nspeed_m = 1.0\n", "people[0].speed_m"),
        ("[[people]]\npath = [[5.5, 5.5]]\nmode = \"wander\"\n", "mode"),
    ] {
        let text = format!("map = \"m.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n{table}");
        let err = ScenarioFile::parse(&text, "s.toml").and_then(|f| f.resolve(None)).unwrap_err().to_string();
        assert!(err.contains(expected), "{table}: {err}");
    }
}

#[test]
fn missions_among_people_replay_by_seed_and_see_the_people() {
    let prepared = hall(CROSSING);
    let choice = PlannerChoice::named("rrt-dynamic");
    for seed in 0..5 {
        let a = prepared.run(&choice, 0, seed, &mut NoObserver).unwrap();
        let b = prepared.run(&choice, 0, seed, &mut NoObserver).unwrap();
        let mask = |r: &indoorsim_sim::RunMetrics| {
            let mut r = r.clone();
            (r.planning_time_s, r.map_update_time_s, r.wall_time_s) = (0.0, 0.0, 0.0);
            r
        };
        assert_eq!(mask(&a), mask(&b), "seed {seed} does not replay");
        assert!(a.collision_with != Some(CollisionKind::Mover), "people are not scripted movers");
    }
}

#[test]
fn people_who_ignore_the_robot_walk_into_it_and_the_record_says_person() {
    // Four people pacing along the robot's route at twice its speed, blind
    // to it: a static-disc planner gets hit in some runs, and every hit is a
    // person.
    let person = |y: f64| {
        format!(
            "[[people]]\npath = [[140.5, {y}], [20.5, {y}]]\nmode = \"ping-pong\"\nignores_robot = true\nspeed = 40.0\n"
        )
    };
    let prepared = hall(&[24.5, 28.5, 32.5, 36.5].map(person).concat());
    let records: Vec<_> =
        (0..20).map(|seed| prepared.run(&PlannerChoice::named("rrt"), 0, seed, &mut NoObserver).unwrap()).collect();
    let hits: Vec<_> = records.iter().filter(|r| r.status == RunStatus::Collision).collect();
    assert!(!hits.is_empty(), "nobody was hit");
    assert!(hits.iter().all(|r| r.collision_with == Some(CollisionKind::Person)), "{hits:?}");
    let touching = |r: &&indoorsim_sim::RunMetrics| r.min_person_distance.flatten().is_some_and(|d| d < 1e-9);
    assert!(hits.iter().all(touching), "contact means distance 0: {hits:?}");
}

#[test]
fn records_among_people_are_identical_on_1_and_2_threads() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, RunMetrics, run_bench};
    let prepared = hall(CROSSING);
    let spec = BenchSpec {
        scenarios: vec![&prepared],
        planners: ["rrt", "rrt-dynamic"].map(|n| BenchPlanner::Registry(PlannerChoice::named(n))).into(),
        runs: 6,
        base_seed: 15,
    };
    let mask = |r: &RunMetrics| {
        let mut r = r.clone();
        (r.planning_time_s, r.map_update_time_s, r.wall_time_s) = (0.0, 0.0, 0.0);
        r
    };
    let runs = |threads| -> Vec<RunMetrics> {
        run_bench(&spec, &BenchOptions::new(threads)).unwrap().output.runs.iter().map(mask).collect()
    };
    let one = runs(1);
    assert_eq!(one, runs(2));
    assert!(one.iter().all(|r| r.personal_space_time_s.is_some()), "social metrics with people");
}
