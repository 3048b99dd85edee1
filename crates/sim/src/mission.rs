//! The mission loop of SPEC §6 as an explicit state machine.
//!
//! 1. **Sense** with the range sensor, update the local map (static hits
//!    only) and the tracked movers (those seen in this scan).
//! 2. **Evaluate**: at the goal → done; no route → plan; the segment to the
//!    next control point is blocked on the local map (or meets a tracked
//!    mover) → replan from here; otherwise keep following.
//! 3. **Move**: turn in place toward the next control point, then travel
//!    straight to it (turn-and-travel), each one motion command judged for
//!    collisions against the ground truth; sense after every travel (and
//!    after a turn when movers exist, and every `sense_every` cells).
//! 4. Stop with an [`Outcome`].
//!
//! With sensing while moving (`[sensor] rate_hz`, SPEC §13, [`sensing`]) a
//! turn or travel is also cut wherever a periodic scan falls due; the scan
//! is taken at that exact pose and step 2 re-evaluates the rest of the
//! segment, so a blocked segment stops the robot where it is (a *stop*).
//!
//! [`Mission::step`] makes exactly one transition; [`Mission::run`] loops to
//! the end. Simulated time comes from the kinematics; wall time is measured
//! only around `plan()` (planning time) and around the local-map and checker
//! updates (map-update time).

pub mod motion;
pub mod sensing;

use std::time::Instant;

use indoorsim_core::kinematics::{DiffDrive, MotionSegment};
use indoorsim_core::people::{Body, Crowd};
use indoorsim_core::sensor::{HitKind, RangeSensor, Scan, SensorNoise};
use indoorsim_core::{
    CollisionJudge, CollisionWith, LocalMap, LocalMapModel, MoverState, Occupancy, Point, Pose, Real, World,
};
use indoorsim_planners::collision::{CheckerKind, CollisionChecker, MapChecker, TimedChecker, TrackedMover};
use indoorsim_planners::{Bounds, Budget, MotionLimits, PlanError, PlanRequest, Planner};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng as _;

use crate::error::SimError;
use crate::metrics::{CollisionKind, RunStatus};
use crate::observer::{MissionEvent, MissionObserver};
use indoorsim_core::kinematics::noise::ActuatorNoise;
pub use motion::MotionModel;
use sensing::ScanClock;

/// How close (cells) the robot must be to the goal to count as there. Routes
/// end exactly at the goal, so this only absorbs rounding.
const AT_GOAL_EPS: Real = 1e-9;

/// Headings closer than this (radians) need no turn.
const ALIGNED_EPS: Real = 1e-12;

/// Everything about a mission that is not the world, the planner or the seed.
#[derive(Debug, Clone)]
pub struct MissionConfig {
    /// Robot footprint radius, cells.
    pub robot_radius: Real,
    /// Differential-drive kinematics (track width, v, ω).
    pub drive: DiffDrive,
    /// Extra sensing every this many cells of travel; 0 = only after each
    /// travel command.
    pub sense_every: Real,
    /// Sensing while moving (SPEC §13): also scan every `1 / rate` simulated
    /// seconds during turns and travel; `None` = only at the seed mode's
    /// moments. See [`crate::mission::sensing`].
    pub sense_rate_hz: Option<Real>,
    /// Range-sensor noise (SPEC §13); drawn from the stream handed to
    /// [`Mission::with_sensor_noise_rng`].
    pub sensor_noise: SensorNoise,
    /// λ: maximum distance between route points, cells.
    pub range: Real,
    /// Distance within which planners try the goal edge, cells.
    pub goal_tolerance: Real,
    /// Samples per planner call.
    pub budget: Budget,
    /// Motion commands after which the mission ends with `step_limit`.
    pub max_steps: u64,
    /// Simulated seconds after which the mission ends with `step_limit`.
    pub max_time_s: Real,
    /// The static collision checker planners use.
    pub checker: CheckerKind,
    /// Whether planners record their trees (for pictures; costs time).
    pub record_trees: bool,
    /// The local map's model (SPEC §13 `[local_map] model`, with the
    /// `[planner] unknown` rule); [`LocalMapModel::Hits`] is the seed mode.
    pub local_map: LocalMapModel,
    /// How the robot follows a route (SPEC §13, [`motion`]): turn-and-travel
    /// (the seed) or turn-while-travel (pure pursuit, exact arcs).
    pub motion: MotionModel,
    /// Actuator noise (SPEC §13); drawn from the stream handed to
    /// [`Mission::with_actuator_noise_rng`].
    pub actuator_noise: ActuatorNoise,
    /// Distance within which a control point (and the goal) counts as
    /// reached, cells. Consulted only when the robot can miss a point (with
    /// actuator noise or turn-while-travel): the exact turn-and-travel robot
    /// lands on every point.
    pub waypoint_tolerance: Real,
}

