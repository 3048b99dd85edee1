//! Missions end to end on the built-in scenarios (SPEC §6–8, §12): the
//! acceptance figures of the mission-simulator issue, over 100 seeds.

use crate::util::untimed;
use indoorsim_core::Occupancy as _;
use indoorsim_planners::planner_names;
use indoorsim_sim::{
    MissionEvent, MissionObserver, NoObserver, PlannerChoice, PreparedScenario, RunMetrics, RunStatus, run_seed,
};

const RUNS: u64 = 100;

fn bench(scenario: &PreparedScenario, planner: &str, runs: u64) -> Vec<RunMetrics> {
    let choice = PlannerChoice::named(planner);
    (0..runs).map(|i| scenario.run(&choice, i, run_seed(0, i), &mut NoObserver).unwrap()).collect()
}

fn mean(records: &[RunMetrics], metric: impl Fn(&RunMetrics) -> f64) -> f64 {
    records.iter().map(metric).sum::<f64>() / records.len() as f64
}

#[test]
fn scenarios_a_and_b_every_planner_always_reaches_the_goal_without_collision() {
    for name in ["A", "B"] {
        let scenario = PreparedScenario::load(name).unwrap();
        for planner in planner_names() {
            let records = bench(&scenario, planner, RUNS);
            for r in &records {
                assert_eq!(r.status, RunStatus::Reached, "{name} {planner} run {}: {r:?}", r.run_index);
                assert_eq!(r.collisions, 0);
                let ratio = r.optimality_ratio.expect("A and B have an optimal path");
                assert!(ratio >= 1.0 - 1e-9, "{name} {planner} run {}: optimality ratio {ratio} < 1", r.run_index);
            }
            if name == "A" {
                assert!(mean(&records, |r| r.plans as f64) > 1.0, "{planner} never replanned on A");
            }
        }
    }
}

#[test]
fn scenario_b_straight_route_planners_stay_near_the_straight_line() {
    let scenario = PreparedScenario::load("B").unwrap();
    let ratio = |records: &[RunMetrics]| mean(records, |r| r.distance_ratio);
    let connect_records = bench(&scenario, "rrt-connect", RUNS);
    let rrt = ratio(&bench(&scenario, "rrt", RUNS));
    let (rrt_star, connect) = (ratio(&bench(&scenario, "rrt-star", RUNS)), ratio(&connect_records));
    assert!(rrt <= 1.40, "rrt distance ratio {rrt}");
    assert!(connect <= 1.15, "rrt-connect distance ratio {connect}");
    assert!(rrt_star <= 1.40 && rrt_star <= rrt, "rrt-star {rrt_star} vs rrt {rrt}");
    assert!(ratio(&bench(&scenario, "rrt-dynamic", RUNS)) <= 1.40);
    let connect_plans = mean(&connect_records, |r| r.plans as f64);
    assert!(connect_plans <= 1.05, "rrt-connect plans {connect_plans}");
}

#[test]
fn scenario_a_rrt_shortcut_travels_within_1_5x_of_rrt_star_and_records_its_name() {
    let scenario = PreparedScenario::load("A").unwrap();
    let shortcut = bench(&scenario, "rrt+shortcut", RUNS);
    for r in &shortcut {
        assert_eq!(r.status, RunStatus::Reached, "rrt+shortcut run {}: {r:?}", r.run_index);
        assert_eq!(r.collisions, 0);
        assert_eq!(r.planner, "rrt+shortcut");
    }
    let (shortcut, rrt_star) =
        (mean(&shortcut, |r| r.distance_ratio), mean(&bench(&scenario, "rrt-star", RUNS), |r| r.distance_ratio));
    assert!(shortcut <= 1.5 * rrt_star, "rrt+shortcut distance ratio {shortcut} vs rrt-star {rrt_star}");
}

/// Records the routes a mission plans and the local map when each was planned.
#[derive(Default)]
struct RouteLog {
    routes: Vec<Vec<indoorsim_core::Point>>,
}

impl MissionObserver for RouteLog {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        if let MissionEvent::Planned { plan, .. } = event {
            self.routes.push(plan.route.clone());
        }
    }
}

