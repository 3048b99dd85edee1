//! The 360° range sensor (SPEC §4, §12).
//!
//! A sweep from a [`Pose`] fills a caller-owned [`Scan`] with 360 readings:
//! reading `i` (0-based) lies at heading `θ + (i + 1)°`, so reading 359
//! points straight ahead. Each reading is `None` (nothing within max range)
//! or a [`Hit`]: what was hit ([`HitKind`]: a static cell or a mover) and
//! the exact distance from the sensor position to it, in cells.
//!
//! The sensor sees the static grid (blocked = cell value ≠ 0; beams end at the
//! map edge with no hit, cells outside the map are not obstacles) plus the
//! moving obstacles handed to the sweep, intersected analytically; the nearer
//! of the two wins, a static cell on an exact tie.
//!
//! Two models, chosen at run time by [`SensorModel`]:
//! - [`SensorModel::Beams`] (default, [`BeamSensor`]): one ray per degree, the
//!   exact closed-square traversal of [`crate::traverse`]; the hit is the
//!   first blocked cell the ray touches (ties by smallest `(row, col)`) at
//!   its entry distance. A distance-field fast path gives bit-identical
//!   results to the plain walk.
//! - [`SensorModel::Bins`] (the source study's method, [`BinSensor`]): every
//!   blocked cell within range enters every 1° bin that its square's angular
//!   extent overlaps, at the distance of its nearest point; per bin the
//!   nearest wins (ties by smallest `(row, col)`).
//!
//! [`RangeSensor`] is the enum over both, prepared once per static map.
//!
//! ```
//! use indoorsim_core::{OccupancyGrid, Pose};
//! use indoorsim_core::sensor::{HitKind, RangeSensor, Scan, SensorModel};
//! let grid = OccupancyGrid::from_ascii("
//!     ......
//!     .....#
//!     ......
//! ").unwrap();
//! let sensor = RangeSensor::new(&grid, 10.0, SensorModel::Beams).unwrap();
//! let mut scan = Scan::new();
//! sensor.sweep(Pose::new(1.5, 1.5, 0.0), &[], &mut scan);
//! let ahead = scan.reading(359).unwrap();
//! assert_eq!(ahead.kind, HitKind::Static { col: 5, row: 1 });
//! assert_eq!(ahead.distance, 3.5);
//! ```

pub mod beams;
pub mod bins;
mod distance_field;
pub mod jump_simd;
pub mod noise;

use std::sync::LazyLock;

pub use beams::BeamSensor;
pub use bins::BinSensor;
pub use distance_field::DistanceField;
pub use noise::SensorNoise;

use crate::error::CoreError;
use crate::grid::OccupancyGrid;
use crate::math::{Point, Pose, Real, Vector};
use crate::obstacles::MoverState;

/// Number of readings per sweep (one per degree).
pub const READINGS: usize = 360;

/// Cells nearer than this are resolved by 1° beams (`1 / tan 1°` ≈ 57.3,
/// SPEC §12): every *fully visible* cell that near is entered by some beam.
/// Partly hidden cells can still fall between two beams.
pub const BEAM_RESOLVED_RANGE: Real = 57.0;

/// Which range-sensor model a scenario uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SensorModel {
    /// One exact ray per degree (default).
    #[default]
    Beams,
    /// Every blocked cell in every 1° bin its angular extent overlaps.
    Bins,
}

impl SensorModel {
    /// Every model, in the order of [`SensorModel::NAMES`].
    pub const ALL: [SensorModel; 2] = [SensorModel::Beams, SensorModel::Bins];
    /// The names scenario files, the CLI and Python use.
    pub const NAMES: [&'static str; 2] = ["beams", "bins"];

    /// The model's name (`beams`, `bins`).
    ///
    /// ```
    /// use indoorsim_core::sensor::SensorModel;
    /// assert_eq!(SensorModel::Bins.as_str(), "bins");
    /// assert_eq!(SensorModel::from_name("beams"), Some(SensorModel::Beams));
    /// assert_eq!(SensorModel::from_name("rays"), None);
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            SensorModel::Beams => "beams",
            SensorModel::Bins => "bins",
        }
    }

    /// The model named `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }
}

