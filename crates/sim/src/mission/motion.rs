//! Turn-while-travel (SPEC §13, `[robot] motion = "turn_while_travel"`):
//! the mission's route follower by pure pursuit
//! ([`indoorsim_core::kinematics::pursuit`]).
//!
//! Each call of the mission's travel state drives **one control step** (one
//! motion command, `1 / control_hz` simulated seconds of constant wheel
//! speeds, an exact arc):
//!
//! 1. The carrot is `lookahead` cells along the route ahead of the robot;
//!    the pursuit law gives the step (an arc, or an in-place turn when the
//!    carrot is more than 90° off the heading).
//! 2. **Check before driving**: the step is judged on the local map — the
//!    robot's exact disc along the arc against the known occupied cells
//!    (the same closed-square rules as the ground-truth judge) and the
//!    tracked movers (predicted at constant velocity when the planner
//!    predicts movers, else standing, as the §6 trigger treats them). If it
//!    is blocked the robot stops where it is (a `stop`) and replans.
//! 3. After a stop the robot first *recovers*: it turns in place to face
//!    the new route's next point and drives straight at it, checking each
//!    step with the planner's own checker — the one the new route was found
//!    free on — so a stop is always followed by progress (no stop–replan
//!    loop at one pose). Pursuit resumes once that point is reached.
//! 4. The step is driven (with actuator noise when on) and judged exactly
//!    against the ground truth.
//! 5. Route points the robot came within `waypoint_tolerance` of, or passed
//!    (the route segment nearest the robot, among those starting within
//!    `2L` of path ahead, lies beyond them), count as reached. The goal
//!    counts only within the tolerance.
//! 6. The robot senses after reaching a route point (the seed mode's "after
//!    every travel"), after `sense_every` cells since the last scan, and —
//!    with `[sensor] rate_hz` — at the first step boundary at or after a
//!    scan falls due (scans happen between steps, never inside one).

use indoorsim_core::collision_judge::arc::{first_body_contact, first_static_contact_arc};
use indoorsim_core::kinematics::pursuit::PurePursuit;
use indoorsim_core::kinematics::{DiffDrive, MotionSegment};
use indoorsim_core::{Point, Real};

use super::{Mission, MissionState, footprint_segment_free};
use crate::observer::{MissionEvent, MissionObserver};

/// How the robot follows its route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionModel {
    /// Turn in place toward the next route point, then drive straight to it
    /// (SPEC §3, the seed mode).
    TurnAndTravel,
    /// Pure pursuit with exact arcs per control step (SPEC §13).
    TurnWhileTravel(PurePursuit),
}

impl MotionModel {
    /// Whether this is turn-while-travel.
    pub fn is_pursuit(&self) -> bool {
        matches!(self, MotionModel::TurnWhileTravel(_))
    }
}

/// The follower's state between control steps.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Follow {
    /// After a stop: face the next route point and drive straight at it.
    recovering: bool,
    /// Cells driven since the last scan.
    since_scan: Real,
}

impl Follow {
    /// A scan was taken.
    pub(super) fn scanned(&mut self) {
        self.since_scan = 0.0;
    }
}

impl Mission<'_> {
    /// One control step of turn-while-travel (see the module docs).
    pub(super) fn pursue(&mut self, pursuit: PurePursuit, observer: &mut dyn MissionObserver) -> MissionState {
        let Some(&target) = self.route.get(self.next) else {
            return MissionState::Evaluate;
        };
        let drive = self.config.drive;
        let step = if self.follow.recovering {
            aligned_step(&drive, pursuit, self.pose, target, self.time_s)
        } else {
            let carrot = pursuit.carrot(&self.route, self.next, self.pose.position());
            let is_goal = (carrot - self.goal).norm() == 0.0;
            pursuit.step(&drive, self.pose, carrot, is_goal, self.time_s)
        };
        let free = if self.follow.recovering {
            let end = step.end_pose().position();
            footprint_segment_free(&self.checker, self.pose.position(), end)
        } else {
            self.step_free(&step)
        };
        if !free {
            self.tally.stops += 1;
            observer.on_event(&MissionEvent::Stopped { time_s: self.time_s, position: self.pose.position() });
            self.follow.recovering = true;
            return MissionState::Plan;
        }
        if let Some(state) = self.execute(&step, observer) {
            return state;
        }
        self.follow.since_scan += step.distance();
        let position = self.pose.position();
        let passed = pursuit.passed(&self.route, self.next, position, self.config.waypoint_tolerance);
        for _ in 0..passed {
            self.tally.control_points += 1;
            observer.on_event(&MissionEvent::ControlPointReached { index: self.next });
            self.next += 1;
        }
        if passed > 0 {
            self.follow.recovering = false;
            return MissionState::Sense;
        }
        let every = self.config.sense_every;
        let scan_due = self.scan_clock.is_some_and(|clock| clock.is_due(self.time_s));
        if scan_due || (every > 0.0 && self.follow.since_scan >= every) {
            self.interrupted = true;
            return MissionState::Sense;
        }
        MissionState::Travel { target: self.route[self.next] }
    }

    /// Whether a control step is free on what the robot knows: its exact
    /// disc along the step against the local map's occupied cells, and
    /// against the tracked movers.
    fn step_free(&self, step: &MotionSegment) -> bool {
        let MotionSegment::Arc { start, speed, omega, start_s, duration_s } = *step else {
            return true;
        };
        let radius = self.config.robot_radius;
        if first_static_contact_arc(self.local.raw(), start, speed, omega, duration_s, radius).is_some() {
            return false;
        }
        let movers = self.checker.movers();
        if movers.is_empty() {
            return true;
        }
        let predicts = self.planner.predicts_movers();
        let observed = self.checker.t_observed();
        let bodies = movers.iter().enumerate().map(|(id, m)| {
            let velocity = if predicts { m.velocity } else { indoorsim_core::Vector::zeros() };
            (id, m.center, velocity, m.radius)
        });
        first_body_contact(step, radius, bodies, observed, start_s, start_s + duration_s).is_none()
    }
}

