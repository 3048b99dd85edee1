//! The beams model: one exact ray per degree.
//!
//! The result of a beam is defined by the plain walk ([`cast_exact`]): the
//! first blocked cell the [`CellWalk`] of the beam touches inside the map,
//! at its entry distance, within max range. [`BeamSensor::sweep`] computes the
//! same bits faster:
//!
//! 1. **Sphere tracing on a distance field**, eight beams at a time
//!    in `f32` SIMD: from the cell under the beam, a chessboard
//!    distance `k ≥ 2` to the nearest blocked cell means the beam touches
//!    nothing blocked for `(k − 1)/max(|dx|, |dy|)` cells, so it jumps (a
//!    little less, to absorb `f32` rounding). A lane whose beam stops takes
//!    the next beam at once. The kernels live in [`super::jump_simd`]: AVX2
//!    (with a gather) when the CPU has it, detected at run time
//!    ([`jump_path`]), else portable code for the build's baseline target;
//!    both give the same bits.
//! 2. **Exact finish** in `f64`: the walk is resumed where the jumps stopped
//!    and run cell by cell, jumping again whenever it enters open space — a
//!    lean copy of the [`CellWalk`] arithmetic for the usual one-cell steps,
//!    the walk itself ([`CellWalk::resume`]) at grid corners and for
//!    axis-parallel beams. The cells skipped are provably free and a resumed
//!    walk yields exactly the cells and entries of the full one, so the hit
//!    cell and distance are bit-identical to [`cast_exact`], from any pose
//!    (inside the map or not).
//!
//! Movers are intersected analytically (disc: quadratic; box: slab) on the
//! part of the beam inside the map; a mover wins when strictly nearer than
//! the static hit.

use super::{DistanceField, Hit, HitKind, READINGS, Scan, SweepStats, check_range, pose_is_finite, rotate};
use crate::error::CoreError;
use crate::grid::{Occupancy, OccupancyGrid};
use crate::math::{Point, Pose, Real, Vector};
use crate::obstacles::{MoverShape, MoverState};
use crate::traverse::{CellWalk, clip_to_box, crossing, simple_axis_at};

use super::jump_simd::{SimdPath, jump_beams, jump_path};

/// A static hit: `(distance, col, row)`.
type StaticHit = (Real, usize, usize);

/// Margin (cells) kept by the `f64` jumps of the exact finish.
const F64_MARGIN: Real = 1e-3;
/// Smallest distance-field value at which the exact finish jumps.
const FINISH_JUMP_MIN: u8 = 4;

/// The first blocked cell (inside `grid`) that the ray `origin + t · dir`
/// touches for `t ∈ [0, max_range]`, as `(entry distance, col, row)` — the
/// plain exact DDA, the reference for every faster path. Ties between cells
/// entered at the same distance go to the smallest `(row, col)`. `dir` should
/// be a unit vector for distances in cells.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point, Vector, sensor::beams::cast_exact};
/// let grid = OccupancyGrid::from_ascii("
///     ..#
///     ...
/// ").unwrap();
/// // Along y = 1 the ray grazes the bottom edge of (2, 0): touching counts.
/// let hit = cast_exact(&grid, Point::new(0.0, 1.0), Vector::new(1.0, 0.0), 9.0);
/// assert_eq!(hit, Some((2.0, 2, 0)));
/// ```
pub fn cast_exact<O: Occupancy + ?Sized>(grid: &O, origin: Point, dir: Vector, max_range: Real) -> Option<StaticHit> {
    let (t_in, t_out) = clip_to_box(origin, dir, max_range, grid.width(), grid.height())?;
    CellWalk::new(origin, dir, t_in, t_out)
        .find(|c| grid.contains_cell(c.col, c.row) && grid.is_blocked(c.col as usize, c.row as usize))
        .map(|c| (c.t, c.col as usize, c.row as usize))
}