#[test]
fn scenario_a_first_route_crosses_an_unseen_wall_and_is_replanned() {
    let scenario = PreparedScenario::load("A").unwrap();
    let grid = scenario.world().grid();
    let truth = indoorsim_planners::collision::BruteForceChecker::new(grid.clone(), 0.0);
    let mut log = RouteLog::default();
    let record = scenario.run(&PlannerChoice::named("rrt"), 0, run_seed(0, 0), &mut log).unwrap();
    assert_eq!(record.status, RunStatus::Reached);
    assert!(log.routes.len() >= 2, "no replan");
    let first = &log.routes[0];
    let crosses = first.windows(2).any(|w| {
        use indoorsim_planners::collision::CollisionChecker;
        !truth.segment_free(w[0], w[1])
    });
    assert!(crosses, "the first route of A should run through walls the robot has not seen yet");
    assert!(grid.width() >= 600, "scenario A is a floor plan");
}

/// [`untimed`] of every record.
fn untimed_runs(runs: &[RunMetrics]) -> Vec<RunMetrics> {
    runs.iter().cloned().map(untimed).collect()
}

#[test]
fn same_seed_gives_the_same_record_apart_from_time_fields() {
    let scenario = PreparedScenario::load("A").unwrap();
    for planner in planner_names() {
        let choice = PlannerChoice::named(*planner);
        let a = untimed(scenario.run(&choice, 3, run_seed(0, 3), &mut NoObserver).unwrap());
        let b = untimed(scenario.run(&choice, 3, run_seed(0, 3), &mut NoObserver).unwrap());
        assert_eq!(a, b);
    }
}

/// Counts the local map's hits at each plan.
#[derive(Default)]
struct HitsAtPlans {
    hits_now: usize,
    at_plans: Vec<usize>,
}

impl MissionObserver for HitsAtPlans {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        match event {
            MissionEvent::Sensed { local_map, .. } => self.hits_now = local_map.hit_count(),
            MissionEvent::Planned { .. } | MissionEvent::PlanFailed { .. } => self.at_plans.push(self.hits_now),
            _ => {}
        }
    }
}

#[test]
fn static_scenario_replans_only_after_the_local_map_changed() {
    let scenario = PreparedScenario::load("A").unwrap();
    for planner in planner_names() {
        for i in 0..10 {
            let mut log = HitsAtPlans::default();
            scenario.run(&PlannerChoice::named(*planner), i, run_seed(0, i), &mut log).unwrap();
            for pair in log.at_plans.windows(2) {
                assert!(pair[1] > pair[0], "{planner} run {i}: replanned on an unchanged local map {:?}", log.at_plans);
            }
        }
    }
}

#[test]
fn corridor_people_rrt_dynamic_avoids_people_that_static_planners_hit() {
    let scenario = PreparedScenario::load("corridor-people").unwrap();
    let dynamic = bench(&scenario, "rrt-dynamic", RUNS);
    let success = dynamic.iter().filter(|r| r.status == RunStatus::Reached).count();
    let collided = dynamic.iter().filter(|r| r.collisions > 0).count();
    assert!(success >= 90, "rrt-dynamic reached the goal in {success} of {RUNS} runs");
    assert!(collided <= 2, "rrt-dynamic collided in {collided} of {RUNS} runs");
    let rrt = bench(&scenario, "rrt", RUNS);
    let rrt_collided = rrt.iter().filter(|r| r.status == RunStatus::Collision).count();
    assert!(rrt_collided >= 20, "rrt collided in only {rrt_collided} of {RUNS} runs: the scenario tests nothing");
}

#[test]
fn issue_4_route_point_under_the_robot_does_not_loop_to_the_step_limit() {
    // Seeds 4 and 6 of rrt on the corridor once turned in place forever
    // toward a route point the robot already stood on.
    let scenario = PreparedScenario::load("corridor-people").unwrap();
    for i in [4, 6] {
        let record = scenario.run(&PlannerChoice::named("rrt"), i, run_seed(0, i), &mut NoObserver).unwrap();
        assert_ne!(record.status, RunStatus::StepLimit, "run {i}: {record:?}");
    }
}