/// How a mission ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The robot reached the goal.
    Reached,
    /// A planner call failed (no retry).
    PlannerFailed(PlanError),
    /// The robot touched an obstacle of the ground truth.
    Collision(CollisionWith),
    /// Too many motion commands or too much simulated time.
    StepLimit,
}

impl Outcome {
    /// The status a run record gives this outcome.
    pub fn status(&self) -> RunStatus {
        match self {
            Outcome::Reached => RunStatus::Reached,
            Outcome::PlannerFailed(_) => RunStatus::PlannerFailed,
            Outcome::Collision(_) => RunStatus::Collision,
            Outcome::StepLimit => RunStatus::StepLimit,
        }
    }

    /// What the robot collided with, for a collision.
    pub fn collision_kind(&self) -> Option<CollisionKind> {
        match self {
            Outcome::Collision(with) => Some(with.kind()),
            _ => None,
        }
    }
}

/// The state of the mission loop.
#[derive(Debug, Clone, PartialEq)]
pub enum MissionState {
    /// Take a scan and update the local map.
    Sense,
    /// Decide what to do next.
    Evaluate,
    /// Call the planner from the current position.
    Plan,
    /// Rotate in place toward `target`.
    Turn {
        /// The control point to face, cells.
        target: Point,
    },
    /// Drive straight toward `target` (the whole way, or `sense_every` cells).
    Travel {
        /// The control point to reach, cells.
        target: Point,
    },
    /// The mission is over.
    Done(Outcome),
}

/// Running totals of one mission (SPEC §7, §12 definitions).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MissionTally {
    /// Planner calls, including a failing one.
    pub plans: u64,
    /// Route points reached, excluding each route's start, including the goal.
    pub control_points: u64,
    /// Distance travelled, cells.
    pub distance: Real,
    /// Sum of absolute turn angles, radians.
    pub rotation_rad: Real,
    /// Tree vertices summed over all plans.
    pub tree_size: u64,
    /// Scans taken.
    pub sensor_updates: u64,
    /// Motion commands executed (turns and travels).
    pub motion_commands: u64,
    /// Wall time inside `plan()`, seconds.
    pub planning_time_s: Real,
    /// Wall time updating the local map and the checker, seconds.
    pub map_update_time_s: Real,
    /// With sensing while moving: replans begun where a motion command had
    /// been cut short (by a due scan or a `sense_every` chunk), i.e. the
    /// robot stopped mid-segment. Always 0 without a rate, so the seed
    /// mode's events and traces are unchanged.
    pub stops: u64,
}

/// One mission: a robot in a world, a planner, a seed.
pub struct Mission<'w> {
    world: &'w World,
    sensor: &'w RangeSensor,
    config: &'w MissionConfig,
    goal: Point,
    judge: CollisionJudge,
    planner: Box<dyn Planner>,
    rng: ChaCha8Rng,
    local: LocalMap,
    checker: MapChecker,
    scan: Scan,
    movers_now: Vec<MoverState>,
    /// The world's people in this mission (none without people).
    crowd: Option<Crowd<'w>>,
    pose: Pose,
    time_s: Real,
    route: Vec<Point>,
    next: usize,
    state: MissionState,
    tally: MissionTally,
    /// When sensing while moving takes its next scan (`None`: off).
    scan_clock: Option<ScanClock>,
    /// Whether the last motion command was cut short of its target while
    /// sensing while moving is on.
    interrupted: bool,
    /// The sensor-noise stream (SPEC §11: its own, so the planner's samples
    /// do not shift).
    noise_rng: Option<ChaCha8Rng>,
    /// The actuator-noise stream (`stream_rng(seed, ActuatorNoise)`).
    actuator_rng: Option<ChaCha8Rng>,
    /// Turn-while-travel: the follower's state ([`motion`]).
    follow: motion::Follow,
}

