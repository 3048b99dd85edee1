//! People (issue 15): scenario keys, a mission among people walking across
//! the robot's route, collisions with people, replay by seed.

use crate::util::{bench_runs, untimed};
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
        assert_eq!(untimed(a.clone()), untimed(b), "seed {seed} does not replay");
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
    use indoorsim_sim::RunMetrics;
    let prepared = hall(CROSSING);
    let runs = |threads| -> Vec<RunMetrics> {
        bench_runs(vec![&prepared], &["rrt", "rrt-dynamic"], 6, 15, threads).into_iter().map(untimed).collect()
    };
    let one = runs(1);
    assert_eq!(one, runs(2));
    assert!(one.iter().all(|r| r.personal_space_time_s.is_some()), "social metrics with people");
}

/// The runs of `planners` on built-in `name`, `runs` each from base seed 0
/// (as `indoorsim bench --scenario NAME --runs RUNS`), on 2 threads.
fn bench_builtin(name: &str, planners: &[&str], runs: u64) -> Vec<indoorsim_sim::RunMetrics> {
    bench_runs(vec![&PreparedScenario::load_builtin(name).unwrap()], planners, runs, 0, 2)
}

#[test]
fn issue_15_lobby_crowd_rrt_dynamic_copes_where_rrt_collides() {
    let runs = bench_builtin("lobby-crowd", &["rrt", "rrt-dynamic"], 100);
    let of = |name: &str| runs.iter().filter(move |r| r.planner == name).collect::<Vec<_>>();
    let (rrt, dynamic) = (of("rrt"), of("rrt-dynamic"));
    assert_eq!((rrt.len(), dynamic.len()), (100, 100));
    let count = |rs: &[&indoorsim_sim::RunMetrics], status| rs.iter().filter(|r| r.status == status).count();
    let reached = count(&dynamic, RunStatus::Reached);
    assert!(reached >= 85, "rrt-dynamic reached the goal in {reached} of 100");
    let dynamic_hits = count(&dynamic, RunStatus::Collision);
    assert!(dynamic_hits <= 5, "rrt-dynamic collided in {dynamic_hits} of 100");
    let rrt_hits = count(&rrt, RunStatus::Collision);
    assert!(rrt_hits >= 20, "rrt collided in only {rrt_hits} of 100: the scenario tests nothing");
    assert!(
        rrt.iter()
            .chain(&dynamic)
            .all(|r| r.status != RunStatus::Collision || r.collision_with == Some(CollisionKind::Person))
    );
    // Paired by seed (run index): rrt-dynamic spends less time in people's personal space.
    let differences: Vec<f64> = rrt
        .iter()
        .zip(&dynamic)
        .map(|(a, b)| {
            assert_eq!(a.seed, b.seed, "pairs share the seed");
            b.personal_space_time_s.unwrap() - a.personal_space_time_s.unwrap()
        })
        .collect();
    let mean = differences.iter().sum::<f64>() / differences.len() as f64;
    assert!(mean < 0.0, "mean paired difference of personal_space_time_s {mean} s");
    // Over all pairs RRT's early collisions cut its time short; over the pairs
    // where both reached the goal the paired test (`indoorsim compare`:
    // Wilcoxon signed-rank) finds rrt-dynamic's time lower, significantly.
    use indoorsim_sim::compare::{CompareMetric, CompareSpec, compare_runs};
    let spec = CompareSpec {
        baseline: Some("rrt".into()),
        metrics: vec![CompareMetric::from_key("personal_space_time_s").unwrap()],
        ..CompareSpec::default()
    };
    let report = compare_runs(&runs, &spec).unwrap();
    let [personal] = report.comparisons.as_slice() else { panic!("one comparison: {report:?}") };
    assert!(personal.n >= 20, "{} pairs where both reached the goal", personal.n);
    let median = personal.difference.unwrap();
    assert!(median < 0.0 && personal.p_value < 0.05, "median paired difference {median} s, p {}", personal.p_value);
    // Every mission among people lasts over a minute of simulated time unless it ends early.
    assert!(dynamic.iter().filter(|r| r.status == RunStatus::Reached).all(|r| r.mission_time_s >= 60.0));
}

