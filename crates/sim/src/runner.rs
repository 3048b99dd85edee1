//! From a scenario to run records: load the map once, prepare the world,
//! the sensor and the optimal-path yardstick, then run missions.

use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

use indoorsim_core::grid::image::decode_image_bytes;
use indoorsim_core::grid::load::LoadOptions;
use indoorsim_core::kinematics::DiffDrive;
use indoorsim_core::kinematics::noise::ActuatorNoise;
use indoorsim_core::kinematics::pursuit::PurePursuit;
use indoorsim_core::sensor::{RangeSensor, SensorNoise};
use indoorsim_core::{LocalMap, MovingObstacle, OccupancyGrid, Real, World};
use indoorsim_planners::collision::CheckerKind;
use indoorsim_planners::{Budget, Planner, PlannerConfig};

use crate::error::SimError;
use crate::metrics::RunMetrics;
use crate::mission::{Mission, MissionConfig, MotionModel};
use crate::observer::MissionObserver;
use crate::optimal::cached_optimal_length;
use crate::path_metrics::{ClearanceField, TravelRecorder, path_metrics};
use crate::scenario::{BUILTIN_MAP_PREFIX, MotionKind, PlannerSpec, Preset, Scenario, ScenarioFile, builtin_scenarios};
use crate::seed::{StreamId, stream_rng};

/// A planner by name plus `KEY=VALUE` parameter overrides (applied after
/// the scenario's own planner parameters), as a face receives them. Resolve
/// it once into a typed [`PlannerConfig`] ([`PlannerChoice::resolve`]) and
/// build planners from that.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlannerChoice {
    /// Registry name (`rrt`, `rrt-star`, …).
    pub name: String,
    /// Overrides in order, e.g. `("refine_samples", "0")`.
    pub params: Vec<(String, String)>,
    /// The sweep variant's label (`rrt[range=25]`) when this choice is one
    /// point of a parameter sweep ([`crate::selection::planner_choices`]).
    pub variant: Option<String>,
}

impl PlannerChoice {
    /// The planner `name` with no overrides.
    pub fn named(name: impl Into<String>) -> Self {
        Self { name: name.into(), params: Vec::new(), variant: None }
    }

    /// The typed configuration outside a scenario (`plan`): the registry's
    /// defaults, then the overrides, each parsed once. An unknown planner or
    /// override key, or a bad value, is an error.
    pub fn config(&self) -> Result<PlannerConfig, SimError> {
        Ok(PlannerConfig::new(&self.name)?.with_overrides(&self.params)?)
    }

    /// The typed configuration: the registry's defaults, then the
    /// scenario's `[planner]` parameters applied to the planners that have
    /// them (`goal_bias`: all but RRT-Connect; `refine_samples`: RRT* and
    /// RRT-Dynamic), then the overrides, each parsed once. An unknown
    /// planner or override key, or a bad value, is an error.
    ///
    /// ```
    /// use indoorsim_sim::{DEFAULTS, PlannerChoice};
    /// let mut choice = PlannerChoice::named("rrt-star");
    /// choice.params.push(("refine_samples".into(), "0".into()));
    /// let config = choice.resolve(&DEFAULTS.planner).unwrap();
    /// assert_eq!(config.describe()[1].value, "0");
    /// choice.params.push(("refine".into(), "0".into()));
    /// assert!(choice.resolve(&DEFAULTS.planner).is_err());
    /// ```
    pub fn resolve(&self, spec: &PlannerSpec) -> Result<PlannerConfig, SimError> {
        let mut config = PlannerConfig::new(&self.name)?;
        config.set_goal_bias(spec.goal_bias)?;
        config.set_refine_samples(spec.refine_samples);
        Ok(config.with_overrides(&self.params)?)
    }
}

/// A scenario ready to run missions on: the resolved scenario, the ground
/// truth, the prepared sensor, the mission configuration and the optimal
/// path length on the global map (for `optimality_ratio`).
#[derive(Debug)]
pub struct PreparedScenario {
    scenario: Scenario,
    world: World,
    sensor: RangeSensor,
    config: MissionConfig,
    /// Computed on first use (through the process-wide cache).
    optimal_length: OnceLock<Option<Real>>,
    /// Whether runs measure the path metrics (off by default).
    path_metrics: bool,
    /// The ground truth indexed for clearance, built on first use.
    clearance: OnceLock<ClearanceField>,
}

