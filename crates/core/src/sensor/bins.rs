//! The bins model (the source study's method, SPEC §12).
//!
//! Bin `i` is the closed sector of relative bearings
//! `[(i + 0.5)°, (i + 1.5)°]` around reading `i`'s direction `θ + (i + 1)°`.
//! The *angular extent* of a closed square (or a mover) seen from the sensor
//! position `p` is the set of directions `u` for which the open ray
//! `{p + s·u : s > 0}` meets it: every direction when `p` is strictly inside,
//! a closed half-circle when `p` lies on an edge, a quarter at a corner, the
//! closed cone between its two silhouette corners otherwise. Each blocked cell
//! whose nearest point is within max range enters every bin its extent
//! overlaps (a shared boundary direction counts for both bins), at the
//! distance of its nearest point; per bin the nearest wins, ties by smallest
//! `(row, col)`. Movers enter bins the same way (disc: centre bearing
//! `± asin(r / |pc|)`), and win a bin only when strictly nearer than its
//! static entry. The map edge does not bound this model.

use std::f64::consts::TAU;

use super::{Hit, HitKind, READINGS, Scan, SweepStats, check_range, pose_is_finite};
use crate::error::CoreError;
use crate::grid::{Occupancy, OccupancyGrid};
use crate::math::{Point, Pose, Real, wrap_angle};
use crate::obstacles::{MoverShape, MoverState};

/// The bins model prepared for one static map: the blocked cells listed per
/// row (sorted columns), so a sweep visits only the rows and column ranges
/// within max range.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Pose};
/// use indoorsim_core::sensor::{BinSensor, HitKind, Scan};
/// let grid = OccupancyGrid::from_ascii("
///     .....
///     ....#
///     .....
/// ").unwrap();
/// let sensor = BinSensor::new(&grid, 10.0).unwrap();
/// let mut scan = Scan::new();
/// sensor.sweep(Pose::new(1.5, 1.5, 0.0), &[], &mut scan);
/// // The cell (4, 1) spans bearings ±11.3°: it fills the bins -11°..=11°.
/// let ahead = scan.reading(359).unwrap();
/// assert_eq!((ahead.kind, ahead.distance), (HitKind::Static { col: 4, row: 1 }, 2.5));
/// assert!(scan.reading(10).is_some() && scan.reading(11).is_none());
/// assert!(scan.reading(348).is_some() && scan.reading(347).is_none());
/// ```
#[derive(Debug, Clone)]
pub struct BinSensor {
    width: usize,
    height: usize,
    /// `cols[row_start[r]..row_start[r + 1]]` are the blocked columns of row `r`.
    row_start: Vec<usize>,
    cols: Vec<u32>,
    max_range: Real,
}

/// Which bins an angular extent covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Extent {
    /// Every direction (the sensor is inside).
    Full,
    /// From absolute angle `start` counter-clockwise (toward `+y`) over `arc`
    /// radians, `0 ≤ arc ≤ π`.
    Arc { start: Real, arc: Real },
}

/// Distance from `v` to the interval `[lo, hi]` (0 inside).
#[inline(always)]
fn gap(v: Real, lo: Real, hi: Real) -> Real {
    (lo - v).max(v - hi).max(0.0)
}

/// Distance from `p` to the nearest point of the closed box
/// `[x0, x1] × [y0, y1]`.
#[inline(always)]
pub(crate) fn box_distance(p: Point, x0: Real, y0: Real, x1: Real, y1: Real) -> Real {
    let (gx, gy) = (gap(p.x, x0, x1), gap(p.y, y0, y1));
    (gx * gx + gy * gy).sqrt()
}

