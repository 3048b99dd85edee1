//! Log-odds occupancy along each beam (SPEC §13 "Local map").
//!
//! Every reading walks its beam from the sensor position with the exact
//! closed-square walk of SPEC §12 ([`CellWalk`]): each cell the beam enters
//! before its end (entry `<` the reading's distance) gets `l_free = −0.4`,
//! except the hit cell itself, which gets `l_occ = +0.85`; values are clamped
//! to `[−2, +3.5]`. A cell is *occupied* at `≥ +0.85`, *free* at `≤ −0.4`,
//! *unknown* in between (every cell starts at 0, unknown).
//!
//! - A reading with no return (`None`: nothing within the max range) carves
//!   its whole beam up to the max range: "nothing there" is what a no-return
//!   says. A dropout ([`Scan::is_dropout`]: an invalid measurement, ROS
//!   REP 117's NaN where a no-return is +∞) changes nothing: carving it
//!   would draw free rays through the walls in front of it.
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
use crate::math::{Point, Real, Vector};
use crate::sensor::Scan;
use crate::traverse::{CellWalk, clip_to_box, crossing, simple_axis_at};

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
    /// Blocks of [`BLOCK`] × [`BLOCK`] cells per row of blocks.
    blocks_per_row: usize,
    /// Per block: its cells whose value is not the free clamp. A beam
    /// crosses a block where this is 0 without visiting its cells, since
    /// carving a cell at the clamp changes nothing.
    unsettled: Vec<u16>,
}

/// Side of the blocks whose settled state lets beams skip them, cells (a
/// power of two, at most 16 so a count fits `u16`).
const BLOCK_SHIFT: usize = 4;
const BLOCK: usize = 1 << BLOCK_SHIFT;

/// How far before a block's far edge a skip stops, in units of the ray
/// parameter: the resumed walk then starts inside the block, whatever the
/// rounding of the edge's crossing time.
const SKIP_MARGIN: Real = 1e-7;

/// A reading's beam: direction, carving end (cells), static hit cell.
type Beam = (Vector, Real, Option<(usize, usize)>);

/// What reading `i` of `scan` asks of a map of `width × height` cells: its
/// direction, how far it carves (the hit's distance, or the max range for
/// a no-return) and its static hit cell on the map; `None` for a dropout,
/// which changes nothing (module docs).
fn beam(scan: &Scan, i: usize, width: usize, height: usize) -> Option<Beam> {
    if scan.is_dropout(i) {
        return None;
    }
    let (end, hit) = match scan.reading(i) {
        Some(hit) => (hit.distance, hit.cell().filter(|&(c, r)| c < width && r < height)),
        None => (scan.max_range(), None),
    };
    Some((scan.direction(i), end, hit))
}

impl LogOdds {
    /// All cells at 0 (unknown).
    pub(crate) fn new(width: usize, height: usize) -> Self {
        let blocks_per_row = width.div_ceil(BLOCK);
        let block_rows = height.div_ceil(BLOCK);
        let extent = |index: usize, cells: usize| (cells - index * BLOCK).min(BLOCK);
        let unsettled = (0..block_rows)
            .flat_map(|by| (0..blocks_per_row).map(move |bx| (extent(bx, width) * extent(by, height)) as u16))
            .collect();
        Self {
            width,
            height,
            values: vec![0; width * height],
            listed: vec![false; width * height],
            touched: Vec::new(),
            blocks_per_row,
            unsettled,
        }
    }

    /// The log-odds of cell `index` (row-major), natural units.
    pub(crate) fn value(&self, index: usize) -> Real {
        Real::from(self.values[index]) / STEPS_PER_UNIT
    }

    /// The block of cell `(col, row)`.
    #[inline(always)]
    fn block_of(&self, col: usize, row: usize) -> usize {
        (row >> BLOCK_SHIFT) * self.blocks_per_row + (col >> BLOCK_SHIFT)
    }