impl PreparedScenario {
    /// Loads a built-in scenario by name (`A`, `B`, …) or, when `name` ends in
    /// `.toml` or names an existing file, a scenario file.
    pub fn load(name: &str) -> Result<Self, SimError> {
        Self::load_with_preset(name, None)
    }

    /// [`PreparedScenario::load`] with `preset`, when given, imposed on the
    /// scenario ([`ScenarioFile::set_preset`]: the keys the file leaves
    /// unset take the preset's values).
    pub fn load_with_preset(name: &str, preset: Option<Preset>) -> Result<Self, SimError> {
        let path = Path::new(name);
        if name.ends_with(".toml") || path.is_file() {
            Self::load_file_with_preset(path, preset)
        } else {
            Self::load_builtin_with_preset(name, preset)
        }
    }

    /// Prepares the scenario file at `path` on its map (the map path is
    /// relative to the file; `builtin:NAME` is the embedded map of the
    /// built-in scenario `NAME`, see [`crate::Scenario::to_portable_toml`]).
    pub fn load_file(path: &Path) -> Result<Self, SimError> {
        Self::load_file_with_preset(path, None)
    }

    /// [`PreparedScenario::load_file`] with `preset`, when given, imposed.
    pub fn load_file_with_preset(path: &Path, preset: Option<Preset>) -> Result<Self, SimError> {
        let mut file = ScenarioFile::load(path)?;
        if let Some(preset) = preset {
            file.set_preset(preset);
        }
        let grid = match file.config().map.get_ref().strip_prefix(BUILTIN_MAP_PREFIX) {
            Some(name) => {
                let builtin = builtin_scenarios().get(name)?;
                let label = format!("{BUILTIN_MAP_PREFIX}{}/{}", builtin.name(), builtin.map_file());
                decode_image_bytes(builtin.map_bytes(), label, &LoadOptions::default())?
            }
            None => indoorsim_core::load(file.map_path())?,
        };
        let scenario = file.resolve(grid.georef().map(|g| g.resolution))?;
        Self::new(scenario, grid)
    }

    /// Prepares the built-in scenario `name` (see [`builtin_scenarios`]) on its map.
    pub fn load_builtin(name: &str) -> Result<Self, SimError> {
        Self::load_builtin_with_preset(name, None)
    }

    /// [`PreparedScenario::load_builtin`] with `preset`, when given, imposed.
    pub fn load_builtin_with_preset(name: &str, preset: Option<Preset>) -> Result<Self, SimError> {
        let builtin = builtin_scenarios().get(name)?;
        let mut file = builtin.parse()?;
        if let Some(preset) = preset {
            file.set_preset(preset);
        }
        let label = format!("{BUILTIN_MAP_PREFIX}{}/{}", builtin.name(), builtin.map_file());
        let grid = decode_image_bytes(builtin.map_bytes(), label, &LoadOptions::default())?;
        let scenario = file.resolve(grid.georef().map(|g| g.resolution))?;
        Self::new(scenario, grid)
    }