#[test]
fn real_map_scenarios_every_planner_reaches_the_goal_over_30_seeds() {
    for (file, metres) in [
        ("real_small_house.toml", true),
        ("real_arena2.toml", false),
        ("real_warehouse.toml", true),
        ("real_depot.toml", true),
    ] {
        let path = format!("{}/maps/{file}", env!("CARGO_MANIFEST_DIR"));
        let scenario = PreparedScenario::load(&path).unwrap();
        for planner in planner_names() {
            let records = bench(&scenario, planner, 30);
            let reached = records.iter().filter(|r| r.status == RunStatus::Reached).count();
            assert!(reached * 100 >= 95 * records.len(), "{file} {planner}: {reached} of 30 reached");
            for r in &records {
                assert_eq!(r.collisions, 0, "{file} {planner} run {}: {r:?}", r.run_index);
                assert_eq!(r.distance_m.is_some(), metres, "only the ROS map reports metres");
            }
        }
    }
}

/// Issue 16: the grid planners reach the goal without collision on A and
/// B (their searches draw nothing from the seed, so a few runs stand for
/// the 100 of the release bench the README reports), with the same records
/// on 1 and 2 threads; D\* Lite's missions on A are A\*'s, control point for
/// control point (it repairs the kept search to A\*'s canonical route).
#[test]
fn grid_planners_reach_the_goal_on_a_and_b_and_d_star_lite_drives_a_star_s_routes() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, run_bench};
    let (a, b) = (PreparedScenario::load("A").unwrap(), PreparedScenario::load("B").unwrap());
    let planners = indoorsim_planners::grid_planner_names();
    let spec = BenchSpec {
        scenarios: vec![&a, &b],
        planners: planners.iter().map(|n| BenchPlanner::Registry(PlannerChoice::named(*n))).collect(),
        runs: 3,
        base_seed: 0,
    };
    let one = run_bench(&spec, &BenchOptions::new(1)).unwrap();
    let two = run_bench(&spec, &BenchOptions::new(2)).unwrap();
    assert_eq!(untimed_runs(&one.output.runs), untimed_runs(&two.output.runs));
    for r in &one.output.runs {
        assert_eq!(r.status, RunStatus::Reached, "{} {} run {}: {r:?}", r.scenario, r.planner, r.run_index);
        assert_eq!(r.collisions, 0);
        assert!(r.optimality_ratio.expect("A and B have an optimal path") >= 1.0 - 1e-9);
    }
    let on_a = |planner: &'static str| {
        one.output.runs.iter().filter(move |r| r.scenario == "A" && r.planner == planner).cloned()
    };
    for (astar, dstar) in on_a("a-star").zip(on_a("d-star-lite")) {
        assert!(astar.plans > 1, "A needs replans");
        let same = |r: &RunMetrics| (r.plans, r.control_points, r.distance, r.rotation_rad, r.mission_time_s);
        assert_eq!(same(&astar), same(&dstar), "run {}", astar.run_index);
    }
}

/// Issue 16: Informed RRT\* reaches the goal without collision on A and B,
/// with the same records on 1 and 2 threads, and drives shorter than RRT\*
/// on the same seeds (on average: it refines where shorter routes can be).
#[test]
fn informed_rrt_star_reaches_the_goal_on_a_and_b_and_drives_shorter_than_rrt_star() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, run_bench};
    let (a, b) = (PreparedScenario::load("A").unwrap(), PreparedScenario::load("B").unwrap());
    let spec = BenchSpec {
        scenarios: vec![&a, &b],
        planners: ["rrt-star", "informed-rrt-star"].map(|n| BenchPlanner::Registry(PlannerChoice::named(n))).into(),
        runs: 8,
        base_seed: 3,
    };
    let one = run_bench(&spec, &BenchOptions::new(1)).unwrap();
    let two = run_bench(&spec, &BenchOptions::new(2)).unwrap();
    let outcome = |runs: &[RunMetrics]| {
        runs.iter().map(|r| (r.status, r.plans, r.control_points, r.distance.to_bits())).collect::<Vec<_>>()
    };
    assert_eq!(outcome(&one.output.runs), outcome(&two.output.runs));
    for r in &one.output.runs {
        assert_eq!(
            (r.status, r.collisions),
            (RunStatus::Reached, 0),
            "{} {} run {}",
            r.scenario,
            r.planner,
            r.run_index
        );
    }
    for scenario in ["A", "B"] {
        let mean = |planner: &str| {
            let d: Vec<f64> = one
                .output
                .runs
                .iter()
                .filter(|r| r.scenario == scenario && r.planner == planner)
                .map(|r| r.distance)
                .collect();
            d.iter().sum::<f64>() / d.len() as f64
        };
        assert!(mean("informed-rrt-star") < mean("rrt-star"), "scenario {scenario}");
    }
}