impl std::fmt::Debug for Mission<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mission")
            .field("planner", &self.planner.name())
            .field("pose", &self.pose)
            .field("time_s", &self.time_s)
            .field("state", &self.state)
            .field("tally", &self.tally)
            .finish_non_exhaustive()
    }
}

impl<'w> Mission<'w> {
    /// A mission from `start` (heading 0) to `goal` in `world`, sensing with
    /// `sensor` (prepared on the world's grid), planning with `planner`
    /// seeded by `rng`. Start and goal are expected to have been validated
    /// against the global map (see [`crate::Scenario::check_placement`]).
    pub fn new(
        world: &'w World,
        sensor: &'w RangeSensor,
        config: &'w MissionConfig,
        start: Point,
        goal: Point,
        mut planner: Box<dyn Planner>,
        rng: ChaCha8Rng,
    ) -> Result<Self, SimError> {
        let grid = world.grid();
        let mut local = LocalMap::with_model(grid.width(), grid.height(), config.robot_radius, config.local_map)?;
        // Planning may cross the start's and the goal's own cells while
        // they are unknown (the first scan carves the start's anyway).
        let cell = |p: Point| (p.x.max(0.0) as usize, p.y.max(0.0) as usize);
        local.allow_unknown(&[cell(start), cell(goal)]);
        let checker = MapChecker::for_empty_map(grid.width(), grid.height(), config.robot_radius, config.checker)?;
        planner.set_record_tree(config.record_trees);
        let start_body =
            Body { position: start, velocity: indoorsim_core::Vector::zeros(), radius: config.robot_radius };
        let crowd = world.people().map(|people| Crowd::new(people, Some(start_body), &mut people_stream(&rng)));
        Ok(Self {
            world,
            sensor,
            config,
            goal,
            judge: CollisionJudge::new(config.robot_radius)?,
            planner,
            rng,
            local,
            checker,
            scan: Scan::new(),
            movers_now: Vec::new(),
            crowd,
            pose: Pose::new(start.x, start.y, 0.0),
            time_s: 0.0,
            route: Vec::new(),
            next: 0,
            state: MissionState::Sense,
            tally: MissionTally::default(),
            scan_clock: config.sense_rate_hz.map(ScanClock::new),
            interrupted: false,
            noise_rng: None,
            actuator_rng: None,
            follow: motion::Follow::default(),
        })
    }

    /// Hands the mission its actuator-noise stream (`stream_rng(seed,
    /// ActuatorNoise)`); without it (or with [`ActuatorNoise::OFF`]) the
    /// drive is exact.
    pub fn with_actuator_noise_rng(mut self, rng: ChaCha8Rng) -> Self {
        self.actuator_rng = Some(rng);
        self
    }

    /// Hands the mission its sensor-noise stream (`stream_rng(seed,
    /// SensorNoise)`). The noise of `config.sensor_noise` is applied to
    /// every scan once the mission has this stream; without it (or with
    /// [`SensorNoise::OFF`]) the sensor is exact.
    pub fn with_sensor_noise_rng(mut self, rng: ChaCha8Rng) -> Self {
        self.noise_rng = Some(rng);
        self
    }

    /// The current state.
    pub fn state(&self) -> &MissionState {
        &self.state
    }

    /// The robot's pose (cells, radians).
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> Real {
        self.time_s
    }

    /// What the robot knows.
    pub fn local_map(&self) -> &LocalMap {
        &self.local
    }

    /// The route being followed (empty before the first plan).
    pub fn route(&self) -> &[Point] {
        &self.route
    }

    /// Ends the mission and keeps what the robot learnt.
    pub fn into_local_map(self) -> LocalMap {
        self.local
    }

    /// The running totals.
    pub fn tally(&self) -> &MissionTally {
        &self.tally
    }

    /// The outcome, once the mission is done.
    pub fn outcome(&self) -> Option<&Outcome> {
        match &self.state {
            MissionState::Done(outcome) => Some(outcome),
            _ => None,
        }
    }

