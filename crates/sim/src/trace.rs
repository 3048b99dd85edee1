//! A mission trace: the timed robot poses, every route planned (with the
//! time it was planned), the sensing points and the outcome — enough to
//! check a trajectory against the map independently (`indoorsim run --trace`).
//!
//! [`TraceObserver`] collects a [`Trace`] from the [`MissionEvent`]s of one
//! mission; [`Trace`] serialises to the JSON documented in
//! `docs/json-schema.md` ("trace"). Positions are continuous cells (origin
//! top-left, x = column, y = row down), headings radians from +x toward +y,
//! times simulated seconds.

use indoorsim_core::kinematics::MotionSegment;
use indoorsim_core::{Point, Real};
use serde::Serialize;

use crate::error::SimError;
use crate::meta::MapMeta;
use crate::metrics::{CollisionKind, RunMetrics, RunStatus};
use crate::mission::Outcome;
use crate::observer::{MissionEvent, MissionObserver};
use crate::runner::{PlannerChoice, PreparedScenario};

/// A robot pose at a simulated time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimedPose {
    /// Simulated time, seconds.
    pub t_s: Real,
    /// Column-axis position, cells.
    pub x: Real,
    /// Row-axis position (down), cells.
    pub y: Real,
    /// Heading, radians from +x toward +y.
    pub theta: Real,
}

/// One route handed to the robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracedRoute {
    /// Simulated time at which the route starts, seconds.
    pub t_s: Real,
    /// Control points `[x, y]`, cells: first = the robot's position, last = the goal.
    pub points: Vec<[Real; 2]>,
    /// Route length, cells.
    pub length: Real,
}

/// Where the robot stopped mid-segment to replan (sensing while moving).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TracedStop {
    /// Simulated time, seconds.
    pub t_s: Real,
    /// Column-axis position, cells.
    pub x: Real,
    /// Row-axis position (down), cells.
    pub y: Real,
}

/// How the traced mission ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracedOutcome {
    /// `reached`, `planner_failed`, `collision` or `step_limit`.
    pub status: RunStatus,
    /// What the robot collided with, for `collision`.
    pub collision_with: Option<CollisionKind>,
    /// The planner's error message, for `planner_failed`.
    pub error: Option<String>,
}

impl TracedOutcome {
    /// The traced form of a mission outcome.
    pub fn from_outcome(outcome: &Outcome) -> Self {
        let error = match outcome {
            Outcome::PlannerFailed(err) => Some(err.to_string()),
            _ => None,
        };
        Self { status: outcome.status(), collision_with: outcome.collision_kind(), error }
    }
}

/// Everything one mission did, in time order.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Trace {
    /// Robot poses at the boundaries of every motion command, in time order,
    /// starting with the pose before the first command. Between two
    /// consecutive poses the robot either turns in place (same position) or
    /// travels straight at a fixed heading (same heading).
    pub poses: Vec<TimedPose>,
    /// Every route planned, in order.
    pub routes: Vec<TracedRoute>,
    /// The sensor poses of every scan, in order.
    pub sensing: Vec<TimedPose>,
    /// Every mid-segment stop, in order (only with sensing while moving;
    /// the key is left out when there is none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stops: Vec<TracedStop>,
    /// How the mission ended (`None` until it has).
    pub outcome: Option<TracedOutcome>,
    /// Where the people were at every scan, in order (only with people;
    /// the key is left out otherwise).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub people: Vec<TracedPeople>,
}

/// The people in the world at one scan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracedPeople {
    /// Simulated time, seconds.
    pub t_s: Real,
    /// Every person then, in the crowd's order.
    pub people: Vec<TracedPerson>,
}

/// One person at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TracedPerson {
    /// Mover id (after the scripted movers'; spawned people get new ids).
    pub id: usize,
    /// Column-axis centre, cells.
    pub x: Real,
    /// Row-axis centre (down), cells.
    pub y: Real,
    /// Radius, cells.
    pub radius: Real,
}

