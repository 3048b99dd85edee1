//! [`RenderObserver`]: records what the pictures of a mission show. It only
//! reads the events (copies of the plan's tree, the local map, the scan), so
//! a recorded mission behaves exactly like an unrecorded one.

use indoorsim_core::sensor::Scan;
use indoorsim_core::{LocalMap, Point};
use indoorsim_planners::TreeSnapshot;

use super::MissionScene;
use crate::observer::{MissionEvent, MissionObserver};
use crate::trace::{Trace, TraceObserver};

/// The beams of one scan: from the sensor position to each reading's hit
/// point, or to the maximum range when nothing was hit. Cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Beams {
    /// Sensor position, cells.
    pub origin: Point,
    /// One end point per reading, cells.
    pub ends: Vec<Point>,
}

impl Beams {
    /// The beams of `scan`.
    pub fn from_scan(scan: &Scan) -> Self {
        let pose = scan.pose();
        let origin = Point::new(pose.x, pose.y);
        let ends = (0..scan.readings().len())
            .map(|i| scan.hit_point(i).unwrap_or_else(|| origin + scan.direction(i) * scan.max_range()))
            .collect();
        Self { origin, ends }
    }
}

/// How much of the recording one animation frame shows: the state right
/// after one motion command.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FrameMark {
    /// Simulated time at the end of the command, seconds.
    time_s: f64,
    /// Trace poses so far.
    poses: usize,
    /// Routes (and trees) so far.
    routes: usize,
    /// Scans so far.
    scans: usize,
}

/// A [`MissionObserver`] that records what the pictures draw: the trace
/// (poses, routes), the tree of every plan (when the planner records trees:
/// set [`crate::MissionConfig::record_trees`]), and, when built with
/// [`RenderObserver::animated`], the local map and beams of every scan and
/// a mark per motion command for the frames of an animation.
#[derive(Debug, Default, Clone)]
pub struct RenderObserver {
    trace: TraceObserver,
    trees: Vec<Option<TreeSnapshot>>,
    animated: bool,
    maps: Vec<LocalMap>,
    beams: Vec<Beams>,
    frames: Vec<FrameMark>,
}

impl RenderObserver {
    /// A recorder for a picture of the final state.
    pub fn new() -> Self {
        Self::default()
    }

    /// A recorder that also keeps what every animation frame needs.
    pub fn animated() -> Self {
        Self { animated: true, ..Self::default() }
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> &Trace {
        self.trace.trace()
    }

    /// Motion commands recorded (the frames an animation can have; 0 unless
    /// built with [`RenderObserver::animated`]).
    pub fn motion_commands(&self) -> usize {
        self.frames.len()
    }

    /// The final state: every pose and route and the latest tree, over
    /// `base` (which supplies the maps, movers, markers and time).
    pub fn final_scene<'a>(&'a self, base: MissionScene<'a>) -> MissionScene<'a> {
        let trace = self.trace();
        MissionScene {
            poses: &trace.poses,
            routes: &trace.routes,
            tree: self.trees.last().and_then(Option::as_ref),
            ..base
        }
    }

    /// The state right after motion command `index` (0-based, below
    /// [`RenderObserver::motion_commands`]): the poses, routes, latest tree,
    /// local map and beams of that moment, over `base` (which supplies the
    /// maps before the first scan, movers and markers). `None` for an index
    /// out of range.
    pub fn frame_scene<'a>(&'a self, index: usize, base: MissionScene<'a>) -> Option<MissionScene<'a>> {
        let mark = self.frames.get(index)?;
        let trace = self.trace();
        let latest_scan = mark.scans.checked_sub(1);
        Some(MissionScene {
            local_map: latest_scan.and_then(|i| self.maps.get(i)).unwrap_or(base.local_map),
            poses: &trace.poses[..mark.poses],
            routes: &trace.routes[..mark.routes],
            tree: mark.routes.checked_sub(1).and_then(|i| self.trees[i].as_ref()),
            beams: latest_scan.and_then(|i| self.beams.get(i)),
            time_s: mark.time_s,
            ..base
        })
    }
}

impl MissionObserver for RenderObserver {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        self.trace.on_event(event);
        match event {
            MissionEvent::Planned { plan, .. } => self.trees.push(plan.tree.clone()),
            MissionEvent::Sensed { scan, local_map, .. } if self.animated => {
                self.maps.push((*local_map).clone());
                self.beams.push(Beams::from_scan(scan));
            }
            MissionEvent::Moved { segment } if self.animated => {
                let trace = self.trace.trace();
                self.frames.push(FrameMark {
                    time_s: segment.end_s(),
                    poses: trace.poses.len(),
                    routes: trace.routes.len(),
                    scans: self.maps.len(),
                });
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PlannerChoice, PreparedScenario};

    #[test]
    fn animated_recorder_marks_every_motion_command() {
        let mut scenario = PreparedScenario::load("B").unwrap();
        scenario.config_mut().record_trees = true;
        let mut observer = RenderObserver::animated();
        let (record, local) = scenario
            .run_planner(scenario.planner(&PlannerChoice::named("rrt")).unwrap(), "rrt", 0, 4, &mut observer)
            .unwrap();
        assert!(observer.motion_commands() > 2);
        assert_eq!(observer.trace().routes.len() as u64, record.plans);
        let world = scenario.world();
        let base = MissionScene {
            global: world.grid(),
            local_map: &local,
            poses: &[],
            routes: &[],
            tree: None,
            beams: None,
            movers: world.movers(),
            start: scenario.scenario().start,
            goal: scenario.scenario().goal,
            robot_radius: scenario.scenario().robot.radius,
            time_s: record.mission_time_s,
        };
        let first = observer.frame_scene(0, base).unwrap();
        assert_eq!(first.poses.len(), 2, "the start pose and the end of the first command");
        assert!(first.tree.is_some_and(|t| !t.edges.is_empty()), "trees are recorded");
        assert_eq!(first.beams.unwrap().ends.len(), 360);
        let last = observer.frame_scene(observer.motion_commands() - 1, base).unwrap();
        assert_eq!(last.poses, observer.trace().poses.as_slice());
        assert!((last.time_s - record.mission_time_s).abs() < 1e-9);
        assert!(observer.frame_scene(observer.motion_commands(), base).is_none());
        let times: Vec<f64> =
            (0..observer.motion_commands()).map(|i| observer.frame_scene(i, base).unwrap().time_s).collect();
        assert!(times.windows(2).all(|w| w[1] >= w[0]), "frames are in time order");
    }
}