/// The angular extent of the closed box `[x0, x1] × [y0, y1]` seen from `p`,
/// from its two silhouette corners (listed so the arc runs toward `+y`).
pub(crate) fn box_extent(p: Point, x0: Real, y0: Real, x1: Real, y1: Real) -> Extent {
    let left = p.x <= x0;
    let right = !left && p.x >= x1;
    let above = p.y <= y0;
    let below = !above && p.y >= y1;
    let ((sx, sy), (ex, ey)) = match (left, right, above, below) {
        (false, false, false, false) => return Extent::Full,
        (true, _, true, _) => ((x1, y0), (x0, y1)),
        (true, _, false, false) => ((x0, y0), (x0, y1)),
        (true, _, _, true) => ((x0, y0), (x1, y1)),
        (false, false, true, _) => ((x1, y0), (x0, y0)),
        (false, false, _, true) => ((x0, y1), (x1, y1)),
        (_, true, true, _) => ((x1, y1), (x0, y0)),
        (_, true, false, false) => ((x1, y1), (x1, y0)),
        (_, true, _, true) => ((x0, y1), (x1, y0)),
    };
    let start = (sy - p.y).atan2(sx - p.x);
    let end = (ey - p.y).atan2(ex - p.x);
    Extent::Arc { start, arc: (end - start).rem_euclid(TAU) }
}

/// Calls `f(bin)` for every bin the extent overlaps, for heading `theta`.
#[inline]
pub(crate) fn for_each_bin(extent: Extent, theta: Real, mut f: impl FnMut(usize)) {
    let Extent::Arc { start, arc } = extent else {
        (0..READINGS).for_each(f);
        return;
    };
    let lo = wrap_angle(start - theta).to_degrees();
    let hi = lo + arc.to_degrees();
    let first = (lo - 1.5).ceil() as i64;
    let last = (hi - 0.5).floor() as i64;
    if last - first + 1 >= READINGS as i64 {
        (0..READINGS).for_each(f);
        return;
    }
    for i in first..=last {
        f(i.rem_euclid(READINGS as i64) as usize);
    }
}

impl BinSensor {
    /// Prepares the bins model on `grid` with range `max_range` cells
    /// (indexes the blocked cells by row). Fails when `max_range` is not
    /// positive and finite.
    pub fn new(grid: &OccupancyGrid, max_range: Real) -> Result<Self, CoreError> {
        check_range(max_range)?;
        let (width, height) = (grid.width(), grid.height());
        let mut row_start = Vec::with_capacity(height + 1);
        let mut cols = Vec::new();
        for r in 0..height {
            row_start.push(cols.len());
            cols.extend((0..width).filter(|&c| grid.is_blocked(c, r)).map(|c| c as u32));
        }
        row_start.push(cols.len());
        Ok(Self { width, height, row_start, cols, max_range })
    }

    /// The max range, cells.
    pub fn max_range(&self) -> Real {
        self.max_range
    }

    /// Sweeps all 360 bins from `pose` among `movers` into `scan`.
    pub fn sweep(&self, pose: Pose, movers: &[MoverState], scan: &mut Scan) {
        scan.reset(pose, self.max_range);
        if !pose_is_finite(&pose) {
            return;
        }
        let p = pose.position();
        let range = self.max_range;
        // Per bin: (distance, row, col) of the best static cell.
        let mut best = [(Real::INFINITY, u32::MAX, u32::MAX); READINGS];
        let mut visited = 0u64;
        let r_lo = (p.y - range - 1.0).floor().clamp(0.0, self.height as Real) as usize;
        let r_hi = (p.y + range + 1.0).floor().clamp(-1.0, self.height as Real - 1.0);
        if r_hi >= 0.0 {
            for r in r_lo..=r_hi as usize {
                let (y0, y1) = (r as Real, r as Real + 1.0);
                let gy = gap(p.y, y0, y1);
                if gy > range {
                    continue;
                }
                let half = (range * range - gy * gy).sqrt();
                let c_lo = (p.x - half - 1.0).floor().max(0.0);
                let c_hi = (p.x + half + 1.0).floor();
                if c_hi < 0.0 || c_lo >= self.width as Real {
                    continue;
                }
                let row = &self.cols[self.row_start[r]..self.row_start[r + 1]];
                let from = row.partition_point(|&c| Real::from(c) < c_lo);
                for &c in &row[from..] {
                    if Real::from(c) > c_hi {
                        break;
                    }
                    let (x0, x1) = (Real::from(c), Real::from(c) + 1.0);
                    let d = box_distance(p, x0, y0, x1, y1);
                    if d > range {
                        continue;
                    }
                    visited += 1;
                    let key = (d, r as u32, c);
                    for_each_bin(box_extent(p, x0, y0, x1, y1), pose.theta, |b| {
                        if key < best[b] {
                            best[b] = key;
                        }
                    });
                }
            }
        }
        let mut mover_best = [(Real::INFINITY, usize::MAX); READINGS];
        for m in movers {
            let Some((d, extent)) = mover_extent(m, p) else { continue };
            if d > range {
                continue;
            }
            for_each_bin(extent, pose.theta, |b| {
                if d < mover_best[b].0 {
                    mover_best[b] = (d, m.id);
                }
            });
        }
        for (i, reading) in scan.readings.iter_mut().enumerate() {
            let (d, r, c) = best[i];
            let (dm, id) = mover_best[i];
            *reading = if dm < d {
                Some(Hit { distance: dm, kind: HitKind::Mover { id } })
            } else if d.is_finite() {
                Some(Hit { distance: d, kind: HitKind::Static { col: c as usize, row: r as usize } })
            } else {
                None
            };
        }
        scan.stats = SweepStats { cells_visited: visited, field_lookups: 0 };
    }
}