/// Sweeps all readings with the plain exact DDA ([`cast_exact`]) on any
/// [`Occupancy`], plus movers: the reference path, generic and unoptimised.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Pose};
/// use indoorsim_core::sensor::{Scan, beams::sweep_exact};
/// let grid = OccupancyGrid::from_ascii("#..").unwrap();
/// let mut scan = Scan::new();
/// sweep_exact(&grid, 5.0, Pose::new(2.5, 0.5, 0.0), &[], &mut scan);
/// assert_eq!(scan.reading(179).unwrap().distance, 1.5); // straight behind
/// ```
pub fn sweep_exact<O: Occupancy + ?Sized>(
    grid: &O,
    max_range: Real,
    pose: Pose,
    movers: &[MoverState],
    scan: &mut Scan,
) {
    scan.reset(pose, max_range);
    if !pose_is_finite(&pose) || max_range.is_nan() || max_range < 0.0 {
        return;
    }
    let (cos_t, sin_t) = (pose.theta.cos(), pose.theta.sin());
    let origin = pose.position();
    let mut cells = 0u64;
    for i in 0..READINGS {
        let dir = rotate(cos_t, sin_t, i);
        let Some((t_in, t_out)) = clip_to_box(origin, dir, max_range, grid.width(), grid.height()) else {
            continue;
        };
        let mut hit = None;
        for c in CellWalk::new(origin, dir, t_in, t_out) {
            cells += 1;
            if grid.contains_cell(c.col, c.row) && grid.is_blocked(c.col as usize, c.row as usize) {
                hit = Some((c.t, c.col as usize, c.row as usize));
                break;
            }
        }
        scan.readings[i] = combine(hit, nearest_mover(movers, origin, dir, t_in, t_out));
    }
    scan.stats = SweepStats { cells_visited: cells, field_lookups: 0 };
}

/// The static hit or the mover hit, whichever is nearer (static on a tie).
#[inline]
fn combine(static_hit: Option<StaticHit>, mover: Option<(Real, usize)>) -> Option<Hit> {
    match (static_hit, mover) {
        (Some((d, _, _)), Some((dm, id))) if dm < d => Some(Hit { distance: dm, kind: HitKind::Mover { id } }),
        (Some((d, col, row)), _) => Some(Hit { distance: d, kind: HitKind::Static { col, row } }),
        (None, Some((dm, id))) => Some(Hit { distance: dm, kind: HitKind::Mover { id } }),
        (None, None) => None,
    }
}

/// Entry of the ray into one mover within `[t_lo, t_hi]`, analytic.
/// Movers with non-finite or negative sizes are invisible.
pub(crate) fn mover_entry(m: &MoverState, origin: Point, dir: Vector, t_lo: Real, t_hi: Real) -> Option<Real> {
    let (t0, t1) = match m.shape {
        MoverShape::Disc { radius } => {
            if !(radius >= 0.0 && radius.is_finite()) {
                return None;
            }
            let f = origin - m.center;
            let a = dir.norm_squared();
            let b = f.dot(&dir);
            let c = f.norm_squared() - radius * radius;
            let disc = b * b - a * c;
            if disc.is_nan() || disc < 0.0 || a == 0.0 {
                return None;
            }
            let sq = disc.sqrt();
            ((-b - sq) / a, (-b + sq) / a)
        }
        MoverShape::Box { half_width, half_height } => {
            if !(half_width >= 0.0 && half_height >= 0.0 && half_width.is_finite() && half_height.is_finite()) {
                return None;
            }
            let (xi, xo) = interval(origin.x, dir.x, m.center.x - half_width, m.center.x + half_width)?;
            let (yi, yo) = interval(origin.y, dir.y, m.center.y - half_height, m.center.y + half_height)?;
            (xi.max(yi), xo.min(yo))
        }
    };
    let entry = t0.max(t_lo);
    (entry <= t1.min(t_hi)).then_some(entry)
}

/// Parameter interval over which `o + t d` lies in `[lo, hi]` on one axis.
fn interval(o: Real, d: Real, lo: Real, hi: Real) -> Option<(Real, Real)> {
    if d == 0.0 {
        return (o >= lo && o <= hi).then_some((Real::NEG_INFINITY, Real::INFINITY));
    }
    let (a, b) = ((lo - o) / d, (hi - o) / d);
    Some((a.min(b), a.max(b)))
}

/// The nearest mover along the ray within `[t_lo, t_hi]` as `(distance, id)`;
/// the first in slice order on a tie.
fn nearest_mover(movers: &[MoverState], origin: Point, dir: Vector, t_lo: Real, t_hi: Real) -> Option<(Real, usize)> {
    let mut best: Option<(Real, usize)> = None;
    for m in movers {
        if !(m.center.x.is_finite() && m.center.y.is_finite()) {
            continue;
        }
        if let Some(t) = mover_entry(m, origin, dir, t_lo, t_hi)
            && best.is_none_or(|(bt, _)| t < bt)
        {
            best = Some((t, m.id));
        }
    }
    best
}

/// The beams model prepared for one static map: the chessboard distance
/// field of the grid (which also holds the blocked cells, as zeros) and the
/// max range.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Pose};
/// use indoorsim_core::sensor::{BeamSensor, Scan};
/// let grid = OccupancyGrid::from_ascii("
///     @@@@@
///     @...@
///     @@@@@
/// ").unwrap();
/// let sensor = BeamSensor::new(&grid, 50.0).unwrap();
/// let (mut fast, mut plain) = (Scan::new(), Scan::new());
/// sensor.sweep(Pose::new(2.5, 1.5, 0.2), &[], &mut fast);
/// sensor.sweep_exact(Pose::new(2.5, 1.5, 0.2), &[], &mut plain);
/// assert_eq!(fast.readings(), plain.readings());
/// ```
#[derive(Debug, Clone)]
pub struct BeamSensor {
    field: DistanceField,
    max_range: Real,
}