    /// Runs the mission to its end and returns the outcome.
    pub fn run(&mut self, observer: &mut dyn MissionObserver) -> Outcome {
        loop {
            if let MissionState::Done(outcome) = self.step(observer) {
                return outcome.clone();
            }
        }
    }

    /// Makes exactly one transition and returns the new state.
    pub fn step(&mut self, observer: &mut dyn MissionObserver) -> &MissionState {
        let from = self.state.clone();
        let next = match from {
            MissionState::Sense => self.sense(observer),
            MissionState::Evaluate => self.evaluate(observer),
            MissionState::Plan => self.plan(observer),
            MissionState::Turn { target } => self.turn(target, observer),
            MissionState::Travel { target } => self.travel(target, observer),
            MissionState::Done(_) => from.clone(),
        };
        if let MissionState::Done(outcome) = &next
            && !matches!(from, MissionState::Done(_))
        {
            observer.on_event(&MissionEvent::Finished { outcome });
        }
        observer.on_transition(&from, &next);
        self.state = next;
        &self.state
    }

    fn sense(&mut self, observer: &mut dyn MissionObserver) -> MissionState {
        self.world.movers_at(self.time_s, &mut self.movers_now);
        if let Some(crowd) = &self.crowd {
            let scripted = self.movers_now.len();
            crowd.movers_at(self.time_s, &mut self.movers_now);
            observer.on_event(&MissionEvent::People { time_s: self.time_s, people: &self.movers_now[scripted..] });
        }
        self.sensor.sweep(self.pose, &self.movers_now, &mut self.scan);
        if let Some(rng) = &mut self.noise_rng
            && !self.config.sensor_noise.is_off()
        {
            let grid = self.world.grid();
            self.config.sensor_noise.apply(&mut self.scan, grid.width(), grid.height(), rng);
        }
        self.tally.sensor_updates += 1;
        self.follow.scanned();
        if let Some(clock) = &mut self.scan_clock {
            clock.scanned(self.time_s);
        }

        let started = Instant::now();
        // With `hits` only new hit cells change anything (the seed mode's
        // update); with `log_odds` cells change in both directions.
        let update = self.local.update(&self.scan);
        if update.changed() {
            self.checker.sync_map(&self.local);
        }
        if self.has_movers() {
            let tracked = self.tracked_movers();
            // Tracked movers come from the ground truth and are finite.
            self.checker.set_movers(tracked, self.time_s).expect("ground-truth movers are finite");
        }
        self.tally.map_update_time_s += started.elapsed().as_secs_f64();

        observer.on_event(&MissionEvent::Sensed { time_s: self.time_s, scan: &self.scan, local_map: &self.local });
        MissionState::Evaluate
    }

    /// The movers seen in the latest scan, with position and velocity from
    /// the ground truth (perception is not what we study, SPEC §12).
    fn tracked_movers(&self) -> Vec<TrackedMover> {
        let mut seen: Vec<usize> = self
            .scan
            .readings()
            .iter()
            .flatten()
            .filter_map(|hit| match hit.kind {
                HitKind::Mover { id } => Some(id),
                HitKind::Static { .. } => None,
            })
            .collect();
        seen.sort_unstable();
        seen.dedup();
        self.movers_now.iter().filter(|m| seen.binary_search(&m.id).is_ok()).map(TrackedMover::from_state).collect()
    }

    fn evaluate(&mut self, observer: &mut dyn MissionObserver) -> MissionState {
        let interrupted = std::mem::take(&mut self.interrupted);
        let position = self.pose.position();
        if (position - self.goal).norm() <= self.goal_reach() {
            return MissionState::Done(Outcome::Reached);
        }
        let Some(&target) = self.route.get(self.next) else {
            return MissionState::Plan;
        };
        if !self.next_segment_free(target) {
            if interrupted {
                self.tally.stops += 1;
                observer.on_event(&MissionEvent::Stopped { time_s: self.time_s, position });
            }
            return MissionState::Plan;
        }
        self.motion_toward(target)
    }

