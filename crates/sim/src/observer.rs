//! Observer hooks of the mission loop: pictures, traces and tests attach
//! here without touching the loop. Every hook has a no-op default.

use indoorsim_core::kinematics::MotionSegment;
use indoorsim_core::sensor::Scan;
use indoorsim_core::{LocalMap, Point, Real};
use indoorsim_planners::{Plan, PlanError};

use crate::mission::{MissionState, Outcome};

/// What happened in one transition of a [`crate::Mission`].
#[derive(Debug)]
#[non_exhaustive]
pub enum MissionEvent<'a> {
    /// The robot sensed and the local map was updated.
    Sensed {
        /// Simulated time, seconds.
        time_s: Real,
        /// The scan just taken.
        scan: &'a Scan,
        /// The local map after the update.
        local_map: &'a LocalMap,
    },
    /// A planner call returned a route.
    Planned {
        /// Simulated time at which the route starts, seconds.
        time_s: Real,
        /// The plan (route, stats, optional tree).
        plan: &'a Plan,
    },
    /// A planner call failed; the mission ends.
    PlanFailed {
        /// Simulated time, seconds.
        time_s: Real,
        /// The failure.
        error: &'a PlanError,
    },
    /// The robot executed one motion command (a turn or a straight travel).
    Moved {
        /// The timed motion (cells, radians, seconds).
        segment: &'a MotionSegment,
    },
    /// The robot reached the route point it was travelling to.
    ControlPointReached {
        /// Index of the point in the current route.
        index: usize,
    },
    /// A scan taken mid-segment found the rest of the segment blocked: the
    /// robot stops where it is and replans (sensing while moving, SPEC §13).
    Stopped {
        /// Simulated time, seconds.
        time_s: Real,
        /// Where the robot stopped, cells.
        position: Point,
    },
    /// Where the people were when the robot sensed (only with people;
    /// reported just before that scan's [`MissionEvent::Sensed`]).
    People {
        /// Simulated time, seconds.
        time_s: Real,
        /// Every person in the world then, as disc movers (centre, velocity, radius; cells).
        people: &'a [indoorsim_core::MoverState],
    },
    /// The mission ended.
    Finished {
        /// How it ended.
        outcome: &'a Outcome,
    },
}

/// Receives every [`MissionEvent`] and each state transition of a mission.
pub trait MissionObserver {
    /// Called for every event, in order.
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        let _ = event;
    }

    /// Called after every `step()`, with the state left and the state entered.
    fn on_transition(&mut self, from: &MissionState, to: &MissionState) {
        let _ = (from, to);
    }
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoObserver;

impl MissionObserver for NoObserver {}