/// What a reading hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HitKind {
    /// A blocked cell of the static grid.
    Static {
        /// Column of the hit cell.
        col: usize,
        /// Row of the hit cell.
        row: usize,
    },
    /// A moving obstacle.
    Mover {
        /// The obstacle's [`MoverState::id`].
        id: usize,
    },
}

/// One reading that saw something.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance from the sensor position, cells: along the beam to the
    /// boundary of the hit square / mover (beams), or to its nearest point
    /// (bins).
    pub distance: Real,
    /// What was hit.
    pub kind: HitKind,
}

impl Hit {
    /// The hit cell `(col, row)` when the hit is static.
    ///
    /// ```
    /// use indoorsim_core::sensor::{Hit, HitKind};
    /// let hit = Hit { distance: 2.0, kind: HitKind::Static { col: 3, row: 4 } };
    /// assert_eq!(hit.cell(), Some((3, 4)));
    /// assert_eq!(Hit { distance: 1.0, kind: HitKind::Mover { id: 0 } }.cell(), None);
    /// ```
    pub fn cell(&self) -> Option<(usize, usize)> {
        match self.kind {
            HitKind::Static { col, row } => Some((col, row)),
            HitKind::Mover { .. } => None,
        }
    }

    /// Whether the hit is a static cell.
    pub fn is_static(&self) -> bool {
        matches!(self.kind, HitKind::Static { .. })
    }
}

/// Work counters of the latest sweep, for benchmarks and profiling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SweepStats {
    /// Cells examined exactly (beams: cells yielded by the traversal; bins:
    /// blocked cells within range put into bins).
    pub cells_visited: u64,
    /// Distance-field look-ups of the beams fast path (jumps and checks).
    pub field_lookups: u64,
}

/// The 360 readings of one sweep, owned by the caller and refilled by every
/// sweep (no allocation per sweep).
///
/// ```
/// use indoorsim_core::sensor::Scan;
/// let scan = Scan::new();
/// assert_eq!(scan.readings().len(), 360);
/// assert!(scan.reading(0).is_none());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Scan {
    pose: Pose,
    max_range: Real,
    readings: [Option<Hit>; READINGS],
    /// Bit `i` set: reading `i` is a dropout (module [`noise`]).
    dropouts: [u64; READINGS.div_ceil(64)],
    stats: SweepStats,
}

impl Default for Scan {
    fn default() -> Self {
        Self::new()
    }
}

impl Scan {
    /// An empty scan (all readings `None`, pose at the origin).
    pub fn new() -> Self {
        Self {
            pose: Pose::new(0.0, 0.0, 0.0),
            max_range: 0.0,
            readings: [None; READINGS],
            dropouts: [0; READINGS.div_ceil(64)],
            stats: SweepStats::default(),
        }
    }

    /// The pose of the latest sweep.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The max range of the latest sweep, cells.
    pub fn max_range(&self) -> Real {
        self.max_range
    }

    /// All 360 readings; index `i` lies at `θ + (i + 1)°`.
    pub fn readings(&self) -> &[Option<Hit>; READINGS] {
        &self.readings
    }

    /// Reading `i` (`None` for nothing within range, a dropout, or `i ≥ 360`).
    pub fn reading(&self, i: usize) -> Option<Hit> {
        self.readings.get(i).copied().flatten()
    }

    /// Whether reading `i` is a dropout of the sensor noise: an invalid
    /// measurement that says nothing about the beam (ROS REP 117's NaN),
    /// unlike a `None` reading that is not a dropout, which says that
    /// nothing lies within the max range (REP 117's +∞). Both read `None`.
    ///
    /// ```
    /// use indoorsim_core::OccupancyGrid;
    /// use indoorsim_core::{Pose, sensor::{RangeSensor, Scan, SensorModel, SensorNoise}};
    /// use rand::SeedableRng;
    /// let sensor = RangeSensor::new(&OccupancyGrid::from_ascii(".....#").unwrap(), 10.0, SensorModel::Beams).unwrap();
    /// let mut scan = Scan::new();
    /// sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
    /// assert!(scan.reading(359).is_some() && !scan.is_dropout(359));
    /// let every_reading_lost = SensorNoise::new(0.0, 1.0, 0.0).unwrap();
    /// every_reading_lost.apply(&mut scan, 6, 1, &mut rand_chacha::ChaCha8Rng::seed_from_u64(0));
    /// assert!(scan.reading(359).is_none() && scan.is_dropout(359));
    /// ```
    pub fn is_dropout(&self, i: usize) -> bool {
        i < READINGS && self.dropouts[i / 64] >> (i % 64) & 1 == 1
    }