#[test]
fn issue_15_lobby_crowd_holds_15_to_25_people_and_replays() {
    use indoorsim_core::people::Crowd;
    use rand::SeedableRng;
    let prepared = PreparedScenario::load_builtin("lobby-crowd").unwrap();
    let people = prepared.world().people().expect("lobby-crowd has people");
    assert_eq!((people.persons().len(), people.flows().len()), (0, 3));
    let mut counts = Vec::new();
    let mut first = None;
    for seed in 0..5u64 {
        let mut crowd = Crowd::new(people, None, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
        for step in 0..1200 {
            if step % 10 == 0 {
                counts.push(crowd.len());
            }
            crowd.step(None);
        }
        let mut states = Vec::new();
        crowd.movers_at(crowd.time_s(), &mut states);
        let mut again = Crowd::new(people, None, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
        (0..1200).for_each(|_| again.step(None));
        let mut replayed = Vec::new();
        again.movers_at(again.time_s(), &mut replayed);
        assert_eq!(states, replayed, "seed {seed}: the flows replay");
        first.get_or_insert(states);
    }
    counts.sort_unstable();
    let median = counts[counts.len() / 2];
    let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
    assert!((15..=25).contains(&median) && (15.0..=25.0).contains(&mean), "median {median}, mean {mean}");
    assert!(counts[counts.len() / 20] >= 10 && counts[counts.len() * 19 / 20] <= 30, "{counts:?}");
}

#[test]
fn issue_15_lobby_crowd_records_are_identical_on_1_and_2_threads() {
    use indoorsim_sim::RunMetrics;
    let prepared = PreparedScenario::load_builtin("lobby-crowd").unwrap();
    let runs = |threads| -> Vec<RunMetrics> {
        bench_runs(vec![&prepared], &["rrt-connect", "rrt-dynamic"], 6, 15, threads).into_iter().map(untimed).collect()
    };
    let one = runs(1);
    assert_eq!(one, runs(2));
    // Replay by seed: run i alone gives its bench record.
    let alone = prepared.run(&PlannerChoice::named("rrt-dynamic"), 2, one[8].seed, &mut NoObserver).unwrap();
    assert_eq!(untimed(alone), one[8]);
}

#[test]
fn issue_15_office_people_walk_between_the_rooms_of_scenario_a() {
    use indoorsim_core::Occupancy;
    use indoorsim_core::people::Crowd;
    use rand::SeedableRng;
    let prepared = PreparedScenario::load_builtin("office-people").unwrap();
    let a = PreparedScenario::load_builtin("A").unwrap();
    assert_eq!(prepared.world().grid(), a.world().grid(), "scenario A's building");
    assert_eq!((prepared.scenario().start, prepared.scenario().goal), (a.scenario().start, a.scenario().goal));
    let people = prepared.world().people().unwrap();
    assert_eq!(people.persons().len(), 8);
    // Two minutes of walking: nobody's centre ever enters a wall.
    let grid = prepared.world().grid();
    let mut crowd = Crowd::new(people, None, &mut rand_chacha::ChaCha8Rng::seed_from_u64(3));
    let mut states = Vec::new();
    for _ in 0..2400 {
        crowd.step(None);
        states.clear();
        crowd.movers_at(crowd.time_s(), &mut states);
        assert_eq!(states.len(), 8);
        for s in &states {
            assert!(!grid.is_blocked(s.center.x as usize, s.center.y as usize), "a person in a wall at {:?}", s.center);
        }
    }
    let runs = bench_builtin("office-people", &["rrt-dynamic"], 20);
    let reached = runs.iter().filter(|r| r.status == RunStatus::Reached).count();
    assert!(reached >= 14, "rrt-dynamic reached the goal in {reached} of 20");
}