    /// Prepares `scenario` on its loaded map: checks start and goal against
    /// the global map (footprint included), builds movers and sensor (the
    /// optimal-path yardstick waits for [`PreparedScenario::optimal_length`]).
    pub fn new(scenario: Scenario, grid: OccupancyGrid) -> Result<Self, SimError> {
        scenario.check_bounds()?;
        scenario.check_placement(&grid)?;
        let sensor = RangeSensor::new(&grid, scenario.sensor.max_range, scenario.sensor.model)?;
        let movers = scenario
            .movers
            .iter()
            .enumerate()
            .map(|(id, spec)| {
                MovingObstacle::new(id, spec.shape, spec.path.clone(), spec.speed, spec.mode)?.with_phase(spec.phase)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let resolution = grid.georef().map(|g| g.resolution);
        // The walls are indexed for people only where there are any.
        let people = (!scenario.people.is_empty() || !scenario.flows.is_empty())
            .then(|| {
                indoorsim_core::people::People::new(&grid, scenario.people.clone(), resolution, movers.len())?
                    .with_flows(&grid, scenario.flows.clone())
            })
            .transpose()?;
        let robot = &scenario.robot;
        let config = MissionConfig {
            robot_radius: robot.radius,
            drive: DiffDrive::new(robot.track_width, robot.speed, robot.angular_speed)?,
            sense_every: scenario.sensor.sense_every,
            sense_rate_hz: scenario.sensor.rate_hz,
            sensor_noise: SensorNoise::new(
                scenario.sensor.range_sigma,
                scenario.sensor.dropout,
                scenario.sensor.false_hit,
            )?,
            range: scenario.planner.range,
            goal_tolerance: scenario.goal_tolerance,
            budget: Budget { max_samples: scenario.planner.max_samples, max_time_s: scenario.planner.max_time_s },
            max_steps: scenario.limits.max_steps,
            max_time_s: scenario.limits.max_time_s,
            checker: CheckerKind::default(),
            record_trees: false,
            local_map: scenario.local_map_model(),
            motion: motion_model(&scenario),
            actuator_noise: ActuatorNoise::new(
                scenario.motion.turn_sigma,
                scenario.motion.travel_sigma,
                scenario.motion.heading_drift,
            )?,
            waypoint_tolerance: scenario.motion.waypoint_tolerance,
        };
        Ok(Self {
            scenario,
            world: match people {
                Some(people) => World::new(grid, movers).with_people(people),
                None => World::new(grid, movers),
            },
            sensor,
            config,
            optimal_length: OnceLock::new(),
            path_metrics: false,
            clearance: OnceLock::new(),
        })
    }

    /// The resolved scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The ground truth.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The mission configuration derived from the scenario.
    pub fn config(&self) -> &MissionConfig {
        &self.config
    }

    /// Mutable mission configuration (checker kind, tree recording).
    pub fn config_mut(&mut self) -> &mut MissionConfig {
        &mut self.config
    }

    /// Exact any-angle optimum on the inflated global map, cells (`None`
    /// when the goal is unreachable on the global map). Computed on the first
    /// call, once per map digest and pair in the process
    /// ([`cached_optimal_length`]); preparing a scenario does not compute it.
    pub fn optimal_length(&self) -> Option<Real> {
        *self.optimal_length.get_or_init(|| {
            let s = &self.scenario;
            cached_optimal_length(self.world.grid(), s.robot.radius, s.start, s.goal)
        })
    }

    /// Turns the path metrics (`clearance_min`, `clearance_mean`,
    /// `path_irregularity`; [`crate::path_metrics`]) of every later run on or
    /// off. Off by default: records then carry none of these keys.
    pub fn set_path_metrics(&mut self, on: bool) {
        self.path_metrics = on;
    }

    /// Whether runs measure the path metrics.
    pub fn path_metrics(&self) -> bool {
        self.path_metrics
    }

    /// The typed configuration of `choice` on this scenario
    /// ([`PlannerChoice::resolve`] with the scenario's `[planner]` table):
    /// resolve it once, then run missions with [`PreparedScenario::run_config`].
    pub fn planner_config(&self, choice: &PlannerChoice) -> Result<PlannerConfig, SimError> {
        choice.resolve(&self.scenario.planner)
    }

    /// A fresh planner of `choice` on this scenario (resolved as
    /// [`PreparedScenario::planner_config`]).
    pub fn planner(&self, choice: &PlannerChoice) -> Result<Box<dyn Planner>, SimError> {
        Ok(self.planner_config(choice)?.build())
    }

    /// Runs one mission with `choice` and `seed` and returns its record.
    /// `observer` sees every transition (pass [`crate::NoObserver`]). Many
    /// missions: resolve once and use [`PreparedScenario::run_config`].
    pub fn run(
        &self,
        choice: &PlannerChoice,
        run_index: u64,
        seed: u64,
        observer: &mut dyn MissionObserver,
    ) -> Result<RunMetrics, SimError> {
        self.run_config(&self.planner_config(choice)?, run_index, seed, observer)
    }

    /// Runs one mission with a fresh planner of `config` and `seed`.
    pub fn run_config(
        &self,
        config: &PlannerConfig,
        run_index: u64,
        seed: u64,
        observer: &mut dyn MissionObserver,
    ) -> Result<RunMetrics, SimError> {
        Ok(self.run_planner(config.build(), config.name(), run_index, seed, observer)?.0)
    }

    /// Runs one mission with an already built `planner` (a custom one, say)
    /// recorded under `planner_name`; returns the record and the robot's
    /// final local map.
    pub fn run_planner(
        &self,
        planner: Box<dyn Planner>,
        planner_name: &str,
        run_index: u64,
        seed: u64,
        observer: &mut dyn MissionObserver,
    ) -> Result<(RunMetrics, LocalMap), SimError> {
        let started = Instant::now();
        let rng = stream_rng(seed, StreamId::Planner);
        let mut mission = Mission::new(
            &self.world,
            &self.sensor,
            &self.config,
            self.scenario.start,
            self.scenario.goal,
            planner,
            rng,
        )?;
        if !self.config.sensor_noise.is_off() {
            mission = mission.with_sensor_noise_rng(stream_rng(seed, StreamId::SensorNoise));
        }
        if !self.config.actuator_noise.is_off() {
            mission = mission.with_actuator_noise_rng(stream_rng(seed, StreamId::ActuatorNoise));
        }
        let mut recorder = TravelRecorder::new(observer);
        let outcome = if self.path_metrics { mission.run(&mut recorder) } else { mission.run(recorder.inner()) };
        let tally = mission.tally();
        let mut record = RunMetrics::new(&self.scenario.name, planner_name, run_index, seed);
        record.status = outcome.status();
        record.collision_with = outcome.collision_kind();
        record.collisions = u64::from(record.collision_with.is_some());
        record.plans = tally.plans;
        record.control_points = tally.control_points;
        record.distance = tally.distance;
        record.distance_ratio = tally.distance / self.scenario.straight_line_distance();
        record.optimality_ratio = self.optimal_length().filter(|l| *l > 0.0).map(|l| tally.distance / l);
        record.planning_time_s = tally.planning_time_s;
        record.map_update_time_s = tally.map_update_time_s;
        record.mission_time_s = mission.time_s();
        record.rotation_rad = tally.rotation_rad;
        record.tree_size = tally.tree_size;
        record.sensor_updates = tally.sensor_updates;
        record.distance_m = self.world.grid().georef().map(|g| tally.distance * g.resolution);
        record.stops = (self.config.sense_rate_hz.is_some() || self.config.motion.is_pursuit()).then_some(tally.stops);
        if self.path_metrics {
            let field = self.clearance.get_or_init(|| ClearanceField::new(self.world.grid()));
            let (start, radius) = (self.scenario.start, self.config.robot_radius);
            let path = path_metrics(field, start, recorder.travels(), radius, tally.rotation_rad, tally.distance);
            record.clearance_min = Some(path.clearance_min);
            record.clearance_mean = Some(path.clearance_mean);
            record.path_irregularity = Some(path.path_irregularity);
        }
        if let Some(social) = mission.social() {
            record.min_person_distance = Some(social.min_person_distance);
            record.personal_space_time_s = Some(social.personal_space_time_s);
            record.intimate_space_time_s = Some(social.intimate_space_time_s);
            record.min_time_to_collision_s = Some(social.min_time_to_collision_s);
        }
        if self.config.motion.is_pursuit() {
            record.curvature_mean = Some(if tally.distance > 0.0 { tally.rotation_rad / tally.distance } else { 0.0 });
        }
        record.wall_time_s = started.elapsed().as_secs_f64();
        Ok((record, mission.into_local_map()))
    }

    /// The prepared range sensor (for sensing outside a mission).
    pub fn sensor(&self) -> &RangeSensor {
        &self.sensor
    }
}

/// The mission's motion model from the scenario's `[robot]` motion keys.
fn motion_model(scenario: &Scenario) -> MotionModel {
    match scenario.motion.model {
        MotionKind::TurnAndTravel => MotionModel::TurnAndTravel,
        MotionKind::TurnWhileTravel => MotionModel::TurnWhileTravel(PurePursuit {
            lookahead: scenario.motion.lookahead_for(scenario.planner.range),
            control_hz: scenario.motion.control_hz,
        }),
    }
}

#[cfg(test)]
mod tests {
    use indoorsim_planners::{PlanError, PlannerParams, RrtParams, RrtStarParams};

    use super::*;
    use crate::DEFAULTS;

    #[test]
    fn resolve_applies_the_scenario_table_typed_then_the_overrides() {
        let spec = PlannerSpec { goal_bias: 0.2, refine_samples: 7, ..DEFAULTS.planner };
        let connect = PlannerChoice::named("rrt-connect").resolve(&spec).unwrap();
        assert_eq!(connect, PlannerConfig::new("rrt-connect").unwrap(), "RRT-Connect has neither parameter");
        let rrt = PlannerChoice::named("rrt").resolve(&spec).unwrap();
        assert_eq!(rrt.params(), &PlannerParams::Rrt(RrtParams { goal_bias: 0.2 }));
        let mut choice = PlannerChoice::named("rrt-star+shortcut");
        choice.params.push(("goal_bias".into(), "0.3".into()));
        let star = choice.resolve(&spec).unwrap();
        let expected = RrtStarParams { goal_bias: 0.3, refine_samples: 7, ..RrtStarParams::DEFAULT };
        assert_eq!(star.params(), &PlannerParams::RrtStar(expected));
        choice.params.push(("refine".into(), "1".into()));
        assert_eq!(
            choice.resolve(&spec),
            Err(SimError::from(PlanError::UnknownParameter {
                planner: "rrt-star+shortcut".into(),
                name: "refine".into()
            }))
        );
        let defaults = PlannerChoice::named("rrt-star").resolve(&DEFAULTS.planner).unwrap();
        assert_eq!(defaults, PlannerConfig::new("rrt-star").unwrap(), "the scenario defaults are the planners'");
    }

    #[test]
    fn issue_13_max_time_s_caps_the_plans_of_a_mission() {
        // A 40 × 40 map with a sealed 16 × 16 room around the start: the goal
        // outside is unreachable, and 10^7 samples take far longer than the cap.
        let mut grid = OccupancyGrid::new_free(40, 40);
        for i in 2..18 {
            for (x, y) in [(i, 2), (i, 17), (2, i), (17, i)] {
                grid.cells_mut()[y * 40 + x] = 1;
            }
        }
        let text = "map = \"m.png\"\nstart = [9.5, 9.5]\ngoal = [30.5, 30.5]\n\
                    [planner]\nmax_samples = 10000000\nmax_time_s = 0.05\n";
        let scenario = ScenarioFile::parse(text, "s.toml").unwrap().resolve(None).unwrap();
        let prepared = PreparedScenario::new(scenario, grid).unwrap();
        assert_eq!(prepared.config().budget.max_time_s, Some(0.05));
        #[derive(Debug, Default)]
        struct Failure(Option<PlanError>);
        impl MissionObserver for Failure {
            fn on_event(&mut self, event: &crate::MissionEvent<'_>) {
                if let crate::MissionEvent::PlanFailed { error, .. } = event {
                    self.0 = Some((*error).clone());
                }
            }
        }
        let mut failure = Failure::default();
        let record = prepared.run(&PlannerChoice::named("rrt"), 0, 1, &mut failure).unwrap();
        assert_eq!((record.status, record.plans), (crate::metrics::RunStatus::PlannerFailed, 1));
        assert!(
            matches!(failure.0, Some(PlanError::TimeLimit { max_time_s, .. }) if max_time_s == 0.05),
            "{failure:?}"
        );
    }

    #[test]
    fn optimal_length_waits_for_its_first_use() {
        let prepared = PreparedScenario::load_builtin("B").unwrap();
        assert!(prepared.optimal_length.get().is_none(), "preparing computed the optimum");
        let length = prepared.optimal_length().unwrap();
        assert!(prepared.optimal_length.get().is_some());
        let s = prepared.scenario();
        let direct = crate::optimal_path_length(prepared.world().grid(), s.robot.radius, s.start, s.goal);
        assert_eq!(Some(length), direct.unwrap());
    }
}
