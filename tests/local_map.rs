//! The log-odds local map end to end (issue 14, SPEC §13 "Local map"):
//! phantoms from false hits carved away while the robot goes through,
//! `unknown = "blocked"` on scenario A, and the same records on 1 and 2
//! threads with every option of the map on.

use crate::util::{bench_runs, untimed};
use indoorsim_core::{CellState, LocalMapModel, Occupancy as _, OccupancyGrid, UnknownCells};
use indoorsim_sim::{
    CollisionKind, LocalMapKind, MissionEvent, MissionObserver, PlannerChoice, PreparedScenario, RunStatus, run_seed,
};

/// Built-in scenario `name` with a log-odds map, `unknown` cells, and
/// `edit` applied to the rest.
fn log_odds(name: &str, unknown: UnknownCells, edit: impl Fn(&mut indoorsim_sim::Scenario)) -> PreparedScenario {
    let seed_mode = PreparedScenario::load(name).unwrap();
    let mut scenario = seed_mode.scenario().clone();
    scenario.local_map.model = LocalMapKind::LogOdds;
    scenario.planner.unknown = unknown;
    edit(&mut scenario);
    PreparedScenario::new(scenario, seed_mode.world().grid().clone()).unwrap()
}

#[test]
fn issue_14_unknown_blocked_on_a_reaches_the_goal_in_95_of_100_seeds() {
    let a = log_odds("A", UnknownCells::Blocked, |_| {});
    assert_eq!(a.config().local_map, LocalMapModel::LogOdds { unknown: UnknownCells::Blocked });
    let runs = bench_runs(vec![&a], &["rrt-connect"], 100, 0, 2);
    let reached = runs.iter().filter(|r| r.status == RunStatus::Reached).count();
    assert!(reached >= 95, "{reached} of 100 reached");
    assert!(runs.iter().all(|r| r.collision_with != Some(CollisionKind::Static)));
}

#[test]
fn issue_14_log_odds_with_noise_and_rate_gives_the_same_records_on_1_and_2_threads() {
    let realistic = |s: &mut indoorsim_sim::Scenario| {
        (s.sensor.rate_hz, s.sensor.range_sigma, s.sensor.dropout, s.sensor.false_hit) = (Some(10.0), 0.5, 0.01, 0.002);
    };
    let a = log_odds("A", UnknownCells::Blocked, realistic);
    let b = log_odds("B", UnknownCells::Free, realistic);
    let planners = ["rrt-connect", "d-star-lite", "rrt-dynamic"];
    let one = bench_runs(vec![&a, &b], &planners, 3, 0, 1);
    let two = bench_runs(vec![&a, &b], &planners, 3, 0, 2);
    assert_eq!(one.into_iter().map(untimed).collect::<Vec<_>>(), two.into_iter().map(untimed).collect::<Vec<_>>());
}

/// A walled 200 × 40 hall split by a wall at x = 100..103 with one door
/// (rows 17..=23): at robot radius 3 only row 20 of the door is free, so a
/// single phantom cell in the door blocks every route.
fn hall_with_door(model: &str) -> PreparedScenario {
    let (w, h) = (200, 40);
    let mut grid = OccupancyGrid::new_free(w, h);
    for r in 0..h {
        for c in 0..w {
            let wall = (100..103).contains(&c) && !(17..=23).contains(&r);
            if r == 0 || c == 0 || r == h - 1 || c == w - 1 || wall {
                grid.cells_mut()[r * w + c] = 1;
            }
        }
    }
    let text = format!(
        "map = \"hall.png\"\nstart = [10.5, 20.5]\ngoal = [190.5, 20.5]\n[robot]\nradius = 3.0\n\
         [sensor]\nrate_hz = 10.0\nfalse_hit = 0.02\n[local_map]\nmodel = \"{model}\"\n"
    );
    let scenario = indoorsim_sim::ScenarioFile::parse(&text, "hall.toml").unwrap().resolve(None).unwrap();
    PreparedScenario::new(scenario, grid).unwrap()
}

/// Phantoms (occupied cells that are free in the ground truth) on the
/// straight route's band (rows 17..=23, where one blocks row 20 at radius
/// 3): whether the map ever held one, and how many the last map holds.
struct RoutePhantoms<'a> {
    truth: &'a OccupancyGrid,
    seen: bool,
    now: usize,
}

impl MissionObserver for RoutePhantoms<'_> {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        if let MissionEvent::Sensed { local_map, .. } = event {
            let occupied = |c, r| match local_map.knowledge() {
                Some(known) => known.state(c, r) == CellState::Occupied,
                None => local_map.raw().is_blocked(c, r),
            };
            let band = (1..199).flat_map(|c| (17..=23).map(move |r| (c, r)));
            self.now = band.filter(|&(c, r)| !self.truth.is_blocked(c, r) && occupied(c, r)).count();
            self.seen |= self.now > 0;
        }
    }
}

/// False hits (2 % of the readings) put phantoms on the route. The hits
/// map keeps them all until no route is left; the log-odds map carves each
/// away with the next beams across it (the band ends with at most two, off
/// the robot's way), and the robot goes through every time.
#[test]
fn issue_14_phantoms_on_the_route_are_carved_away_and_the_robot_goes_through() {
    let choice = PlannerChoice::named("a-star");
    for (model, must_reach) in [("log_odds", true), ("hits", false)] {
        let hall = hall_with_door(model);
        let (mut reached, mut blocked_at_times) = (0, 0);
        for i in 0..20 {
            let mut phantoms = RoutePhantoms { truth: hall.world().grid(), seen: false, now: 0 };
            let record = hall.run(&choice, i, run_seed(0, i), &mut phantoms).unwrap();
            assert_ne!(record.collision_with, Some(CollisionKind::Static), "{model} run {i}");
            reached += usize::from(record.status == RunStatus::Reached);
            blocked_at_times += usize::from(phantoms.seen);
            if model == "log_odds" {
                assert!(phantoms.now <= 2, "run {i}: {} phantoms left on the route", phantoms.now);
            }
        }
        assert!(blocked_at_times > 0, "{model}: no phantom on the route in 20 runs");
        if must_reach {
            assert_eq!(reached, 20, "{model}");
        } else {
            assert!(reached <= 5, "{model}: {reached} of 20 reached through the phantoms");
        }
    }
}
