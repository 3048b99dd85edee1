//! [`RenderObserver`]: records what the pictures of a mission show. It only
//! reads the events (copies of the plan's tree, the new hits of each scan,
//! the beams), so a recorded mission behaves exactly like an unrecorded one.
//!
//! An animation does not keep a local map per scan (a 4000 × 4000 map is
//! 32 MB per copy): it keeps the cells each scan added (a log-odds map: the
//! scans themselves), and [`FrameReplay`] rebuilds the local map of each
//! frame in order from them.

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

/// What one scan did to the local map, for the replay.
#[derive(Debug, Clone)]
enum MapStep {
    /// The hit cells `(col, row)` it added (the `hits` model).
    Hits(Vec<(usize, usize)>),
    /// The scan itself: a log-odds map changes in both directions, so the
    /// replay integrates the same scans in the same order.
    Scan(Box<Scan>),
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
/// [`RenderObserver::animated`], the hit cells each scan added to the local
/// map, the beams of every scan and a mark per motion command for the
/// frames of an animation.
#[derive(Debug, Default, Clone)]
pub struct RenderObserver {
    trace: TraceObserver,
    trees: Vec<Option<TreeSnapshot>>,
    animated: bool,
    /// Per scan, what replays its change of the local map.
    map_changes: Vec<MapStep>,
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
            people: &trace.people,
            stops: &trace.stops,
            ..base
        }
    }

    /// A replay of the animation frames over `base` (which supplies the
    /// final local map — cleared and rebuilt scan by scan — the maps before
    /// the first scan, movers and markers).
    pub fn replay<'a>(&'a self, base: MissionScene<'a>) -> FrameReplay<'a> {
        let mut map = base.local_map.clone();
        map.clear();
        FrameReplay { recording: self, base, map, applied: 0 }
    }

    /// The beams of the latest scan at motion command `index`, if any.
    pub fn frame_beams(&self, index: usize) -> Option<&Beams> {
        let scans = self.frames.get(index)?.scans;
        scans.checked_sub(1).and_then(|i| self.beams.get(i))
    }
}

/// The frames of a recorded animation, one at a time: the local map of a
/// frame is rebuilt from the recorded hits, so only one copy exists. Asking
/// for frames in increasing order only adds the new hits; going back starts
/// the map over.
#[derive(Debug)]
pub struct FrameReplay<'a> {
    recording: &'a RenderObserver,
    base: MissionScene<'a>,
    map: LocalMap,
    /// Scans whose hits are in `map`.
    applied: usize,
}

impl FrameReplay<'_> {
    /// The state right after motion command `index` (0-based, below
    /// [`RenderObserver::motion_commands`]): the poses, routes, latest tree,
    /// local map and beams of that moment. `None` for an index out of range.
    pub fn scene(&mut self, index: usize) -> Option<MissionScene<'_>> {
        let recording = self.recording;
        let mark = *recording.frames.get(index)?;
        if mark.scans < self.applied {
            self.map.clear();
            self.applied = 0;
        }
        for step in &recording.map_changes[self.applied..mark.scans] {
            match step {
                MapStep::Hits(cells) => self.map.insert_hits(cells.iter().copied()),
                MapStep::Scan(scan) => self.map.update(scan),
            };
        }
        self.applied = mark.scans;
        let trace = recording.trace();
        Some(MissionScene {
            local_map: if mark.scans == 0 { self.base.local_map } else { &self.map },
            poses: &trace.poses[..mark.poses],
            routes: &trace.routes[..mark.routes],
            tree: mark.routes.checked_sub(1).and_then(|i| recording.trees[i].as_ref()),
            beams: recording.frame_beams(index),
            people: &trace.people,
            time_s: mark.time_s,
            stops: &trace.stops[..trace.stops.partition_point(|stop| stop.t_s <= mark.time_s)],
            ..self.base
        })
    }
}