impl Trace {
    /// Length travelled along [`Trace::poses`], cells.
    pub fn distance(&self) -> Real {
        self.poses.windows(2).map(|w| ((w[1].x - w[0].x).powi(2) + (w[1].y - w[0].y).powi(2)).sqrt()).sum()
    }
}

/// The document `indoorsim run --trace` writes: the mission's inputs (scenario,
/// planner, seed, map size, robot radius, start, goal, tolerance), its
/// record and its [`Trace`], so the trajectory can be checked against the map
/// without the simulator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceDocument {
    /// Always `"trace"`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Scenario name.
    pub scenario: String,
    /// Planner name.
    pub planner: String,
    /// The mission's seed.
    pub seed: u64,
    /// The map file and its size.
    pub map: MapMeta,
    /// Robot radius, cells.
    pub robot_radius: Real,
    /// Start `[x, y]`, cells.
    pub start: [Real; 2],
    /// Goal `[x, y]`, cells.
    pub goal: [Real; 2],
    /// Goal tolerance, cells.
    pub goal_tolerance: Real,
    /// The mission's record.
    pub record: RunMetrics,
    /// The trace's fields, flattened into the document.
    #[serde(flatten)]
    pub trace: Trace,
}

impl TraceDocument {
    /// The document of one mission of `prepared` that produced `record` and `trace`.
    pub fn new(prepared: &PreparedScenario, record: RunMetrics, trace: Trace) -> Self {
        let scenario = prepared.scenario();
        Self {
            kind: "trace",
            scenario: scenario.name.clone(),
            planner: record.planner.clone(),
            seed: record.seed,
            map: MapMeta::of(scenario.map.clone(), prepared.world().grid()),
            robot_radius: scenario.robot.radius,
            start: [scenario.start.x, scenario.start.y],
            goal: [scenario.goal.x, scenario.goal.y],
            goal_tolerance: scenario.goal_tolerance,
            record,
            trace,
        }
    }

    /// The document as one line of compact JSON, without the newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("traces serialise: string keys, no fallible serialisers")
    }
}

/// Runs one mission of `prepared` with `choice` and `seed` (as run 0) and
/// returns its trace document (whose `record` is the mission's record).
pub fn trace_mission(
    prepared: &PreparedScenario,
    choice: &PlannerChoice,
    seed: u64,
) -> Result<TraceDocument, SimError> {
    let mut observer = TraceObserver::new();
    let record = prepared.run(choice, 0, seed, &mut observer)?;
    Ok(TraceDocument::new(prepared, record, observer.into_trace()))
}

/// A [`MissionObserver`] that records a [`Trace`].
#[derive(Debug, Default, Clone)]
pub struct TraceObserver {
    trace: Trace,
}

impl TraceObserver {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }

    /// The trace so far.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The finished trace.
    pub fn into_trace(self) -> Trace {
        self.trace
    }

    fn push_pose(&mut self, pose: TimedPose) {
        if self.trace.poses.last() != Some(&pose) {
            self.trace.poses.push(pose);
        }
    }
}

fn timed(segment: &MotionSegment, t_s: Real) -> TimedPose {
    let pose = segment.pose_at(t_s);
    TimedPose { t_s, x: pose.x, y: pose.y, theta: pose.theta }
}

fn point(p: &Point) -> [Real; 2] {
    [p.x, p.y]
}