/// The distance field seen as an [`Occupancy`] (blocked = distance 0).
#[derive(Debug, Clone, Copy)]
struct FieldGrid<'a>(&'a DistanceField);

impl Occupancy for FieldGrid<'_> {
    fn width(&self) -> usize {
        self.0.width()
    }
    fn height(&self) -> usize {
        self.0.height()
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.0.get(col, row) == 0
    }
}

impl BeamSensor {
    /// Prepares the beams model on `grid` with range `max_range` cells
    /// (computes the distance field). Fails when `max_range` is not positive
    /// and finite.
    pub fn new(grid: &OccupancyGrid, max_range: Real) -> Result<Self, CoreError> {
        check_range(max_range)?;
        Ok(Self { field: DistanceField::new(grid), max_range })
    }

    /// The max range, cells.
    pub fn max_range(&self) -> Real {
        self.max_range
    }

    /// The distance field the fast path jumps on.
    pub fn field(&self) -> &DistanceField {
        &self.field
    }

    /// The reference sweep: the plain exact DDA for every beam
    /// ([`sweep_exact`]). Same readings as [`BeamSensor::sweep`], slower.
    pub fn sweep_exact(&self, pose: Pose, movers: &[MoverState], scan: &mut Scan) {
        sweep_exact(&FieldGrid(&self.field), self.max_range, pose, movers, scan);
    }

    /// The fast sweep (module docs): SIMD distance-field jumps, then the
    /// exact walk for the last cells. Bit-identical to
    /// [`BeamSensor::sweep_exact`].
    pub fn sweep(&self, pose: Pose, movers: &[MoverState], scan: &mut Scan) {
        self.sweep_with(jump_path(), pose, movers, scan);
    }

    /// [`BeamSensor::sweep`] with the jumps on a chosen instruction set
    /// (for tests and benchmarks of each path; [`SimdPath::Avx2`] on a CPU
    /// without AVX2 runs the portable code, see [`SimdPath::supported`]).
    /// Every path gives the same scan.
    pub fn sweep_with(&self, path: SimdPath, pose: Pose, movers: &[MoverState], scan: &mut Scan) {
        let (w, h) = (self.field.width(), self.field.height());
        scan.reset(pose, self.max_range);
        if !pose_is_finite(&pose) {
            return;
        }
        let (cos_t, sin_t) = (pose.theta.cos(), pose.theta.sin());
        let origin = pose.position();
        let mut stats = SweepStats::default();
        let mut beams = [Beam::DEAD; READINGS];
        for (i, beam) in beams.iter_mut().enumerate() {
            let dir = rotate(cos_t, sin_t, i);
            beam.dir = dir;
            if let Some((t_in, t_out)) = clip_to_box(origin, dir, self.max_range, w, h) {
                *beam = Beam { dir, t_in, t_out, t_land: t_in, open: false, live: true };
            }
        }
        // The f32 jumps keep a 0.05-cell margin: only use them where f32
        // positions are accurate to well under that (coordinates < 2^16)
        // and cell indices fit an `i32` (and the map is not empty, so the
        // clamped indices are cells); elsewhere the exact finish (f64 jumps)
        // does all the work.
        let limit = Real::from(1u32 << 16);
        if origin.x.abs().max(origin.y.abs()) + self.max_range < limit
            && (w as Real) < limit
            && (h as Real) < limit
            && w > 0
            && h > 0
            && w * h < i32::MAX as usize
        {
            stats.field_lookups += jump_beams(path, &self.field, origin, &mut beams);
        }
        for (reading, beam) in scan.readings.iter_mut().zip(&beams) {
            if !beam.live {
                continue;
            }
            let hit = if beam.open { None } else { self.finish(origin, beam, &mut stats) };
            *reading = combine(hit, nearest_mover(movers, origin, beam.dir, beam.t_in, beam.t_out));
        }
        scan.stats = stats;
    }

