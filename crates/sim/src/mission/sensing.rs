//! Sensing while moving (SPEC §13, `[sensor] rate_hz`): when scans fall due
//! during a motion command.
//!
//! The seed mode senses only at its fixed moments (after each travel, after
//! a turn when movers exist, every `sense_every` cells). With a rate the
//! robot also senses every `1 / rate_hz` simulated seconds while it turns or
//! travels: a [`ScanClock`] restarts at every scan, and a motion command
//! that would run past the next due time is cut there, so the scan is taken
//! at the exact pose of that instant. The mission then re-evaluates the §6
//! trigger on the rest of the segment and, when it is blocked, stops where
//! it is and replans (a *stop*, counted in the `stops` metric).

use indoorsim_core::Real;

/// When the next scan of sensing while moving falls due, in simulated
/// seconds.
///
/// ```
/// use indoorsim_sim::mission::sensing::ScanClock;
/// let mut clock = ScanClock::new(10.0);
/// clock.scanned(2.0);
/// assert_eq!(clock.cut_s(2.0, 2.05), None); // the motion ends before the scan
/// assert_eq!(clock.cut_s(2.0, 3.0), Some(2.1)); // cut where the scan falls due
/// assert!(clock.is_due(2.1) && !clock.is_due(2.05));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanClock {
    /// `1 / rate_hz`, seconds.
    period_s: Real,
    /// Simulated time at which the next scan falls due, seconds.
    due_s: Real,
}

impl ScanClock {
    /// A clock for `rate_hz` scans per simulated second (finite and > 0, as
    /// the scenario bounds guarantee); the first scan is due at time 0.
    pub fn new(rate_hz: Real) -> Self {
        Self { period_s: 1.0 / rate_hz, due_s: 0.0 }
    }

    /// Restarts the period after a scan taken at `time_s` (of any kind: the
    /// seed mode's scans count too).
    pub fn scanned(&mut self, time_s: Real) {
        self.due_s = time_s + self.period_s;
    }

    /// Whether a scan is due at `time_s`.
    pub fn is_due(&self, time_s: Real) -> bool {
        time_s >= self.due_s
    }

    /// How far a robot travelling at `speed` (cells/s) from `time_s` gets
    /// before the next scan falls due, cells (0 when it is due already; the
    /// mission senses before it travels, so it never travels then).
    pub fn distance_until_due(&self, time_s: Real, speed: Real) -> Real {
        (self.due_s - time_s).max(0.0) * speed
    }