impl MissionObserver for TraceObserver {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        match event {
            MissionEvent::Sensed { time_s, scan, .. } => {
                let pose = scan.pose();
                self.trace.sensing.push(TimedPose { t_s: *time_s, x: pose.x, y: pose.y, theta: pose.theta });
            }
            MissionEvent::Planned { time_s, plan } => self.trace.routes.push(TracedRoute {
                t_s: *time_s,
                points: plan.route.iter().map(point).collect(),
                length: plan.length(),
            }),
            MissionEvent::Moved { segment } => {
                self.push_pose(timed(segment, segment.start_s()));
                self.push_pose(timed(segment, segment.end_s()));
            }
            MissionEvent::Stopped { time_s, position } => {
                self.trace.stops.push(TracedStop { t_s: *time_s, x: position.x, y: position.y });
            }
            MissionEvent::Finished { outcome } => self.trace.outcome = Some(TracedOutcome::from_outcome(outcome)),
            MissionEvent::People { time_s, people } => self.trace.people.push(TracedPeople {
                t_s: *time_s,
                people: people
                    .iter()
                    .map(|m| TracedPerson { id: m.id, x: m.center.x, y: m.center.y, radius: m.shape.half_extents().0 })
                    .collect(),
            }),
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{NoObserver, PlannerChoice, PreparedScenario};

    #[test]
    fn trace_matches_the_record_of_the_same_mission() {
        let scenario = PreparedScenario::load("B").unwrap();
        let choice = PlannerChoice::named("rrt");
        let mut observer = TraceObserver::new();
        let traced = scenario.run(&choice, 0, 11, &mut observer).unwrap();
        let plain = scenario.run(&choice, 0, 11, &mut NoObserver).unwrap();
        let trace = observer.into_trace();
        assert_eq!(traced.distance, plain.distance, "observing must not change the mission");
        assert_eq!(trace.routes.len() as u64, traced.plans);
        assert_eq!(trace.sensing.len() as u64, traced.sensor_updates);
        assert_eq!(trace.outcome.as_ref().unwrap().status, traced.status);
        assert!((trace.distance() - traced.distance).abs() < 1e-6 * traced.distance.max(1.0));
        let start = scenario.scenario().start;
        let first = trace.poses.first().unwrap();
        assert!((first.x - start.x).abs() < 1e-9 && (first.y - start.y).abs() < 1e-9);
        assert!(trace.poses.windows(2).all(|w| w[1].t_s >= w[0].t_s), "poses are in time order");
        assert!(trace.routes.windows(2).all(|w| w[1].t_s >= w[0].t_s), "routes are in time order");
        if traced.status == RunStatus::Reached {
            let last = trace.poses.last().unwrap();
            let goal = scenario.scenario().goal;
            let gap = ((last.x - goal.x).powi(2) + (last.y - goal.y).powi(2)).sqrt();
            assert!(gap <= scenario.scenario().goal_tolerance + 1e-9, "ends at the goal, gap {gap}");
        }
    }

    #[test]
    fn every_traced_route_starts_at_a_pose_and_ends_at_the_goal() {
        let scenario = PreparedScenario::load("B").unwrap();
        let mut observer = TraceObserver::new();
        scenario.run(&PlannerChoice::named("rrt-connect"), 0, 3, &mut observer).unwrap();
        let trace = observer.into_trace();
        let goal = scenario.scenario().goal;
        assert!(!trace.routes.is_empty());
        for route in &trace.routes {
            let end = route.points.last().unwrap();
            assert_eq!(*end, [goal.x, goal.y]);
            let begin = route.points[0];
            let on_path = trace.poses.iter().any(|p| (p.x - begin[0]).abs() < 1e-6 && (p.y - begin[1]).abs() < 1e-6);
            assert!(on_path, "route starts at {begin:?}, which is no traced pose");
        }
    }

    #[test]
    fn traced_outcome_names_the_failure() {
        let failed = TracedOutcome::from_outcome(&Outcome::PlannerFailed(indoorsim_planners::PlanError::GoalBlocked));
        assert_eq!(failed.status, RunStatus::PlannerFailed);
        assert_eq!(failed.error.as_deref(), Some("goal is blocked"));
        let hit = TracedOutcome::from_outcome(&Outcome::Collision(indoorsim_core::CollisionWith::Static));
        assert_eq!(hit.collision_with, Some(CollisionKind::Static));
    }
}