/// A recovery step: turn in place toward `target` until facing it, then
/// drive straight at it (at most one control step, never past it).
fn aligned_step(
    drive: &DiffDrive,
    pursuit: PurePursuit,
    pose: indoorsim_core::Pose,
    target: Point,
    start_s: Real,
) -> MotionSegment {
    let dt = 1.0 / pursuit.control_hz;
    let offset = target - pose.position();
    let distance = offset.norm();
    let alpha = if distance > 0.0 { indoorsim_core::wrap_angle(offset.y.atan2(offset.x) - pose.theta) } else { 0.0 };
    if alpha.abs() > 1e-9 {
        let omega = drive.angular_speed() * alpha.signum();
        let duration_s = dt.min(alpha.abs() / drive.angular_speed());
        return MotionSegment::Arc { start: pose, speed: 0.0, omega, start_s, duration_s };
    }
    let speed = drive.linear_speed();
    MotionSegment::Arc { start: pose, speed, omega: 0.0, start_s, duration_s: dt.min(distance / speed) }
}

#[cfg(test)]
mod tests {
    use indoorsim_core::kinematics::noise::ActuatorNoise;
    use indoorsim_core::kinematics::pursuit::PurePursuit;

    use super::MotionModel;
    use crate::{NoObserver, PlannerChoice, PreparedScenario, RunMetrics, RunStatus};

    /// B with `motion` (and actuator `noise`), rrt-connect, seeds `0..runs`.
    fn runs_on_b(motion: MotionModel, noise: ActuatorNoise, runs: u64) -> Vec<RunMetrics> {
        let mut prepared = PreparedScenario::load("B").unwrap();
        prepared.config_mut().motion = motion;
        prepared.config_mut().actuator_noise = noise;
        let choice = PlannerChoice::named("rrt-connect");
        (0..runs).map(|seed| prepared.run(&choice, seed, crate::run_seed(0, seed), &mut NoObserver).unwrap()).collect()
    }

    fn pursuit(lookahead: f64) -> MotionModel {
        MotionModel::TurnWhileTravel(PurePursuit { lookahead, control_hz: 20.0 })
    }

    fn mean(values: impl Iterator<Item = f64>) -> f64 {
        let v: Vec<f64> = values.collect();
        v.iter().sum::<f64>() / v.len() as f64
    }

    /// Issue 14 on B over 100 seeds with rrt-connect. Measured: turn-and-travel
    /// 346.8 cells, 2.22 rad; pursuit at L = λ/2 (the default) 343.2 cells but
    /// 2.81 rad (pure pursuit overshoots the heading at each of RRT-Connect's
    /// ~7 corners, 47 cells apart: the carrot cannot see past them); at
    /// L = λ 330.8 cells (−4.6 %) and 1.61 rad (it cuts the zigzags).
    #[test]
    fn issue_14_turn_while_travel_on_b_drives_as_far_turns_less_and_never_collides() {
        let seed_mode = runs_on_b(MotionModel::TurnAndTravel, ActuatorNoise::OFF, 100);
        assert!(seed_mode.iter().all(|r| r.curvature_mean.is_none() && r.stops.is_none()));
        let d0 = mean(seed_mode.iter().map(|r| r.distance));
        let r0 = mean(seed_mode.iter().map(|r| r.rotation_rad));
        for lookahead in [25.0, 50.0] {
            let pursuing = runs_on_b(pursuit(lookahead), ActuatorNoise::OFF, 100);
            assert!(pursuing.iter().all(|r| r.collisions == 0 && r.status == RunStatus::Reached), "L {lookahead}");
            assert!(pursuing.iter().all(|r| r.curvature_mean.is_some() && r.stops.is_some()));
            let d1 = mean(pursuing.iter().map(|r| r.distance));
            assert!((d1 - d0).abs() <= 0.05 * d0, "L {lookahead}: mean distance {d1} vs {d0}");
            if lookahead == 50.0 {
                let r1 = mean(pursuing.iter().map(|r| r.rotation_rad));
                assert!(r1 < r0, "rotation {r1} vs {r0}");
            }
        }
    }

    #[test]
    fn issue_14_a_noisy_mission_reaches_the_goal_within_the_waypoint_tolerance() {
        let noise = ActuatorNoise::new(0.02, 0.02, 0.001).unwrap();
        for motion in [MotionModel::TurnAndTravel, pursuit(25.0)] {
            let mut prepared = PreparedScenario::load("B").unwrap();
            prepared.config_mut().motion = motion;
            prepared.config_mut().actuator_noise = noise;
            let goal = prepared.scenario().goal;
            let tolerance = prepared.config().waypoint_tolerance;
            let choice = PlannerChoice::named("rrt-connect");
            for seed in 0..10 {
                let mut trace = crate::TraceObserver::new();
                let record = prepared.run(&choice, 0, seed, &mut trace).unwrap();
                assert_eq!(record.status, RunStatus::Reached, "{motion:?} seed {seed}");
                let last = trace.trace().poses.last().unwrap();
                let miss = ((last.x - goal.x).powi(2) + (last.y - goal.y).powi(2)).sqrt();
                assert!(miss <= tolerance && miss > 0.0, "{motion:?} seed {seed}: ended {miss} from the goal");
            }
        }
    }
}