/// Issue 16: BIT\* reaches the goal without collision on A and B in every
/// one of 100 seeds (run on 2 threads), and the first 10 of them give the
/// same records on 1 thread.
#[test]
fn bit_star_reaches_the_goal_on_a_and_b_over_100_seeds_with_the_same_records_on_1_and_2_threads() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, run_bench};
    let (a, b) = (PreparedScenario::load("A").unwrap(), PreparedScenario::load("B").unwrap());
    let spec = |runs| BenchSpec {
        scenarios: vec![&a, &b],
        planners: vec![BenchPlanner::Registry(PlannerChoice::named("bit-star"))],
        runs,
        base_seed: 0,
    };
    let all = run_bench(&spec(RUNS), &BenchOptions::new(2)).unwrap();
    for r in &all.output.runs {
        assert_eq!((r.status, r.collisions), (RunStatus::Reached, 0), "{} run {}: {r:?}", r.scenario, r.run_index);
        assert!(r.optimality_ratio.expect("A and B have an optimal path") >= 1.0 - 1e-9);
    }
    assert_eq!(all.output.runs.len() as u64, 2 * RUNS);
    let first = run_bench(&spec(10), &BenchOptions::new(1)).unwrap();
    let head: Vec<RunMetrics> = all.output.runs.iter().filter(|r| r.run_index < 10).cloned().collect();
    assert_eq!(untimed_runs(&first.output.runs), untimed_runs(&head));
}

/// Issue 14: sensing while moving at 10 Hz with sensor noise (σ = 0.5
/// cell, 1 % dropouts) gives the same records on 1 and 2 threads, never
/// collides with a wall on A and B, and reports its stops; without the
/// options the records carry no `stops`.
#[test]
fn issue_14_sensing_while_moving_with_noise_is_deterministic_and_collision_free_on_a_and_b() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, run_bench};
    let realistic = |name: &str| {
        let seed_mode = PreparedScenario::load(name).unwrap();
        let mut scenario = seed_mode.scenario().clone();
        (scenario.sensor.rate_hz, scenario.sensor.range_sigma, scenario.sensor.dropout) = (Some(10.0), 0.5, 0.01);
        PreparedScenario::new(scenario, seed_mode.world().grid().clone()).unwrap()
    };
    let (a, b) = (realistic("A"), realistic("B"));
    let spec = BenchSpec {
        scenarios: vec![&a, &b],
        planners: ["rrt", "rrt-star", "rrt-connect", "rrt-dynamic"]
            .map(|n| BenchPlanner::Registry(PlannerChoice::named(n)))
            .into(),
        runs: 5,
        base_seed: 0,
    };
    let one = run_bench(&spec, &BenchOptions::new(1)).unwrap();
    let two = run_bench(&spec, &BenchOptions::new(2)).unwrap();
    assert_eq!(untimed_runs(&one.output.runs), untimed_runs(&two.output.runs));
    for r in &one.output.runs {
        assert_ne!(
            r.collision_with,
            Some(indoorsim_sim::CollisionKind::Static),
            "{} {} run {}",
            r.scenario,
            r.planner,
            r.run_index
        );
        assert!(r.stops.is_some(), "{r:?}");
    }
    let plain = PreparedScenario::load("B").unwrap().run(&PlannerChoice::named("rrt"), 0, 1, &mut NoObserver).unwrap();
    assert_eq!(plain.stops, None);
}

/// Issue 14: turn-while-travel (or turn-and-travel) with actuator noise,
/// sensing while moving and sensor noise gives the same records on 1 and
/// 2 threads on A and B.
#[test]
fn issue_14_turn_while_travel_with_actuator_noise_is_deterministic_on_one_and_two_threads() {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, MotionKind, run_bench};
    let noisy = |name: &str, motion: MotionKind| {
        let seed_mode = PreparedScenario::load(name).unwrap();
        let mut scenario = seed_mode.scenario().clone();
        (scenario.sensor.rate_hz, scenario.sensor.range_sigma, scenario.sensor.dropout) = (Some(10.0), 0.5, 0.01);
        scenario.motion.model = motion;
        (scenario.motion.turn_sigma, scenario.motion.travel_sigma, scenario.motion.heading_drift) = (0.02, 0.02, 0.001);
        PreparedScenario::new(scenario, seed_mode.world().grid().clone()).unwrap()
    };
    let (a, b) = (noisy("A", MotionKind::TurnWhileTravel), noisy("B", MotionKind::TurnAndTravel));
    let spec = BenchSpec {
        scenarios: vec![&a, &b],
        planners: ["rrt", "rrt-connect", "rrt-dynamic"].map(|n| BenchPlanner::Registry(PlannerChoice::named(n))).into(),
        runs: 4,
        base_seed: 0,
    };
    let one = run_bench(&spec, &BenchOptions::new(1)).unwrap();
    let two = run_bench(&spec, &BenchOptions::new(2)).unwrap();
    assert_eq!(untimed_runs(&one.output.runs), untimed_runs(&two.output.runs));
    for r in &one.output.runs {
        assert_eq!(r.curvature_mean.is_some(), r.scenario == "A", "{r:?}");
    }
}

