//! Log-odds occupancy along each beam (SPEC §13 "Local map").
//!
//! Every reading walks its beam from the sensor position with the exact
//! closed-square walk of SPEC §12 ([`CellWalk`]): each cell the beam enters
//! before its end (entry `<` the reading's distance) gets `l_free = −0.4`,
//! except the hit cell itself, which gets `l_occ = +0.85`; values are clamped
//! to `[−2, +3.5]`. A cell is *occupied* at `≥ +0.85`, *free* at `≤ −0.4`,
//! *unknown* in between (every cell starts at 0, unknown).
//!
//! - A reading with no return (`None`: nothing within the max range, or a
//!   dropout) carves its whole beam up to the max range: "nothing there" is
//!   what a no-return says. A dropout in front of a wall therefore carves
//!   the wall cell once (−0.4); a wall seen by several beams stays occupied,
//!   one seen once becomes unknown until the next hit.
//! - A mover's return carves up to the mover and marks nothing (no ghost
//!   trails, SPEC §12).
//! - Beams are applied one after another in reading order, so a cell near
//!   the robot is carved by many beams of one scan: a phantom (a false hit
//!   in free space) next to the robot is gone after one scan, one farther
//!   away after a few.
//!
//! - The robot's own footprint at the scan pose is known free: every cell
//!   whose closed square meets the disc is set to the free clamp (−2). The
//!   mission only scans from poses the exact collision judge let the robot
//!   reach, where no occupied square touches the disc, so this never erases
//!   an obstacle; it erases phantoms under the robot, which would otherwise
//!   block its own start.
//!
//! Values are stored as integers in steps of 0.05 ([`STEPS_PER_UNIT`]):
//! `l_free = −8`, `l_occ = +17`, the clamp `[−40, +70]`, so sums and
//! thresholds are exact and the same on every machine.

use crate::grid::CellState;
use crate::math::{Point, Real};
use crate::sensor::Scan;
use crate::traverse::{CellWalk, clip_to_box};

/// Stored steps per unit of natural log-odds (one step is 0.05).
pub const STEPS_PER_UNIT: Real = 20.0;
/// Added to a cell a beam crosses: −0.4.
const L_FREE: i8 = -8;
/// Added to the hit cell: +0.85.
const L_OCC: i8 = 17;
/// Lower clamp: −2.
const L_MIN: i8 = -40;
/// Upper clamp: +3.5.
const L_MAX: i8 = 70;
/// Occupied at or above +0.85.
const OCCUPIED_AT: i8 = 17;
/// Free at or below −0.4.
const FREE_AT: i8 = -8;

/// The tri-state a stored value means.
#[inline]
fn state_of(value: i8) -> CellState {
    if value >= OCCUPIED_AT {
        CellState::Occupied
    } else if value <= FREE_AT {
        CellState::Free
    } else {
        CellState::Unknown
    }
}

/// Per-cell log-odds of one map (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LogOdds {
    width: usize,
    height: usize,
    values: Vec<i8>,
    /// Per cell: already listed in `touched` during the current scan.
    listed: Vec<bool>,
    /// Cells whose state changed at least once during the current scan,
    /// with their state before it.
    touched: Vec<(usize, CellState)>,
}