    /// The §6 replanning trigger: is the straight segment to `target` free on
    /// the local map (and clear of tracked movers)? A robot whose exact
    /// footprint is free but sits in a freshly inflated margin checks this
    /// segment with its exact footprint (SPEC §12).
    fn next_segment_free(&self, target: Point) -> bool {
        let position = self.pose.position();
        if !(self.planner.predicts_movers() && self.has_movers()) {
            return footprint_segment_free(&self.checker, position, target);
        }
        let Ok(motion) = self.config.drive.turn_and_travel(self.pose, target, self.time_s) else {
            return false;
        };
        let turn_end = motion.turn().end_s();
        footprint_segment_free(self.checker.map(), position, target)
            && self.checker.segment_free_during(position, position, self.time_s, turn_end)
            && self.checker.segment_free_during(position, target, turn_end, motion.end_s())
    }

    /// Turn first when the heading is off, otherwise travel (turn-while-travel
    /// always "travels": its control steps turn as they go).
    fn motion_toward(&self, target: Point) -> MissionState {
        if self.config.motion.is_pursuit() {
            return MissionState::Travel { target };
        }
        let offset = target - self.pose.position();
        let heading = offset.y.atan2(offset.x);
        // A route point the robot already stands on needs no turn (its
        // heading is undefined): travelling the empty segment reaches it.
        if offset.norm() > AT_GOAL_EPS && indoorsim_core::wrap_angle(heading - self.pose.theta).abs() > ALIGNED_EPS {
            MissionState::Turn { target }
        } else {
            MissionState::Travel { target }
        }
    }

    fn plan(&mut self, observer: &mut dyn MissionObserver) -> MissionState {
        let grid = self.world.grid();
        let drive = &self.config.drive;
        let timed: Option<&dyn TimedChecker> = self.has_movers().then_some(&self.checker as &dyn TimedChecker);
        let request = PlanRequest {
            checker: &self.checker,
            timed,
            start: self.pose.position(),
            start_heading: self.pose.theta,
            goal: self.goal,
            bounds: Bounds::of_map(grid.width(), grid.height()),
            range: self.config.range,
            goal_tolerance: self.config.goal_tolerance,
            budget: self.config.budget,
            t_now: self.time_s,
            motion: MotionLimits { speed: drive.linear_speed(), angular_speed: drive.angular_speed() },
        };
        let started = Instant::now();
        let result = self.planner.plan(&request, &mut self.rng);
        self.tally.planning_time_s += started.elapsed().as_secs_f64();
        self.tally.plans += 1;
        match result {
            Ok(plan) => {
                self.tally.tree_size += plan.stats.tree_size as u64;
                observer.on_event(&MissionEvent::Planned { time_s: self.time_s, plan: &plan });
                self.route = plan.route;
                self.next = 1;
                match self.route.get(self.next) {
                    Some(&target) => self.motion_toward(target),
                    None => MissionState::Evaluate,
                }
            }
            Err(error) => {
                observer.on_event(&MissionEvent::PlanFailed { time_s: self.time_s, error: &error });
                MissionState::Done(Outcome::PlannerFailed(error))
            }
        }
    }

    /// Whether another motion command is allowed.
    fn within_limits(&self) -> bool {
        self.tally.motion_commands < self.config.max_steps && self.time_s <= self.config.max_time_s
    }

    fn turn(&mut self, target: Point, observer: &mut dyn MissionObserver) -> MissionState {
        if !self.within_limits() {
            return MissionState::Done(Outcome::StepLimit);
        }
        let motion = match self.config.drive.turn_and_travel(self.pose, target, self.time_s) {
            Ok(motion) => motion,
            Err(_) => return MissionState::Done(Outcome::Collision(CollisionWith::Static)),
        };
        let mut segment = *motion.turn();
        let cut = self.scan_clock.and_then(|clock| clock.cut_s(segment.start_s(), segment.end_s()));
        if let Some(cut_s) = cut {
            segment = truncate(&segment, cut_s);
        }
        if let Some(state) = self.execute(&segment, observer) {
            return state;
        }
        if cut.is_some() {
            self.interrupted = true;
            return MissionState::Sense;
        }
        let scan_due = self.scan_clock.is_some_and(|clock| clock.is_due(self.time_s));
        if self.has_movers() || scan_due { MissionState::Sense } else { MissionState::Travel { target } }
    }