    /// Where to cut a motion command running from `start_s` to `end_s`: the
    /// due time when it falls strictly inside, else `None` (run it whole).
    pub fn cut_s(&self, start_s: Real, end_s: Real) -> Option<Real> {
        (start_s < self.due_s && self.due_s < end_s).then_some(self.due_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_cuts_only_inside_a_motion_and_restarts_at_each_scan() {
        let mut clock = ScanClock::new(4.0);
        assert!(clock.is_due(0.0), "the first scan is due at once");
        clock.scanned(1.0);
        assert_eq!(clock.cut_s(1.0, 1.25), None, "ending exactly at the due time is not a cut");
        assert_eq!(clock.cut_s(1.0, 2.0), Some(1.25));
        assert_eq!(clock.cut_s(1.25, 2.0), None, "a motion starting when the scan is due is not cut (sense first)");
        clock.scanned(1.1);
        assert_eq!(clock.cut_s(1.1, 2.0), Some(1.35));
        assert!(!clock.is_due(1.3) && clock.is_due(1.35));
        assert!((clock.distance_until_due(1.1, 20.0) - 5.0).abs() < 1e-12);
        assert_eq!(clock.distance_until_due(2.0, 20.0), 0.0);
    }
}

#[cfg(test)]
mod hidden_corner {
    use indoorsim_core::kinematics::DiffDrive;
    use indoorsim_core::sensor::{RangeSensor, SensorModel};
    use indoorsim_core::{CollisionWith, OccupancyGrid, Point, Vector, World};
    use indoorsim_planners::collision::CheckerKind;
    use indoorsim_planners::{Budget, Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use crate::{Mission, MissionConfig, Outcome, TraceObserver};

    /// Straight to the goal when that is free, else through the first free
    /// via point beside the midpoint (a deterministic test double).
    #[derive(Debug)]
    struct Detour;

    impl Planner for Detour {
        fn name(&self) -> &'static str {
            "detour"
        }

        fn info(&self) -> PlannerInfo {
            PlannerInfo { name: "detour", summary: "straight, else one via point", reference: "", params: Vec::new() }
        }

        fn plan(&mut self, req: &PlanRequest<'_>, _rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
            let (a, b) = (req.start, req.goal);
            let plan = |route| Ok(Plan { route, stats: PlanStats::default(), tree: None });
            if req.checker.segment_free(a, b) {
                return plan(vec![a, b]);
            }
            let d = (b - a).normalize();
            let normal = Vector::new(-d.y, d.x);
            for k in 1..40 {
                for side in [-1.0, 1.0] {
                    let via = a + (b - a) * 0.5 + normal * (side * f64::from(k) * 0.5);
                    if req.checker.segment_free(a, via) && req.checker.segment_free(via, b) {
                        return plan(vec![a, via, b]);
                    }
                }
            }
            Err(PlanError::BudgetExhausted { samples: 0 })
        }
    }

    /// Runs the mission of the fixture with sensing rate `rate_hz`.
    fn mission(rate_hz: Option<f64>) -> (Outcome, u64, Vec<Point>) {
        // Two cells beside a straight 45-cell route at 3°: (43, 14) hides
        // most of (47, 14), whose visible rest falls between two 1° beams
        // from the start (the conservative planning checker still finds the
        // straight route free). The robot's disc (radius 1) clips it. Found
        // by a search over random clutter beside random routes.
        let mut grid = OccupancyGrid::new_free(80, 80);
        for (x, y) in [(43, 14), (47, 14)] {
            grid.cells_mut()[y * 80 + x] = 1;
        }
        let world = World::from_grid(grid);
        let sensor = RangeSensor::new(world.grid(), 150.0, SensorModel::Beams).unwrap();
        let config = MissionConfig {
            robot_radius: 1.0,
            drive: DiffDrive::new(10.0, 20.0, std::f64::consts::FRAC_PI_2).unwrap(),
            sense_every: 0.0,
            sense_rate_hz: rate_hz,
            sensor_noise: indoorsim_core::sensor::SensorNoise::OFF,
            range: 50.0,
            goal_tolerance: 1.0,
            budget: Budget::DEFAULT,
            max_steps: 10_000,
            max_time_s: 3600.0,
            checker: CheckerKind::default(),
            record_trees: false,
            local_map: indoorsim_core::LocalMapModel::Hits,
            motion: crate::MotionModel::TurnAndTravel,
            actuator_noise: indoorsim_core::kinematics::noise::ActuatorNoise::OFF,
            waypoint_tolerance: 1.0,
        };
        let start = Point::new(10.9, 11.2);
        let goal = start + Vector::new(3f64.to_radians().cos(), 3f64.to_radians().sin()) * 45.0;
        let rng = ChaCha8Rng::seed_from_u64(0);
        let mut m = Mission::new(&world, &sensor, &config, start, goal, Box::new(Detour), rng).unwrap();
        let mut trace = TraceObserver::new();
        let outcome = m.run(&mut trace);
        let stops = trace.trace().stops.iter().map(|s| Point::new(s.x, s.y)).collect();
        (outcome, m.tally().stops, stops)
    }

    #[test]
    fn issue_14_a_partly_hidden_corner_is_hit_in_seed_mode_and_avoided_at_10_hz() {
        let (seed_mode, _, _) = mission(None);
        assert_eq!(seed_mode, Outcome::Collision(CollisionWith::Static), "the fixture must catch the seed mode");
        let (moving, stops, at) = mission(Some(10.0));
        assert_eq!(moving, Outcome::Reached);
        assert!(stops >= 1 && at.len() as u64 == stops, "{stops} stops at {at:?}");
        // It stopped short of the hider (x = 43) and the hidden cell (x = 47).
        assert!(at.iter().all(|p| p.x < 40.0), "{at:?}");
    }
}

#[cfg(test)]
mod seed_mode {
    use crate::{PreparedScenario, TraceObserver};

    #[test]
    fn issue_14_sense_every_chunks_alone_record_no_stops() {
        // The corridor with people senses every 10 cells of travel (seed
        // mode): chunk ends are no stops, so its traces carry no `stops`.
        let prepared = PreparedScenario::load_builtin("corridor-people").unwrap();
        assert!(prepared.config().sense_every > 0.0 && prepared.config().sense_rate_hz.is_none());
        for seed in 0..20 {
            let mut trace = TraceObserver::new();
            let record = prepared.run(&crate::PlannerChoice::named("rrt-connect"), 0, seed, &mut trace).unwrap();
            assert_eq!(record.stops, None);
            assert!(trace.trace().stops.is_empty(), "seed {seed}");
        }
    }
}