/// Nearest-point distance and angular extent of a mover seen from `p`;
/// `None` for a mover with non-finite or negative size or position.
pub(crate) fn mover_extent(m: &MoverState, p: Point) -> Option<(Real, Extent)> {
    if !(m.center.x.is_finite() && m.center.y.is_finite()) {
        return None;
    }
    match m.shape {
        MoverShape::Disc { radius } => {
            if !(radius >= 0.0 && radius.is_finite()) {
                return None;
            }
            let v = m.center - p;
            let dist = v.norm();
            if dist <= radius {
                return Some((0.0, Extent::Full));
            }
            let half = (radius / dist).asin();
            Some((dist - radius, Extent::Arc { start: v.y.atan2(v.x) - half, arc: 2.0 * half }))
        }
        MoverShape::Box { half_width, half_height } => {
            if !(half_width >= 0.0 && half_height >= 0.0 && half_width.is_finite() && half_height.is_finite()) {
                return None;
            }
            let (x0, x1) = (m.center.x - half_width, m.center.x + half_width);
            let (y0, y1) = (m.center.y - half_height, m.center.y + half_height);
            Some((box_distance(p, x0, y0, x1, y1), box_extent(p, x0, y0, x1, y1)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;
    use indoorsim_testkit::FloorPlan;
    use proptest::prelude::*;

    /// Independent reference for one bin: whether the closed wedge of bin
    /// `i` (apex `p`) meets the closed square of `(c, r)` at some `s > 0`:
    /// a square corner lies in the wedge, or a wedge boundary ray hits the
    /// square (slab test), or `p` is strictly inside.
    fn wedge_meets_square(p: Point, theta: Real, i: usize, c: usize, r: usize) -> bool {
        let (x0, y0, x1, y1) = (c as Real, r as Real, c as Real + 1.0, r as Real + 1.0);
        if p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1 {
            return true;
        }
        let w0 = theta + (i as Real + 0.5).to_radians();
        let width = 1f64.to_radians();
        for (cx, cy) in [(x0, y0), (x1, y0), (x0, y1), (x1, y1)] {
            if (cx, cy) == (p.x, p.y) {
                continue;
            }
            let rel = ((cy - p.y).atan2(cx - p.x) - w0).rem_euclid(TAU);
            if rel <= width {
                return true;
            }
        }
        for a in [w0, w0 + width] {
            let d = Vector::new(a.cos(), a.sin());
            let axis = |o: Real, d: Real, lo: Real, hi: Real| -> Option<(Real, Real)> {
                if d == 0.0 {
                    return (o >= lo && o <= hi).then_some((Real::NEG_INFINITY, Real::INFINITY));
                }
                let (a, b) = ((lo - o) / d, (hi - o) / d);
                Some((a.min(b), a.max(b)))
            };
            if let (Some((a0, a1)), Some((b0, b1))) = (axis(p.x, d.x, x0, x1), axis(p.y, d.y, y0, y1)) {
                let (t_in, t_out) = (a0.max(b0), a1.min(b1));
                if t_in <= t_out && t_out > 0.0 {
                    return true;
                }
            }
        }
        false
    }

    /// Brute force over every cell and every bin.
    fn reference(grid: &OccupancyGrid, pose: Pose, range: Real) -> Vec<Option<(Real, usize, usize)>> {
        let p = pose.position();
        (0..READINGS)
            .map(|i| {
                let mut best: Option<(Real, usize, usize)> = None;
                for r in 0..grid.height() {
                    for c in 0..grid.width() {
                        if !grid.is_blocked(c, r) {
                            continue;
                        }
                        let gx = (c as Real - p.x).max(p.x - (c as Real + 1.0)).max(0.0);
                        let gy = (r as Real - p.y).max(p.y - (r as Real + 1.0)).max(0.0);
                        let d = (gx * gx + gy * gy).sqrt();
                        if d > range || !wedge_meets_square(p, pose.theta, i, c, r) {
                            continue;
                        }
                        if best.is_none_or(|(bd, bc, br)| (d, r, c) < (bd, br, bc)) {
                            best = Some((d, c, r));
                        }
                    }
                }
                best
            })
            .collect()
    }

    fn grid_from(w: usize, h: usize, seed: u64, density: u64) -> OccupancyGrid {
        let plan = FloorPlan::scatter(w, h, density as usize, seed);
        OccupancyGrid::from_cells(w, h, plan.cells).unwrap()
    }

    fn coord(max: u32) -> impl Strategy<Value = Real> {
        prop_oneof![
            (0..=2 * max).prop_map(|v| Real::from(v) * 0.5 + 0.25),
            0.0..Real::from(max),
            (0..=max).prop_map(Real::from),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(120))]

        #[test]
        fn bins_match_brute_force_over_every_cell(
            w in 2usize..12, h in 2usize..12, seed in any::<u64>(), density in 0u64..40,
            x in coord(12), y in coord(12), theta in prop_oneof![Just(0.0), Just(0.3), -7.0..7.0f64],
            range in prop_oneof![Just(30.0), 0.5..10.0f64],
        ) {
            let grid = grid_from(w, h, seed, density);
            let sensor = BinSensor::new(&grid, range).unwrap();
            let pose = Pose::new(x, y, theta);
            let mut scan = Scan::new();
            sensor.sweep(pose, &[], &mut scan);
            let expected = reference(&grid, pose, range);
            for (i, e) in expected.iter().enumerate() {
                let got = scan.reading(i).map(|h| (h.distance, h.cell().unwrap()));
                match (e, got) {
                    (None, None) => {}
                    (Some((d, c, r)), Some((gd, cell))) => {
                        prop_assert_eq!(cell, (*c, *r), "bin {}", i);
                        prop_assert!((d - gd).abs() <= 1e-9);
                    }
                    other => prop_assert!(false, "bin {}: reference/got {:?}", i, other),
                }
            }
        }
    }

    #[test]
    fn near_wall_hides_the_wall_behind_it() {
        let grid = OccupancyGrid::from_ascii(
            "
            ........#..
            ........#..
            ....#...#..
            ........#..
            ........#..",
        )
        .unwrap();
        let mut scan = Scan::new();
        BinSensor::new(&grid, 30.0).unwrap().sweep(Pose::new(0.5, 2.5, 0.0), &[], &mut scan);
        // Straight ahead the near cell (4, 2) (bearings ±8.1°) hides the wall.
        let hit = scan.reading(359).unwrap();
        assert_eq!((hit.kind, hit.distance), (HitKind::Static { col: 4, row: 2 }, 3.5));
        assert_eq!(scan.reading(6).unwrap().kind, HitKind::Static { col: 4, row: 2 });
        // At 9° the wall shows: (8, 3) spans bearings [3.4°, 11.3°].
        assert_eq!(scan.reading(8).unwrap().kind, HitKind::Static { col: 8, row: 3 });
    }

    #[test]
    fn tie_between_equidistant_cells_goes_to_smaller_row_then_column() {
        let grid = OccupancyGrid::from_ascii(
            "
            .....
            .#...
            .....
            .....",
        )
        .unwrap();
        let sensor = BinSensor::new(&grid, 10.0).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(2.0, 2.0, 0.0), &[], &mut scan);
        // p is the bottom-right corner of (1, 1): distance 0 over bearings
        // [180°, 270°], i.e. readings 179..=269.
        let hit = scan.reading(224).unwrap();
        assert_eq!((hit.kind, hit.distance), (HitKind::Static { col: 1, row: 1 }, 0.0));
        assert!(scan.reading(178).is_none() && scan.reading(179).is_some());
        assert!(scan.reading(269).is_some() && scan.reading(270).is_none());
        let mut g2 = grid.clone();
        g2.set_state(2, 1, crate::grid::CellState::Occupied); // bearings [270°, 360°]
        g2.set_state(1, 2, crate::grid::CellState::Occupied); // bearings [90°, 180°]
        BinSensor::new(&g2, 10.0).unwrap().sweep(Pose::new(2.0, 2.0, 0.0), &[], &mut scan);
        // Bin 269 (270°): (1, 1) and (2, 1) tie at 0; same row, smaller column.
        assert_eq!(scan.reading(269).unwrap().kind, HitKind::Static { col: 1, row: 1 });
        // Bin 179 (180°): (1, 1) and (1, 2) tie at 0; smaller row.
        assert_eq!(scan.reading(179).unwrap().kind, HitKind::Static { col: 1, row: 1 });
        assert_eq!(scan.reading(89).unwrap().kind, HitKind::Static { col: 1, row: 2 });
        assert_eq!(scan.reading(300).unwrap().kind, HitKind::Static { col: 2, row: 1 });
    }

    #[test]
    fn movers_enter_bins_by_angular_extent_and_ties_go_to_static() {
        let grid = OccupancyGrid::from_ascii("..........\n..........\n.........#").unwrap();
        let sensor = BinSensor::new(&grid, 30.0).unwrap();
        let mut scan = Scan::new();
        let pose = Pose::new(0.5, 1.5, 0.0);
        let disc = MoverState {
            id: 7,
            shape: MoverShape::Disc { radius: 1.0 },
            center: Point::new(5.5, 1.5),
            velocity: Vector::zeros(),
        };
        sensor.sweep(pose, &[disc], &mut scan);
        let hit = scan.reading(359).unwrap();
        assert_eq!(hit.kind, HitKind::Mover { id: 7 });
        assert!((hit.distance - 4.0).abs() < 1e-12);
        // asin(1/5) = 11.54°: bins up to 11 ([11.5°, 12.5°]) covered, 12 not.
        assert_eq!(scan.reading(11).unwrap().kind, HitKind::Mover { id: 7 });
        assert!(scan.reading(12).is_none_or(|h| h.is_static()));
        // A box mover exactly as near as a static cell loses the tie.
        let boxed = MoverState {
            id: 1,
            shape: MoverShape::Box { half_width: 0.5, half_height: 0.5 },
            center: Point::new(9.5, 1.5),
            velocity: Vector::zeros(),
        };
        let g2 = OccupancyGrid::from_ascii("..........\n.........#\n..........").unwrap();
        BinSensor::new(&g2, 30.0).unwrap().sweep(pose, &[boxed], &mut scan);
        assert_eq!(scan.reading(359).unwrap().kind, HitKind::Static { col: 9, row: 1 });
    }

    #[test]
    fn out_of_range_and_non_finite_see_nothing() {
        let grid = OccupancyGrid::from_ascii(".........#").unwrap();
        let mut scan = Scan::new();
        BinSensor::new(&grid, 8.0).unwrap().sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
        BinSensor::new(&grid, 8.5).unwrap().sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        assert_eq!(scan.reading(359).unwrap().distance, 8.5);
        BinSensor::new(&grid, 8.5).unwrap().sweep(Pose::new(0.5, Real::NAN, 0.0), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
        // Far outside the map: no panic, nothing seen.
        BinSensor::new(&grid, 8.5).unwrap().sweep(Pose::new(-1e300, 1e300, 0.0), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
    }
}