    /// Marks reading `i` (< 360) as a dropout, for the noise wrapper.
    pub(crate) fn mark_dropout(&mut self, i: usize) {
        self.dropouts[i / 64] |= 1 << (i % 64);
    }

    /// Work counters of the latest sweep.
    pub fn stats(&self) -> SweepStats {
        self.stats
    }

    /// The direction of reading `i` of the latest sweep (unit vector).
    pub fn direction(&self, i: usize) -> Vector {
        beam_direction(self.pose.theta, i)
    }

    /// The point of reading `i`: sensor position + distance along the
    /// reading's direction, cells. `None` when the reading saw nothing.
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Pose};
    /// use indoorsim_core::sensor::{RangeSensor, Scan, SensorModel};
    /// let grid = OccupancyGrid::from_ascii(".....#").unwrap();
    /// let sensor = RangeSensor::new(&grid, 10.0, SensorModel::Beams).unwrap();
    /// let mut scan = Scan::new();
    /// sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
    /// let p = scan.hit_point(359).unwrap();
    /// assert_eq!((p.x, p.y), (5.0, 0.5));
    /// ```
    pub fn hit_point(&self, i: usize) -> Option<Point> {
        let hit = self.reading(i)?;
        Some(self.pose.position() + self.direction(i) * hit.distance)
    }

    /// The static hit cells `(col, row)` of the latest sweep, in reading
    /// order (a cell seen by several readings appears several times).
    pub fn static_cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.readings.iter().flatten().filter_map(Hit::cell)
    }

    /// The readings, for the noise wrapper ([`noise::SensorNoise`]).
    pub(crate) fn readings_mut(&mut self) -> &mut [Option<Hit>; READINGS] {
        &mut self.readings
    }

    /// Starts a new sweep: records pose and range, clears readings and stats.
    pub(crate) fn reset(&mut self, pose: Pose, max_range: Real) {
        self.pose = pose;
        self.max_range = max_range;
        self.readings = [None; READINGS];
        self.dropouts = [0; READINGS.div_ceil(64)];
        self.stats = SweepStats::default();
    }
}

/// `(cos k°, sin k°)` for `k = 0..360`.
static UNIT_DEGREES: LazyLock<[(Real, Real); READINGS]> = LazyLock::new(|| {
    let mut table = [(1.0, 0.0); READINGS];
    for (k, entry) in table.iter_mut().enumerate().skip(1) {
        let a = (k as Real).to_radians();
        *entry = (a.cos(), a.sin());
    }
    table
});

/// The unit direction of reading `i` for heading `theta`: the heading
/// rotated by `((i + 1) mod 360)°`, so reading 359 is exactly
/// `(cos θ, sin θ)`. Computed as a rotation of a fixed table, so a sweep costs
/// one `sin`/`cos` pair; every part of indoorsim (and every test) uses this
/// one function for beam directions.
///
/// ```
/// use indoorsim_core::sensor::beam_direction;
/// let d = beam_direction(0.3, 359);
/// assert_eq!((d.x, d.y), (0.3f64.cos(), 0.3f64.sin()));
/// let d = beam_direction(0.0, 89); // 90° from +x toward +y: down the rows
/// assert!((d.x).abs() < 1e-15 && d.y == 1.0);
/// ```
pub fn beam_direction(theta: Real, i: usize) -> Vector {
    rotate(theta.cos(), theta.sin(), i)
}

/// Reading `i`'s direction from a precomputed `(cos θ, sin θ)`.
#[inline(always)]
pub(crate) fn rotate(cos_t: Real, sin_t: Real, i: usize) -> Vector {
    let (ck, sk) = UNIT_DEGREES[(i + 1) % READINGS];
    Vector::new(cos_t * ck - sin_t * sk, sin_t * ck + cos_t * sk)
}