impl LogOdds {
    /// All cells at 0 (unknown).
    pub(crate) fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            values: vec![0; width * height],
            listed: vec![false; width * height],
            touched: Vec::new(),
        }
    }

    /// The log-odds of cell `index` (row-major), natural units.
    pub(crate) fn value(&self, index: usize) -> Real {
        Real::from(self.values[index]) / STEPS_PER_UNIT
    }

    #[inline(always)]
    fn add(&mut self, index: usize, delta: i8) {
        let old = self.values[index];
        let new = old.saturating_add(delta).clamp(L_MIN, L_MAX);
        if new == old {
            return;
        }
        self.values[index] = new;
        let before = state_of(old);
        if before != state_of(new) && !self.listed[index] {
            self.listed[index] = true;
            self.touched.push((index, before));
        }
    }

    /// Sets every cell whose closed square meets the disc of `radius`
    /// around `centre` to the free clamp.
    fn clear_footprint(&mut self, centre: Point, radius: Real) {
        let (width, height) = (self.width as Real, self.height as Real);
        let lo = |v: Real| (v - radius).floor().max(0.0);
        let (c0, r0) = (lo(centre.x), lo(centre.y));
        let (c1, r1) = ((centre.x + radius).floor().min(width - 1.0), (centre.y + radius).floor().min(height - 1.0));
        if !(c0 <= c1 && r0 <= r1) {
            return;
        }
        for row in r0 as usize..=r1 as usize {
            for col in c0 as usize..=c1 as usize {
                let dx = (col as Real - centre.x).max(centre.x - (col + 1) as Real).max(0.0);
                let dy = (row as Real - centre.y).max(centre.y - (row + 1) as Real).max(0.0);
                if dx * dx + dy * dy <= radius * radius {
                    let index = row * self.width + col;
                    self.add(index, L_MIN - self.values[index]);
                }
            }
        }
    }

    /// Applies every reading of `scan` (module docs) and calls
    /// `changed(index, new_state)` once for every cell whose tri-state
    /// differs from before the scan, in the order of their first change.
    /// `radius` is the robot's footprint radius, cells (module docs).
    pub(crate) fn integrate(&mut self, scan: &Scan, radius: Real, mut changed: impl FnMut(usize, CellState)) {
        let origin = scan.pose().position();
        let (width, height) = (self.width, self.height);
        for i in 0..scan.readings().len() {
            let dir = scan.direction(i);
            let (end, hit) = match scan.reading(i) {
                Some(hit) => (hit.distance, hit.cell().filter(|&(c, r)| c < width && r < height)),
                None => (scan.max_range(), None),
            };
            let hit_index = hit.map(|(c, r)| r * width + c);
            if let Some((t0, t1)) = clip_to_box(origin, dir, end, width, height) {
                for touch in CellWalk::new(origin, dir, t0, t1) {
                    if touch.t >= end {
                        break;
                    }
                    if touch.col < 0 || touch.row < 0 || touch.col as usize >= width || touch.row as usize >= height {
                        continue;
                    }
                    let index = touch.row as usize * width + touch.col as usize;
                    if Some(index) != hit_index {
                        self.add(index, L_FREE);
                    }
                }
            }
            if let Some(index) = hit_index {
                self.add(index, L_OCC);
            }
        }
        self.clear_footprint(origin, radius);
        for (index, before) in std::mem::take(&mut self.touched) {
            self.listed[index] = false;
            let now = state_of(self.values[index]);
            if now != before {
                changed(index, now);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use crate::math::Pose;
    use crate::sensor::{RangeSensor, SensorModel};

    #[test]
    fn thresholds_and_clamp_follow_the_spec_values() {
        let unit = |v: i8| Real::from(v) / STEPS_PER_UNIT;
        assert_eq!((unit(L_FREE), unit(L_OCC), unit(FREE_AT), unit(OCCUPIED_AT)), (-0.4, 0.85, -0.4, 0.85));
        assert_eq!((unit(L_MIN), unit(L_MAX)), (-2.0, 3.5));
        assert_eq!(state_of(0), CellState::Unknown);
        assert_eq!(state_of(L_OCC), CellState::Occupied);
        assert_eq!(state_of(L_OCC - 1), CellState::Unknown);
        assert_eq!(state_of(L_FREE), CellState::Free);
        assert_eq!(state_of(L_FREE + 1), CellState::Unknown);
        // One hit after one carve: 0.45, unknown; a second hit: occupied.
        assert_eq!(state_of(L_FREE + L_OCC), CellState::Unknown);
        assert_eq!(state_of(L_FREE + 2 * L_OCC), CellState::Occupied);
    }

    #[test]
    fn a_scan_carves_up_to_the_hit_and_marks_it() {
        // A corridor one row high, wall at column 6; the sensor at (0.5, 0.5).
        let grid = OccupancyGrid::from_ascii("......#..").unwrap();
        let sensor = RangeSensor::new(&grid, 20.0, SensorModel::Beams).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        let mut odds = LogOdds::new(9, 1);
        let mut changes = Vec::new();
        odds.integrate(&scan, 0.0, |i, s| changes.push((i, s)));
        let states: Vec<CellState> = (0..9).map(|i| state_of(odds.values[i])).collect();
        use CellState::{Free as F, Occupied as O, Unknown as U};
        assert_eq!(states, [F, F, F, F, F, F, O, U, U]);
        assert_eq!(changes.len(), 7, "each changed cell listed once");
        assert!(odds.values[..6].iter().all(|&v| v < 0) && odds.value(6) >= 0.85);
    }
}