impl MissionObserver for RenderObserver {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        self.trace.on_event(event);
        match event {
            MissionEvent::Planned { plan, .. } => self.trees.push(plan.tree.clone()),
            MissionEvent::Sensed { scan, local_map, .. } if self.animated => {
                self.map_changes.push(match local_map.knowledge() {
                    None => MapStep::Hits(local_map.changed_raw().to_vec()),
                    Some(_) => MapStep::Scan(Box::new((*scan).clone())),
                });
                self.beams.push(Beams::from_scan(scan));
            }
            MissionEvent::Moved { segment } if self.animated => {
                let trace = self.trace.trace();
                self.frames.push(FrameMark {
                    time_s: segment.end_s(),
                    poses: trace.poses.len(),
                    routes: trace.routes.len(),
                    scans: self.map_changes.len(),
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
        let base = super::super::tests::final_base(&scenario, &local, record.mission_time_s);
        let mut replay = observer.replay(base);
        let first = replay.scene(0).unwrap();
        assert_eq!(first.poses.len(), 2, "the start pose and the end of the first command");
        assert!(first.tree.is_some_and(|t| !t.edges.is_empty()), "trees are recorded");
        assert_eq!(first.beams.unwrap().ends.len(), 360);
        let last = replay.scene(observer.motion_commands() - 1).unwrap();
        assert_eq!(last.poses, observer.trace().poses.as_slice());
        assert!((last.time_s - record.mission_time_s).abs() < 1e-9);
        assert!(replay.scene(observer.motion_commands()).is_none());
        let times: Vec<f64> = (0..observer.motion_commands()).map(|i| replay.scene(i).unwrap().time_s).collect();
        assert!(times.windows(2).all(|w| w[1] >= w[0]), "frames are in time order");
    }

    /// Records a copy of the local map after every scan and, per motion
    /// command, how many scans came before it (what the recorder used to keep).
    #[derive(Default)]
    struct MapCopies {
        maps: Vec<LocalMap>,
        scans_at_move: Vec<usize>,
    }

    impl MissionObserver for MapCopies {
        fn on_event(&mut self, event: &MissionEvent<'_>) {
            match event {
                MissionEvent::Sensed { local_map, .. } => self.maps.push((*local_map).clone()),
                MissionEvent::Moved { .. } => self.scans_at_move.push(self.maps.len()),
                _ => {}
            }
        }
    }

    /// Both observers at once.
    struct Both<'a>(&'a mut RenderObserver, &'a mut MapCopies);

    impl MissionObserver for Both<'_> {
        fn on_event(&mut self, event: &MissionEvent<'_>) {
            self.0.on_event(event);
            self.1.on_event(event);
        }
    }

    #[test]
    fn replayed_local_maps_equal_the_maps_of_the_mission_in_any_order() {
        use indoorsim_core::{LocalMapModel, UnknownCells};
        let models = [LocalMapModel::Hits, LocalMapModel::LogOdds { unknown: UnknownCells::Blocked }];
        for model in models {
            let mut scenario = PreparedScenario::load("B").unwrap();
            scenario.config_mut().local_map = model;
            if model != LocalMapModel::Hits {
                scenario.config_mut().sense_rate_hz = Some(10.0);
            }
            replay_matches_the_mission(&scenario);
        }
    }

    fn replay_matches_the_mission(scenario: &PreparedScenario) {
        let (mut observer, mut copies) = (RenderObserver::animated(), MapCopies::default());
        let (record, local) = scenario
            .run_planner(
                scenario.planner(&PlannerChoice::named("rrt-connect")).unwrap(),
                "rrt-connect",
                0,
                2,
                &mut Both(&mut observer, &mut copies),
            )
            .unwrap();
        let base = super::super::tests::final_base(scenario, &local, record.mission_time_s);
        let n = observer.motion_commands();
        assert_eq!(n, copies.scans_at_move.len());
        let mut replay = observer.replay(base);
        let order: Vec<usize> = (0..n).chain((0..n).rev().step_by(3)).collect();
        for i in order {
            let scans = copies.scans_at_move[i];
            let want = scans.checked_sub(1).map_or(&local, |s| &copies.maps[s]);
            let got = replay.scene(i).unwrap().local_map;
            assert_eq!(got.raw(), want.raw(), "frame {i}: raw map");
            assert_eq!(got.inflated(), want.inflated(), "frame {i}: inflated map");
            assert_eq!(got.knowledge(), want.knowledge(), "frame {i}: tri-state map");
        }
    }
}