/// Checks a max range: positive and finite.
pub(crate) fn check_range(max_range: Real) -> Result<(), CoreError> {
    if max_range > 0.0 && max_range.is_finite() {
        Ok(())
    } else {
        Err(CoreError::InvalidParameter {
            name: "sensor.max_range".into(),
            value: max_range,
            expected: "> 0 and finite".into(),
        })
    }
}

/// The range sensor of a scenario, prepared once per static map.
#[derive(Debug, Clone)]
pub enum RangeSensor {
    /// The beams model.
    Beams(BeamSensor),
    /// The bins model.
    Bins(BinSensor),
}

impl RangeSensor {
    /// Prepares a sensor of `model` with range `max_range` cells on `grid`
    /// (its derived structures are built here, once). Fails when `max_range`
    /// is not positive and finite.
    ///
    /// ```
    /// use indoorsim_core::OccupancyGrid;
    /// use indoorsim_core::sensor::{RangeSensor, SensorModel};
    /// let grid = OccupancyGrid::new_free(4, 4);
    /// assert!(RangeSensor::new(&grid, 0.0, SensorModel::Bins).is_err());
    /// assert_eq!(RangeSensor::new(&grid, 5.0, SensorModel::Bins).unwrap().model(), SensorModel::Bins);
    /// ```
    pub fn new(grid: &OccupancyGrid, max_range: Real, model: SensorModel) -> Result<Self, CoreError> {
        Ok(match model {
            SensorModel::Beams => RangeSensor::Beams(BeamSensor::new(grid, max_range)?),
            SensorModel::Bins => RangeSensor::Bins(BinSensor::new(grid, max_range)?),
        })
    }

    /// The model of this sensor.
    pub fn model(&self) -> SensorModel {
        match self {
            RangeSensor::Beams(_) => SensorModel::Beams,
            RangeSensor::Bins(_) => SensorModel::Bins,
        }
    }

    /// The max range, cells.
    pub fn max_range(&self) -> Real {
        match self {
            RangeSensor::Beams(s) => s.max_range(),
            RangeSensor::Bins(s) => s.max_range(),
        }
    }

    /// Sweeps all 360 readings from `pose` among `movers` into `scan`.
    pub fn sweep(&self, pose: Pose, movers: &[MoverState], scan: &mut Scan) {
        match self {
            RangeSensor::Beams(s) => s.sweep(pose, movers, scan),
            RangeSensor::Bins(s) => s.sweep(pose, movers, scan),
        }
    }
}

/// Whether every field of `pose` is finite.
pub(crate) fn pose_is_finite(pose: &Pose) -> bool {
    pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beam_direction_reading_359_is_the_heading() {
        for theta in [0.0, 0.1, -2.0, 3.0, 7.5] {
            let d = beam_direction(theta, 359);
            assert_eq!((d.x, d.y), (theta.cos(), theta.sin()));
        }
    }

    #[test]
    fn beam_direction_reading_i_is_theta_plus_i_plus_one_degrees() {
        for i in 0..READINGS {
            let a = 0.7 + ((i + 1) as Real).to_radians();
            let d = beam_direction(0.7, i);
            assert!((d.x - a.cos()).abs() < 1e-12 && (d.y - a.sin()).abs() < 1e-12, "reading {i}");
        }
    }

    #[test]
    fn range_sensor_bad_range_names_the_field() {
        let grid = OccupancyGrid::new_free(2, 2);
        let err = RangeSensor::new(&grid, Real::NAN, SensorModel::Beams).unwrap_err();
        assert!(err.to_string().starts_with("sensor.max_range must be > 0 and finite"), "{err}");
        assert!(RangeSensor::new(&grid, -1.0, SensorModel::Beams).is_err());
        assert!(RangeSensor::new(&grid, Real::INFINITY, SensorModel::Bins).is_err());
    }

    #[test]
    fn sensor_model_parses_kebab_case() {
        let m: SensorModel = serde_saphyr::from_str("bins").unwrap();
        assert_eq!(m, SensorModel::Bins);
        assert_eq!(SensorModel::default(), SensorModel::Beams);
    }
}