    /// Adds `delta` to cell `(col, row)` (row-major `index`), clamped.
    #[inline(always)]
    fn add(&mut self, index: usize, col: usize, row: usize, delta: i8) {
        let old = self.values[index];
        let new = old.saturating_add(delta).clamp(L_MIN, L_MAX);
        if new == old {
            return;
        }
        self.values[index] = new;
        if old == L_MIN || new == L_MIN {
            let block = self.block_of(col, row);
            if new == L_MIN {
                self.unsettled[block] -= 1;
            } else {
                self.unsettled[block] += 1;
            }
        }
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
                    self.add(index, col, row, L_MIN - self.values[index]);
                }
            }
        }
    }

    /// Applies every reading of `scan` (module docs) and calls
    /// `changed(index, new_state)` once for every cell whose tri-state
    /// differs from before the scan, in the order of their first change.
    /// `radius` is the robot's footprint radius, cells (module docs).
    pub(crate) fn integrate(&mut self, scan: &Scan, radius: Real, changed: impl FnMut(usize, CellState)) {
        let origin = scan.pose().position();
        let (width, height) = (self.width, self.height);
        for (dir, end, hit) in (0..scan.readings().len()).filter_map(|i| beam(scan, i, width, height)) {
            let hit_index = hit.map(|(c, r)| r * width + c);
            if let Some((t0, t1)) = clip_to_box(origin, dir, end, width, height) {
                self.carve(origin, dir, t0, t1, end, hit_index);
            }
            if let Some((c, r)) = hit {
                self.add(r * width + c, c, r, L_OCC);
            }
        }
        self.clear_footprint(origin, radius);
        self.report_changes(changed);
    }

    /// Calls `changed(index, new_state)` for every cell listed in
    /// `touched` whose tri-state differs from before the scan, and empties
    /// the list.
    fn report_changes(&mut self, mut changed: impl FnMut(usize, CellState)) {
        for (index, before) in std::mem::take(&mut self.touched) {
            self.listed[index] = false;
            let now = state_of(self.values[index]);
            if now != before {
                changed(index, now);
            }
        }
    }

    /// Carves one beam: `l_free` for every cell of the map the walk over
    /// `[t0, t1]` touches with an entry before `end`, but the hit cell.
    ///
    /// The usual one-cell steps follow the [`CellWalk`] arithmetic (same
    /// crossing times, same cells); a block whose cells all sit at the free
    /// clamp is crossed in one step (carving them would change nothing),
    /// and at a grid corner or for a ray along a grid line the walk itself
    /// takes over ([`LogOdds::carve_walk`]). A unit test compares every
    /// value with the plain walk's.
    fn carve(&mut self, origin: Point, dir: Vector, t0: Real, t1: Real, end: Real, hit: Option<usize>) {
        let (w, h) = (self.width as u64, self.height as u64);
        let step_x = if dir.x > 0.0 { 1 } else { -1 };
        let step_y = if dir.y > 0.0 { 1 } else { -1 };
        let mut t_now = t0;
        'restart: loop {
            let (Some((mut col, x_start, mut tx)), Some((mut row, y_start, mut ty))) =
                (simple_axis_at(origin.x, dir.x, t_now), simple_axis_at(origin.y, dir.y, t_now))
            else {
                return self.carve_walk(origin, dir, (t0, t_now, t1), end, hit, None);
            };
            // `+ 0.0` as in the walk: a `-0.0` entry becomes `0.0`.
            let mut t_cell = t0.max(x_start).max(y_start) + 0.0;
            loop {
                if t_cell >= end {
                    return;
                }
                // One unsigned compare per axis: a negative index wraps
                // to a huge one.
                if (col as u64) < w && (row as u64) < h {
                    let (c, r) = (col as usize, row as usize);
                    let index = r * self.width + c;
                    let settled = self.values[index] == L_MIN;
                    if settled && self.unsettled[self.block_of(c, r)] == 0 {
                        let far = |cell: i64, step: i64| {
                            let first = (cell >> BLOCK_SHIFT) << BLOCK_SHIFT;
                            if step > 0 { first + BLOCK as i64 } else { first }
                        };
                        let t_exit = crossing(far(col, step_x), origin.x, dir.x).min(crossing(
                            far(row, step_y),
                            origin.y,
                            dir.y,
                        )) - SKIP_MARGIN;
                        if t_exit > t_now {
                            if t_exit >= end || t_exit > t1 {
                                return;
                            }
                            t_now = t_exit;
                            continue 'restart;
                        }
                    }
                    if !settled && Some(index) != hit {
                        self.add(index, c, r, L_FREE);
                    }
                }
                if tx == ty {
                    return self.carve_walk(origin, dir, (t0, tx, t1), end, hit, Some((col, row)));
                }
                let t = tx.min(ty);
                if t.is_nan() || t > t1 {
                    return;
                }
                if tx < ty {
                    col += step_x;
                    tx = crossing(if step_x > 0 { col + 1 } else { col }, origin.x, dir.x);
                } else {
                    row += step_y;
                    ty = crossing(if step_y > 0 { row + 1 } else { row }, origin.y, dir.y);
                }
                (t_now, t_cell) = (t, t);
            }
        }
    }

    /// The rest of a beam by the walk itself, resumed at `t_at` of
    /// `(t0, t_at, t1)`: every cell active at `t_at` or later with an entry
    /// before `end`, but the hit cell and `done` (a cell [`LogOdds::carve`]
    /// has carved already; the others active at `t_at` are untouched or
    /// settled).
    fn carve_walk(
        &mut self,
        origin: Point,
        dir: Vector,
        (t0, t_at, t1): (Real, Real, Real),
        end: Real,
        hit: Option<usize>,
        done: Option<(i64, i64)>,
    ) {
        for touch in CellWalk::resume(origin, dir, t0, t_at, t1) {
            if touch.t >= end {
                break;
            }
            let outside = touch.col < 0 || touch.row < 0;
            if outside || touch.col as usize >= self.width || touch.row as usize >= self.height {
                continue;
            }
            if done == Some((touch.col, touch.row)) {
                continue;
            }
            let (c, r) = (touch.col as usize, touch.row as usize);
            let index = r * self.width + c;
            if Some(index) != hit {
                self.add(index, c, r, L_FREE);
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
    #[test]
    fn a_no_return_carves_to_the_max_range_and_a_dropout_changes_nothing() {
        use crate::sensor::SensorNoise;
        use rand::SeedableRng;
        // A free row; the beam along +x sees nothing within range 4.
        let grid = OccupancyGrid::from_ascii("........").unwrap();
        let sensor = RangeSensor::new(&grid, 4.0, SensorModel::Beams).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        assert!(scan.reading(359).is_none() && !scan.is_dropout(359));
        let mut odds = LogOdds::new(8, 1);
        odds.integrate(&scan, 0.0, |_, _| {});
        let states: Vec<CellState> = (0..8).map(|i| state_of(odds.values[i])).collect();
        use CellState::{Free as F, Unknown as U};
        assert_eq!(states, [F, F, F, F, F, U, U, U], "carved up to the max range, x = 4.5");
        // Every reading lost: nothing changes (no footprint here, radius 0).
        SensorNoise::new(0.0, 1.0, 0.0).unwrap().apply(&mut scan, 8, 1, &mut rand_chacha::ChaCha8Rng::seed_from_u64(3));
        assert!((0..360).all(|i| scan.is_dropout(i)));
        let before = odds.clone();
        let mut changes = 0;
        odds.integrate(&scan, 0.0, |_, _| changes += 1);
        assert_eq!((odds.values == before.values, changes), (true, 0));
    }
}

/// The fast carving against the plain walk, value for value.
#[cfg(test)]
mod carve_tests {
    use super::*;
    use crate::grid::{Occupancy, OccupancyGrid};
    use crate::math::Pose;
    use crate::sensor::{RangeSensor, SensorModel, SensorNoise};
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// [`LogOdds::integrate`] with every beam walked cell by cell by the
    /// [`CellWalk`] (the definition of the model, module docs).
    fn integrate_plainly(odds: &mut LogOdds, scan: &Scan, radius: Real, changed: &mut Vec<(usize, CellState)>) {
        let origin = scan.pose().position();
        let (width, height) = (odds.width, odds.height);
        for (dir, end, hit) in (0..scan.readings().len()).filter_map(|i| beam(scan, i, width, height)) {
            if let Some((t0, t1)) = clip_to_box(origin, dir, end, width, height) {
                for touch in CellWalk::new(origin, dir, t0, t1) {
                    if touch.t >= end {
                        break;
                    }
                    if touch.col < 0 || touch.row < 0 || touch.col as usize >= width || touch.row as usize >= height {
                        continue;
                    }
                    let (c, r) = (touch.col as usize, touch.row as usize);
                    if hit != Some((c, r)) {
                        odds.add(r * width + c, c, r, L_FREE);
                    }
                }
            }
            if let Some((c, r)) = hit {
                odds.add(r * width + c, c, r, L_OCC);
            }
        }
        odds.clear_footprint(origin, radius);
        odds.report_changes(|index, now| changed.push((index, now)));
    }

    /// A seeded map of scattered blocked cells and a few walls.
    fn map(w: usize, h: usize, seed: u64) -> OccupancyGrid {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut cells = vec![0u8; w * h];
        for cell in cells.iter_mut() {
            *cell = u8::from(rand::RngExt::random_bool(&mut rng, 0.002));
        }
        for _ in 0..3 {
            let row = rand::RngExt::random_range(&mut rng, 0..h);
            let (from, to) = (rand::RngExt::random_range(&mut rng, 0..w), rand::RngExt::random_range(&mut rng, 0..w));
            for col in from.min(to)..from.max(to) {
                cells[row * w + col] = 1;
            }
        }
        OccupancyGrid::from_cells(w, h, cells).unwrap()
    }

    /// Scans a walk of poses (some on cell centres and corners, where beams
    /// pass exact grid corners), noisy so that phantoms come and go, and
    /// checks after each scan that both integrations agree on every value,
    /// every reported change and every block count.
    /// Returns how many blocks ended settled.
    fn check(seed: u64, poses: usize) -> usize {
        let (w, h) = (90, 70);
        let grid = map(w, h, seed);
        let sensor = RangeSensor::new(&grid, 60.0, SensorModel::Beams).unwrap();
        let noise = SensorNoise::new(0.5, 0.02, 0.03).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        let (mut fast, mut plain) = (LogOdds::new(w, h), LogOdds::new(w, h));
        let mut scan = Scan::new();
        for k in 0..poses {
            let (x, y) = (
                rand::RngExt::random_range(&mut rng, 20..70) as Real,
                rand::RngExt::random_range(&mut rng, 15..55) as Real,
            );
            let pose = match k % 3 {
                0 => Pose::new(x + 0.5, y + 0.5, 0.0),
                1 => Pose::new(x, y, std::f64::consts::FRAC_PI_4),
                _ => Pose::new(
                    x + rand::RngExt::random::<f64>(&mut rng),
                    y + 0.3,
                    rand::RngExt::random::<f64>(&mut rng) * 6.0,
                ),
            };
            if grid.is_blocked(pose.x as usize, pose.y as usize) {
                continue;
            }
            sensor.sweep(pose, &[], &mut scan);
            noise.apply(&mut scan, w, h, &mut rng);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            fast.integrate(&scan, 1.5, |i, s| a.push((i, s)));
            integrate_plainly(&mut plain, &scan, 1.5, &mut b);
            assert_eq!(a, b, "seed {seed}, scan {k} at {pose:?}: reported changes");
            assert!(fast.values == plain.values, "seed {seed}, scan {k} at {pose:?}: values");
            assert_eq!(fast.unsettled, plain.unsettled, "seed {seed}, scan {k}: block counts");
        }
        fast.unsettled.iter().filter(|&&n| n == 0).count()
    }

    #[test]
    fn fast_carving_equals_the_plain_walk_on_seeded_maps() {
        let settled: usize = (0..12).map(|seed| check(seed, 40)).sum();
        assert!(settled >= 12, "the skips were exercised: {settled} settled blocks");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn fast_carving_equals_the_plain_walk(seed in any::<u64>()) {
            check(seed, 25);
        }
    }
}