    fn travel(&mut self, target: Point, observer: &mut dyn MissionObserver) -> MissionState {
        if !self.within_limits() {
            return MissionState::Done(Outcome::StepLimit);
        }
        if let MotionModel::TurnWhileTravel(pursuit) = self.config.motion {
            return self.pursue(pursuit, observer);
        }
        let position = self.pose.position();
        let remaining = (target - position).norm();
        let speed = self.config.drive.linear_speed();
        let every = (self.config.sense_every > 0.0).then_some(self.config.sense_every);
        // Sensing while moving: travel no farther than the next scan's pose.
        let until_scan = self.scan_clock.map(|clock| clock.distance_until_due(self.time_s, speed));
        let chunk = match (every, until_scan) {
            (Some(a), Some(b)) => a.min(b),
            (a, b) => a.or(b).unwrap_or(0.0),
        };
        let arrives = chunk <= 0.0 || remaining <= chunk;
        let end = if arrives { target } else { position + (target - position) * (chunk / remaining) };
        let heading = self.pose.theta;
        let duration_s = (end - position).norm() / speed;
        let segment = MotionSegment::Straight { start: position, end, heading, start_s: self.time_s, duration_s };
        if let Some(state) = self.execute(&segment, observer) {
            return state;
        }
        if arrives && self.noisy() {
            // The true pose is off the target: reached only within the tolerance.
            if (self.pose.position() - target).norm() <= self.config.waypoint_tolerance {
                self.tally.control_points += 1;
                observer.on_event(&MissionEvent::ControlPointReached { index: self.next });
                self.next += 1;
            }
            return MissionState::Sense;
        }
        if arrives {
            // The pose at the end time can round short of the target: by
            // ~1e-14 cells at ordinary speeds, but by more than the goal
            // epsilon when the travel time is tiny next to the mission time
            // (robot speed 1e8), which replanned the last cell until the step
            // limit (#13). The robot has arrived; only then put it there.
            if (self.pose.position() - target).norm() > AT_GOAL_EPS {
                self.pose = Pose::new(target.x, target.y, self.pose.theta);
            }
            self.tally.control_points += 1;
            observer.on_event(&MissionEvent::ControlPointReached { index: self.next });
            self.next += 1;
        } else {
            self.interrupted = self.scan_clock.is_some();
        }
        MissionState::Sense
    }

    /// Executes one motion command: judges it against the ground truth, then
    /// moves the robot and the clock. Returns the final state on a collision.
    fn execute(&mut self, commanded: &MotionSegment, observer: &mut dyn MissionObserver) -> Option<MissionState> {
        self.tally.motion_commands += 1;
        let perturbed = match &mut self.actuator_rng {
            Some(rng) if !self.config.actuator_noise.is_off() => {
                Some(self.config.actuator_noise.perturb(commanded, rng))
            }
            _ => None,
        };
        let segment = perturbed.as_ref().unwrap_or(commanded);
        let mut first = self.judge.first_collision(self.world, segment).map(|c| (c.time_s, c.with));
        if let Some(crowd) = &mut self.crowd
            && let Some((t, id)) = crowd.advance_along(segment, self.config.robot_radius)
            && first.is_none_or(|(ts, _)| t < ts)
        {
            first = Some((t, CollisionWith::Person { id }));
        }
        if let Some((time_s, with)) = first {
            let reached = truncate(segment, time_s);
            self.apply(&reached);
            observer.on_event(&MissionEvent::Moved { segment: &reached });
            return Some(MissionState::Done(Outcome::Collision(with)));
        }
        self.apply(segment);
        observer.on_event(&MissionEvent::Moved { segment });
        None
    }

    /// Whether the drive is noisy (the robot can end a command off its target).
    fn noisy(&self) -> bool {
        self.actuator_rng.is_some() && !self.config.actuator_noise.is_off()
    }

    /// How close to the goal counts as there, cells: the rounding epsilon
    /// for the exact turn-and-travel robot (which lands on it), else
    /// `waypoint_tolerance`.
    fn goal_reach(&self) -> Real {
        if self.noisy() || self.config.motion.is_pursuit() { self.config.waypoint_tolerance } else { AT_GOAL_EPS }
    }