/// Every driven (true, noisy) segment of a mission.
#[derive(Debug, Default)]
struct Driven(Vec<indoorsim_core::MotionSegment>);

impl MissionObserver for Driven {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        if let MissionEvent::Moved { segment } = event {
            self.0.push(**segment);
        }
    }
}

/// Issue 14: with actuator noise the judge judges the true motion: re-judged
/// segment by segment, a run's driven trajectory is clear everywhere except
/// where a collision is reported, and there it touches at the very end.
#[test]
fn issue_14_actuator_noise_collisions_are_confirmed_on_the_true_trajectory() {
    use indoorsim_sim::MotionKind;
    let mut collisions = 0;
    for motion in [MotionKind::TurnAndTravel, MotionKind::TurnWhileTravel] {
        let seed_mode = PreparedScenario::load("A").unwrap();
        let mut scenario = seed_mode.scenario().clone();
        scenario.motion.model = motion;
        (scenario.motion.turn_sigma, scenario.motion.travel_sigma, scenario.motion.heading_drift) = (0.1, 0.1, 0.02);
        let prepared = PreparedScenario::new(scenario, seed_mode.world().grid().clone()).unwrap();
        let judge = indoorsim_core::CollisionJudge::new(prepared.config().robot_radius).unwrap();
        let choice = PlannerChoice::named("rrt");
        for i in 0..12 {
            let mut driven = Driven::default();
            let record = prepared.run(&choice, i, run_seed(5, i), &mut driven).unwrap();
            let (last, before) = driven.0.split_last().unwrap();
            for s in before {
                assert_eq!(judge.first_collision(prepared.world(), s), None, "{motion:?} run {i}: {s:?}");
            }
            let end = judge.first_collision(prepared.world(), last);
            if record.status == RunStatus::Collision {
                collisions += 1;
                let hit = end.unwrap_or_else(|| panic!("{motion:?} run {i}: unconfirmed collision"));
                assert!((hit.time_s - last.end_s()).abs() < 1e-6, "{motion:?} run {i}: {hit:?} vs {last:?}");
            } else {
                assert_eq!(end, None, "{motion:?} run {i}");
            }
        }
    }
    eprintln!("{collisions} collisions confirmed");
}

/// Issue 14 acceptance, in brief: the realistic preset (sensing at 10 Hz,
/// range noise, dropouts, the log-odds map, actuator noise) drives every
/// planner of the source study to the goal without a static collision on
/// A, B and the two cluttered real buildings. The test runs 8 seeds of
/// each; the README's figures (30 seeds each, all reached) come from
/// `bench --preset realistic` in release mode.
#[test]
fn issue_14_the_realistic_robot_reaches_the_goal_on_a_b_the_warehouse_and_the_depot() {
    let maps = format!("{}/maps", env!("CARGO_MANIFEST_DIR"));
    let names = ["A".to_string(), "B".into(), format!("{maps}/real_warehouse.toml"), format!("{maps}/real_depot.toml")];
    for name in &names {
        let scenario = PreparedScenario::load_with_preset(name, Some(indoorsim_sim::Preset::Realistic)).unwrap();
        assert_eq!(scenario.scenario().sensor.rate_hz, Some(10.0));
        for planner in planner_names() {
            let records = bench(&scenario, planner, 8);
            for r in &records {
                assert_eq!(r.collisions, 0, "{name} {planner} run {}: {r:?}", r.run_index);
            }
            let reached = records.iter().filter(|r| r.status == RunStatus::Reached).count();
            assert!(reached >= 7, "{name} {planner}: {reached} of 8 reached");
        }
    }
}