    /// Phase 2: the exact walk from the landing point, jumping again in open
    /// space; returns the same hit as [`cast_exact`].
    ///
    /// A lean copy of the [`CellWalk`] for the usual case, one cell at a
    /// time: same crossing formula, same entries, same order. At a grid
    /// corner, on a ray parallel to an axis, or when a (re)start lands
    /// exactly on a grid line, it hands over to the walk itself
    /// ([`BeamSensor::finish_walk`]) from the current time, which yields the
    /// same cells from there on.
    fn finish(&self, origin: Point, beam: &Beam, stats: &mut SweepStats) -> Option<StaticHit> {
        let (w, h) = (self.field.width() as i64, self.field.height() as i64);
        let field = self.field.as_slice();
        let (dir, t_out) = (beam.dir, beam.t_out);
        let step_x = if dir.x > 0.0 { 1 } else { -1 };
        let step_y = if dir.y > 0.0 { 1 } else { -1 };
        let mut t_now = beam.t_land;
        'restart: loop {
            let (Some((mut col, x_start, mut tx)), Some((mut row, y_start, mut ty))) =
                (simple_axis_at(origin.x, dir.x, t_now), simple_axis_at(origin.y, dir.y, t_now))
            else {
                return self.finish_walk(origin, beam, t_now, stats);
            };
            // `+ 0.0` as in the walk: a `-0.0` entry becomes `0.0`.
            let mut t_cell = beam.t_in.max(x_start).max(y_start) + 0.0;
            loop {
                stats.cells_visited += 1;
                if col >= 0 && row >= 0 && col < w && row < h {
                    let k = field[(row * w + col) as usize];
                    if k == 0 {
                        return Some((t_cell, col as usize, row as usize));
                    }
                    stats.field_lookups += 1;
                    if k >= FINISH_JUMP_MIN {
                        let inv_maxc = 1.0 / dir.x.abs().max(dir.y.abs());
                        let t_next = t_now + (Real::from(k) - 1.0 - F64_MARGIN) * inv_maxc;
                        if t_next > t_out {
                            return None;
                        }
                        t_now = t_next;
                        continue 'restart;
                    }
                }
                if tx == ty {
                    return self.finish_walk(origin, beam, t_now, stats);
                }
                let t = tx.min(ty);
                if t.is_nan() || t > t_out {
                    return None;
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

    /// The exact walk resumed at `t_at` (cells touched before it are known
    /// to be free), jumping again in open space.
    fn finish_walk(&self, origin: Point, beam: &Beam, t_at: Real, stats: &mut SweepStats) -> Option<StaticHit> {
        let (w, h) = (self.field.width() as i64, self.field.height() as i64);
        let field = self.field.as_slice();
        let mut walk = CellWalk::resume(origin, beam.dir, beam.t_in, t_at, beam.t_out);
        loop {
            while let Some(c) = walk.next_pending() {
                stats.cells_visited += 1;
                if c.col >= 0 && c.row >= 0 && c.col < w && c.row < h && field[(c.row * w + c.col) as usize] == 0 {
                    return Some((c.t, c.col as usize, c.row as usize));
                }
            }
            let (cc, cr) = walk.current_cell();
            if cc >= 0 && cr >= 0 && cc < w && cr < h {
                let k = field[(cr * w + cc) as usize];
                stats.field_lookups += 1;
                if k >= FINISH_JUMP_MIN {
                    let inv_maxc = 1.0 / beam.dir.x.abs().max(beam.dir.y.abs());
                    let t_next = walk.time() + (Real::from(k) - 1.0 - F64_MARGIN) * inv_maxc;
                    if t_next > beam.t_out {
                        return None;
                    }
                    walk.skip_to(beam.t_in, t_next);
                    continue;
                }
            }
            if !walk.advance() {
                return None;
            }
        }
    }
}

/// One beam of a sweep between the phases.
#[derive(Debug, Clone, Copy)]
pub(super) struct Beam {
    /// Unit direction.
    pub(super) dir: Vector,
    /// Part of the beam inside the map and range.
    pub(super) t_in: Real,
    pub(super) t_out: Real,
    /// Where the jumps stopped (`t_in ≤ t_land ≤ t_out`): the beam touches
    /// nothing blocked before it.
    pub(super) t_land: Real,
    /// The jumps passed `t_out`: nothing static on this beam.
    pub(super) open: bool,
    /// The beam meets the map at all.
    pub(super) live: bool,
}

impl Beam {
    const DEAD: Beam =
        Beam { dir: Vector::new(1.0, 0.0), t_in: 0.0, t_out: 0.0, t_land: 0.0, open: false, live: false };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;
    use crate::sensor::beam_direction;
    use indoorsim_testkit::FloorPlan;
    use proptest::prelude::*;

    /// Independent reference for one beam: the analytic slab test of the ray
    /// against the closed square of EVERY blocked cell; the smallest entry
    /// within range, ties by smallest `(row, col)`.
    fn reference_beam(grid: &OccupancyGrid, o: Point, d: Vector, max_range: Real) -> Option<(Real, usize, usize)> {
        let axis = |o: Real, d: Real, lo: Real| -> Option<(Real, Real)> {
            if d == 0.0 {
                return (o >= lo && o <= lo + 1.0).then_some((Real::NEG_INFINITY, Real::INFINITY));
            }
            let (a, b) = ((lo - o) / d, (lo + 1.0 - o) / d);
            Some((a.min(b), a.max(b)))
        };
        let mut best: Option<(Real, usize, usize)> = None;
        for row in 0..grid.height() {
            for col in 0..grid.width() {
                if !grid.is_blocked(col, row) {
                    continue;
                }
                let Some((x0, x1)) = axis(o.x, d.x, col as Real) else { continue };
                let Some((y0, y1)) = axis(o.y, d.y, row as Real) else { continue };
                let t_in = x0.max(y0).max(0.0);
                if t_in <= x1.min(y1) && t_in <= max_range {
                    let better = match best {
                        None => true,
                        Some((bt, bc, br)) => (t_in, row, col) < (bt, br, bc),
                    };
                    if better {
                        best = Some((t_in, col, row));
                    }
                }
            }
        }
        best
    }

    fn grid_from(w: usize, h: usize, seed: u64, density: u64) -> OccupancyGrid {
        grid_of(FloorPlan::scatter(w, h, density as usize, seed))
    }

    fn assert_matches_reference(grid: &OccupancyGrid, pose: Pose, max_range: Real, scan: &Scan) {
        for i in 0..READINGS {
            let d = beam_direction(pose.theta, i);
            let expected = reference_beam(grid, pose.position(), d, max_range);
            let got = scan.reading(i).map(|h| (h.distance, h.cell().unwrap()));
            match (expected, got) {
                (None, None) => {}
                (Some((t, c, r)), Some((gt, cell))) => {
                    assert_eq!(cell, (c, r), "reading {i} at {pose:?}");
                    assert!((t - gt).abs() <= 1e-9, "reading {i} at {pose:?}: {t} vs {gt}");
                }
                other => panic!("reading {i} at {pose:?}: reference/got {other:?}"),
            }
        }
    }

    fn coord(max: u32) -> impl Strategy<Value = Real> {
        prop_oneof![
            (0..=max).prop_map(Real::from),
            (0..=2 * max).prop_map(|v| Real::from(v) * 0.5),
            0.0..Real::from(max),
            -2.0..Real::from(max) + 2.0,
        ]
    }

    fn heading() -> impl Strategy<Value = Real> {
        prop_oneof![
            (0u32..8).prop_map(|k| Real::from(k) * std::f64::consts::FRAC_PI_4),
            (0u32..360).prop_map(|k| Real::from(k).to_radians()),
            -7.0..7.0f64,
        ]
    }

    /// The fast sweep on every jump path this CPU runs equals the plain walk.
    fn assert_all_paths_equal_plain(sensor: &BeamSensor, pose: Pose) {
        let mut plain = Scan::new();
        sensor.sweep_exact(pose, &[], &mut plain);
        for &path in SimdPath::supported() {
            let mut fast = Scan::new();
            sensor.sweep_with(path, pose, &[], &mut fast);
            assert_eq!(fast.readings(), plain.readings(), "{path:?} at {pose:?}");
        }
    }

    #[test]
    fn fast_path_from_outside_the_map_through_a_corner_equals_plain_dda() {
        // Found by the property test below: beam 226 enters the 5x3 map exactly
        // through the corner (5, 2) of cell (4, 2), touching that cell only at
        // its entry t_in. The jumps once started from `t_in as f32`, which
        // rounded above t_in: the walk resumed past the corner and missed the
        // cells entered there.
        let grid = grid_from(5, 3, 14493012423524802192, 13);
        let sensor = BeamSensor::new(&grid, 30.0).unwrap();
        let pose = Pose::new(11.5, 8.5, 0.0);
        let mut plain = Scan::new();
        sensor.sweep_exact(pose, &[], &mut plain);
        assert_matches_reference(&grid, pose, 30.0, &plain);
        assert_all_paths_equal_plain(&sensor, pose);
    }

    #[test]
    fn lean_finish_equals_the_walk_through_exact_corners_and_along_axes() {
        // Directions with exact binary components cross grid corners exactly
        // (the lean finish hands over to the walk there); axis-parallel rays
        // take the walk from the start. Sparse maps make both jump again.
        for (seed, density) in [(3, 1), (4, 4), (5, 15)] {
            let grid = grid_from(60, 50, seed, density);
            let sensor = BeamSensor::new(&grid, 200.0).unwrap();
            for (ox, oy) in [(0.5, 0.5), (0.25, 0.75), (30.5, 20.25), (59.5, 0.5), (7.0, 3.5), (12.75, 49.5)] {
                for (dx, dy) in [
                    (1.0, 1.0),
                    (-1.0, 1.0),
                    (1.0, -1.0),
                    (-1.0, -1.0),
                    (1.0, 0.5),
                    (-0.25, 1.0),
                    (0.0, 1.0),
                    (-1.0, 0.0),
                ] {
                    let (o, d) = (Point::new(ox, oy), Vector::new(dx, dy));
                    let (t_in, t_out) = clip_to_box(o, d, 200.0, 60, 50).unwrap();
                    let beam = Beam { dir: d, t_in, t_out, t_land: t_in, open: false, live: true };
                    let got = sensor.finish(o, &beam, &mut SweepStats::default());
                    assert_eq!(got, cast_exact(&grid, o, d, 200.0), "{o:?} {d:?} seed {seed}");
                }
            }
        }
    }

    #[test]
    fn fast_path_from_outside_through_corners_of_an_open_map_equals_plain_dda() {
        // Beams entering exactly through a map corner (diagonal headings from
        // poses on the corners' diagonals) with a blocked corner cell.
        let mut grid = OccupancyGrid::new_free(40, 30);
        for (c, r) in [(0, 0), (39, 0), (0, 29), (39, 29)] {
            grid.cells_mut()[r * 40 + c] = 1;
        }
        let sensor = BeamSensor::new(&grid, 200.0).unwrap();
        for (x, y) in [(-7.25, -7.25), (47.0 + 1.0 / 3.0, -(7.0 + 1.0 / 3.0)), (-0.1, 30.1), (41.0, 31.0)] {
            for k in 0..8 {
                for nudge in [0.0, 1e-12, 0.01] {
                    let pose = Pose::new(x, y, Real::from(k) * std::f64::consts::FRAC_PI_4 + nudge);
                    assert_all_paths_equal_plain(&sensor, pose);
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn beams_match_slab_reference_over_every_cell(
            w in 2usize..14, h in 2usize..14, seed in any::<u64>(), density in 0u64..45,
            x in coord(14), y in coord(14), theta in heading(),
            max_range in prop_oneof![Just(30.0), Just(3.0), 0.5..20.0f64],
        ) {
            let grid = grid_from(w, h, seed, density);
            let sensor = BeamSensor::new(&grid, max_range).unwrap();
            let pose = Pose::new(x, y, theta);
            let (mut fast, mut plain) = (Scan::new(), Scan::new());
            sensor.sweep(pose, &[], &mut fast);
            sensor.sweep_exact(pose, &[], &mut plain);
            assert_matches_reference(&grid, pose, max_range, &plain);
            prop_assert_eq!(fast.readings(), plain.readings());
            assert_all_paths_equal_plain(&sensor, pose);
            let mut generic = Scan::new();
            sweep_exact(&grid, max_range, pose, &[], &mut generic);
            prop_assert_eq!(generic.readings(), plain.readings());
        }

        #[test]
        fn fast_path_equals_plain_dda_in_sparse_large_maps(
            seed in any::<u64>(), density in 0u64..3, x in coord(120), y in coord(90), theta in heading(),
        ) {
            let grid = grid_from(120, 90, seed, density);
            let sensor = BeamSensor::new(&grid, 100.0).unwrap();
            assert_all_paths_equal_plain(&sensor, Pose::new(x, y, theta));
        }

        #[test]
        fn fast_path_equals_plain_dda_on_floor_plan_from_any_pose(
            x in prop_oneof![coord(640), Just(0.0), Just(640.0), Just(1e-9), Just(640.0 - 1e-9)],
            y in prop_oneof![coord(480), Just(0.0), Just(480.0), Just(2.0 - 1e-12)],
            theta in heading(),
        ) {
            assert_all_paths_equal_plain(&FLOOR_PLAN_SENSOR, Pose::new(x, y, theta));
        }
    }

    /// The 640x480 floor plan of the sensor bench, range 300.
    static FLOOR_PLAN_SENSOR: std::sync::LazyLock<BeamSensor> =
        std::sync::LazyLock::new(|| BeamSensor::new(&grid_of(FloorPlan::offices(640, 480, 7)), 300.0).unwrap());

    fn grid_of(plan: FloorPlan) -> OccupancyGrid {
        OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).unwrap()
    }

    /// Every jump path this CPU runs (said on stderr, so a CPU without AVX2
    /// does not pass for a test of both kernels), and the default path, give
    /// the plain walk's bits on the bench's floor plan.
    #[test]
    fn fast_path_equals_plain_dda_bit_for_bit_on_floor_plan() {
        let plan = FloorPlan::offices(640, 480, 7);
        let sensor = &*FLOOR_PLAN_SENSOR;
        let (mut fast, mut plain) = (Scan::new(), Scan::new());
        let mut poses: Vec<Pose> = plan.free_poses(300, 11).into_iter().map(|(x, y, t)| Pose::new(x, y, t)).collect();
        // Integer and half-integer positions with axis-aligned headings too.
        poses.extend(plan.free_poses(100, 12).into_iter().map(|(x, y, t)| {
            Pose::new(
                x.floor(),
                (y * 2.0).floor() / 2.0,
                (t * 4.0 / std::f64::consts::PI).floor() * std::f64::consts::FRAC_PI_4,
            )
        }));
        eprintln!("jump paths tested: {:?} (default {:?})", SimdPath::supported(), jump_path());
        if !SimdPath::supported().contains(&SimdPath::Avx2) {
            eprintln!("this CPU has no AVX2: its kernel is not tested here");
        }
        for pose in poses {
            sensor.sweep_exact(pose, &[], &mut plain);
            sensor.sweep(pose, &[], &mut fast);
            assert_eq!(fast.readings(), plain.readings(), "default path at {pose:?}");
            for &path in SimdPath::supported() {
                sensor.sweep_with(path, pose, &[], &mut fast);
                assert_eq!(fast.readings(), plain.readings(), "{path:?} at {pose:?}");
            }
        }
    }

    #[test]
    fn fast_path_equals_plain_dda_in_open_map_beyond_field_cap() {
        let mut grid = OccupancyGrid::new_free(700, 700);
        for c in 0..700 {
            grid.cells_mut()[699 * 700 + c] = 1;
            grid.cells_mut()[c * 700 + 699] = 1;
        }
        let sensor = BeamSensor::new(&grid, 1000.0).unwrap();
        let (mut fast, mut plain) = (Scan::new(), Scan::new());
        for pose in [Pose::new(0.5, 0.5, 0.3), Pose::new(3.0, 3.0, 0.0), Pose::new(350.25, 10.0, 1.0)] {
            sensor.sweep(pose, &[], &mut fast);
            sensor.sweep_exact(pose, &[], &mut plain);
            assert_eq!(fast.readings(), plain.readings());
            assert!(fast.stats().cells_visited < plain.stats().cells_visited / 10);
        }
        sensor.sweep(Pose::new(3.0, 10.5, 0.0), &[], &mut fast);
        assert_eq!(fast.reading(359).unwrap(), Hit { distance: 696.0, kind: HitKind::Static { col: 699, row: 10 } });
    }

    #[test]
    fn fast_path_equals_plain_dda_from_far_outside_the_map() {
        let grid = grid_of(FloorPlan::offices(200, 150, 3));
        let sensor = BeamSensor::new(&grid, 2e5).unwrap();
        let (mut fast, mut plain) = (Scan::new(), Scan::new());
        for pose in
            [Pose::new(-70_000.25, 75.5, 0.0005), Pose::new(100.0, 90_000.0, -std::f64::consts::FRAC_PI_2 + 1e-4)]
        {
            sensor.sweep(pose, &[], &mut fast);
            sensor.sweep_exact(pose, &[], &mut plain);
            assert_eq!(fast.readings(), plain.readings());
            assert!(fast.readings().iter().any(Option::is_some));
        }
    }

    fn grid(text: &str) -> OccupancyGrid {
        OccupancyGrid::from_ascii(text).unwrap()
    }

    #[test]
    fn near_wall_hides_the_wall_behind_it() {
        let g = grid(
            "
            ..........
            ...#...#..
            ..........",
        );
        let sensor = BeamSensor::new(&g, 20.0).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(0.5, 1.5, 0.0), &[], &mut scan);
        let hit = scan.reading(359).unwrap();
        assert_eq!((hit.kind, hit.distance), (HitKind::Static { col: 3, row: 1 }, 2.5));
    }

    #[test]
    fn tie_along_grid_line_goes_to_smaller_row() {
        // The beam runs along y = 1 between rows 0 and 1; both (3, 0) and
        // (3, 1) are entered at distance 2.5.
        let g = grid(
            "
            ...#.
            ...#.",
        );
        let mut scan = Scan::new();
        BeamSensor::new(&g, 20.0).unwrap().sweep(Pose::new(0.5, 1.0, 0.0), &[], &mut scan);
        let hit = scan.reading(359).unwrap();
        assert_eq!((hit.kind, hit.distance), (HitKind::Static { col: 3, row: 0 }, 2.5));
    }

    #[test]
    fn tie_at_corner_goes_to_smaller_row_then_column() {
        // A beam from (0, 0) along +x+y through corner (2, 2): cells (2, 1),
        // (1, 2) and (2, 2) are all entered at the corner.
        let g = grid(
            "
            ....
            ..#.
            .##.
            ....",
        );
        let d = Vector::new(1.0, 1.0).normalize();
        let hit = cast_exact(&g, Point::new(0.0, 0.0), d, 10.0).unwrap();
        assert_eq!((hit.1, hit.2), (2, 1));
        assert!((hit.0 - 8f64.sqrt()).abs() < 1e-12);
        // Only the diagonal cell blocked: the corner touch still counts.
        let g = grid(
            "
            ....
            ....
            ..#.
            ....",
        );
        let hit = cast_exact(&g, Point::new(0.0, 0.0), d, 10.0).unwrap();
        assert_eq!((hit.1, hit.2), (2, 2));
    }

    #[test]
    fn beams_outside_map_end_at_the_edge_without_hit() {
        let g = grid("...\n...");
        let mut scan = Scan::new();
        BeamSensor::new(&g, 50.0).unwrap().sweep(Pose::new(1.5, 1.0, 0.0), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
    }

    #[test]
    fn hit_at_exactly_max_range_counts_and_beyond_does_not() {
        let g = grid("....#");
        let sensor = BeamSensor::new(&g, 3.5).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        assert_eq!(scan.reading(359).unwrap().distance, 3.5);
        let sensor = BeamSensor::new(&g, 3.49).unwrap();
        sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
        assert_eq!(scan.reading(359), None);
    }

    #[test]
    fn non_finite_pose_sees_nothing() {
        let g = grid("#.#\n...");
        let sensor = BeamSensor::new(&g, 5.0).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(Real::NAN, 0.5, 0.0), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
        sensor.sweep_exact(Pose::new(1.0, 0.5, Real::INFINITY), &[], &mut scan);
        assert!(scan.readings().iter().all(Option::is_none));
    }

    fn disc(id: usize, x: Real, y: Real, radius: Real) -> MoverState {
        MoverState { id, shape: MoverShape::Disc { radius }, center: Point::new(x, y), velocity: Vector::zeros() }
    }

    #[test]
    fn mover_in_front_of_wall_wins_and_behind_it_is_hidden() {
        let g = grid("..........\n..........\n..........");
        let mut g2 = g.clone();
        g2.cells_mut()[10 + 8] = 1; // (8, 1)
        let sensor = BeamSensor::new(&g2, 20.0).unwrap();
        let mut scan = Scan::new();
        let pose = Pose::new(0.5, 1.5, 0.0);
        sensor.sweep(pose, &[disc(4, 4.5, 1.5, 1.0)], &mut scan);
        let hit = scan.reading(359).unwrap();
        assert_eq!(hit.kind, HitKind::Mover { id: 4 });
        assert!((hit.distance - 3.0).abs() < 1e-12);
        sensor.sweep(pose, &[disc(4, 9.6, 1.5, 0.3)], &mut scan);
        assert_eq!(scan.reading(359).unwrap().kind, HitKind::Static { col: 8, row: 1 });
        // Box mover; the plain path agrees.
        let boxed = MoverState {
            id: 2,
            shape: MoverShape::Box { half_width: 0.5, half_height: 2.0 },
            center: Point::new(3.0, 1.0),
            velocity: Vector::zeros(),
        };
        sensor.sweep(pose, &[boxed], &mut scan);
        assert_eq!(scan.reading(359).unwrap(), Hit { distance: 2.0, kind: HitKind::Mover { id: 2 } });
        let mut plain = Scan::new();
        sensor.sweep_exact(pose, &[boxed], &mut plain);
        assert_eq!(scan.readings(), plain.readings());
    }

    #[test]
    fn mover_tie_with_static_goes_to_static_and_invalid_movers_are_ignored() {
        let g = grid("...#");
        let sensor = BeamSensor::new(&g, 20.0).unwrap();
        let mut scan = Scan::new();
        let movers = [disc(1, 3.5, 0.5, 0.5), disc(2, 1.5, 0.5, Real::NAN), disc(3, 1.5, 0.5, -1.0)];
        sensor.sweep(Pose::new(0.5, 0.5, 0.0), &movers, &mut scan);
        assert_eq!(scan.reading(359).unwrap(), Hit { distance: 2.5, kind: HitKind::Static { col: 3, row: 0 } });
    }

    #[test]
    fn sensor_inside_mover_sees_it_at_zero() {
        let g = grid("....");
        let sensor = BeamSensor::new(&g, 20.0).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(1.5, 0.5, 0.0), &[disc(0, 1.5, 0.5, 0.2)], &mut scan);
        assert!(scan.readings().iter().all(|r| *r == Some(Hit { distance: 0.0, kind: HitKind::Mover { id: 0 } })));
    }
}