    /// Whether anything moves: scripted movers or people.
    fn has_movers(&self) -> bool {
        self.world.has_movers() || self.crowd.is_some()
    }

    /// The social metrics so far, in a world with people.
    pub fn social(&self) -> Option<&indoorsim_core::people::SocialTally> {
        self.crowd.as_ref().map(Crowd::social)
    }

    /// The people in the world now (empty without people).
    pub fn people_now(&self) -> Vec<MoverState> {
        let mut out = Vec::new();
        if let Some(crowd) = &self.crowd {
            crowd.movers_at(self.time_s, &mut out);
        }
        out
    }

    fn apply(&mut self, segment: &MotionSegment) {
        self.pose = segment.end_pose();
        self.time_s = segment.end_s();
        self.tally.distance += segment.distance();
        self.tally.rotation_rad += segment.rotation_rad();
    }
}

/// The people's random stream of the mission whose planner stream is
/// `planner`: the same ChaCha8 key on stream [`StreamId::People`], so it is
/// `stream_rng(seed, StreamId::People)` and the planner's samples never shift.
///
/// [`StreamId::People`]: crate::StreamId::People
fn people_stream(planner: &ChaCha8Rng) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(planner.get_seed());
    rng.set_stream(crate::StreamId::People.id());
    rng
}

/// Whether the robot can follow `a → b` on `checker`: with the planning
/// footprint, or — when only a freshly inflated margin covers `a` — with its
/// exact footprint (SPEC §12).
fn footprint_segment_free(checker: &dyn CollisionChecker, a: Point, b: Point) -> bool {
    if checker.is_free(a) {
        checker.segment_free(a, b)
    } else {
        checker.is_free_exact(a) && checker.segment_free_exact(a, b)
    }
}

/// The part of `segment` executed up to time `t_s` (where a collision stopped it).
fn truncate(segment: &MotionSegment, t_s: Real) -> MotionSegment {
    let done_s = (t_s - segment.start_s()).clamp(0.0, segment.duration_s());
    let fraction = if segment.duration_s() > 0.0 { done_s / segment.duration_s() } else { 1.0 };
    match *segment {
        MotionSegment::Turn { position, start_heading, angle, start_s, .. } => {
            MotionSegment::Turn { position, start_heading, angle: angle * fraction, start_s, duration_s: done_s }
        }
        MotionSegment::Straight { start, end, heading, start_s, .. } => MotionSegment::Straight {
            start,
            end: start + (end - start) * fraction,
            heading,
            start_s,
            duration_s: done_s,
        },
        MotionSegment::Arc { start, speed, omega, start_s, .. } => {
            MotionSegment::Arc { start, speed, omega, start_s, duration_s: done_s }
        }
        _ => *segment,
    }
}

#[cfg(test)]
mod tests {
    use rand::Rng as _;

    use crate::{NoObserver, PlannerChoice, PreparedScenario, RunStatus, StreamId, stream_rng};

    #[test]
    fn people_stream_is_the_seeds_people_stream() {
        for seed in [0, 7, u64::MAX] {
            let mut derived = super::people_stream(&stream_rng(seed, StreamId::Planner));
            let mut direct = stream_rng(seed, StreamId::People);
            assert_eq!(derived.next_u64(), direct.next_u64(), "seed {seed}");
        }
    }

    #[test]
    fn issue_13_a_very_fast_robot_reaches_the_goal() {
        // Above the scenario range (1e6 cells/s), through the library: a
        // travel time of ~1e-7 s next to ~1 s of turning used to leave the
        // robot 1e-8 cells short of each target, replanning to the step limit.
        for speed in [1e8, 1e10] {
            let mut prepared = PreparedScenario::load("B").unwrap();
            let drive = prepared.config_mut().drive;
            let fast = indoorsim_core::DiffDrive::new(drive.track_width(), speed, drive.angular_speed()).unwrap();
            prepared.config_mut().drive = fast;
            let record = prepared.run(&PlannerChoice::named("rrt-connect"), 0, 1, &mut NoObserver).unwrap();
            assert_eq!(record.status, RunStatus::Reached, "speed {speed}: {} plans", record.plans);
        }
    }
}
