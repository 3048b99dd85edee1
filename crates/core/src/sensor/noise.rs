//! Sensor noise (SPEC §13): a wrapper applied to a finished [`Scan`] with a
//! seeded RNG passed in, the same for both sensor models.
//!
//! Per reading, in this order:
//!
//! 1. with probability `dropout` the reading is lost (`None`, and
//!    [`Scan::is_dropout`] tells it from a beam that saw nothing);
//! 2. else with probability `false_hit` it is a spurious return at a uniform
//!    distance in `[0, d)`, `d` the true distance (the max range when the
//!    beam saw nothing): a static hit in the cell at that distance;
//! 3. else a hit's distance gets Gaussian noise N(0, `range_sigma`²),
//!    clipped at 0; at or beyond the max range it becomes `None`.
//!
//! A noisy static reading marks the cell the beam is in at the noisy
//! distance (outside the map: `None`); a mover keeps its tag (tracking reads
//! the ground truth, SPEC §12). A reading whose distance did not change keeps
//! its exact cell. The collision judge never sees any of this.

use rand::RngExt;

use super::{Hit, HitKind, Scan};
use crate::error::CoreError;
use crate::math::{Real, standard_normal};

/// The noise of one range sensor. [`SensorNoise::OFF`] changes nothing.
///
/// ```
/// use indoorsim_core::OccupancyGrid;
/// use indoorsim_core::{Pose, sensor::{RangeSensor, Scan, SensorModel, SensorNoise}};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii(".....#").unwrap();
/// let sensor = RangeSensor::new(&grid, 10.0, SensorModel::Beams).unwrap();
/// let mut scan = Scan::new();
/// sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// SensorNoise::new(0.0, 1.0, 0.0).unwrap().apply(&mut scan, 6, 1, &mut rng);
/// assert!(scan.readings().iter().all(Option::is_none)); // every reading dropped
/// assert!(SensorNoise::new(-1.0, 0.0, 0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    range_sigma: Real,
    dropout: Real,
    false_hit: Real,
}

impl SensorNoise {
    /// No noise (the seed mode).
    pub const OFF: Self = Self { range_sigma: 0.0, dropout: 0.0, false_hit: 0.0 };

    /// Noise with range standard deviation `range_sigma` (cells, finite,
    /// ≥ 0) and the per-reading probabilities `dropout` and `false_hit` (in
    /// `[0, 1]`).
    pub fn new(range_sigma: Real, dropout: Real, false_hit: Real) -> Result<Self, CoreError> {
        let check = |name: &str, value: Real, ok: bool, expected: &str| {
            if ok {
                Ok(())
            } else {
                Err(CoreError::InvalidParameter { name: name.into(), value, expected: expected.into() })
            }
        };
        check("sensor.range_sigma", range_sigma, range_sigma.is_finite() && range_sigma >= 0.0, ">= 0 and finite")?;
        check("sensor.dropout", dropout, (0.0..=1.0).contains(&dropout), "in [0, 1]")?;
        check("sensor.false_hit", false_hit, (0.0..=1.0).contains(&false_hit), "in [0, 1]")?;
        Ok(Self { range_sigma, dropout, false_hit })
    }

    /// Range standard deviation, cells.
    pub fn range_sigma(&self) -> Real {
        self.range_sigma
    }

    /// Probability that a reading is lost.
    pub fn dropout(&self) -> Real {
        self.dropout
    }

    /// Probability that a reading is a spurious return.
    pub fn false_hit(&self) -> Real {
        self.false_hit
    }

    /// Whether this is [`SensorNoise::OFF`] (then [`SensorNoise::apply`]
    /// would change nothing and draws nothing; callers skip it).
    pub fn is_off(&self) -> bool {
        *self == Self::OFF
    }

    /// Applies the noise to every reading of `scan`, taken on a map of
    /// `width × height` cells, drawing from `rng` (module docs for the
    /// rules). Draws one uniform per reading for each probability that is
    /// not 0, plus two for each Gaussian.
    pub fn apply(&self, scan: &mut Scan, width: usize, height: usize, rng: &mut dyn rand::Rng) {
        let pose = scan.pose();
        let max_range = scan.max_range();
        let cell_at = |i: usize, distance: Real| {
            let p = pose.position() + super::beam_direction(pose.theta, i) * distance;
            let inside = p.x >= 0.0 && p.y >= 0.0 && p.x < width as Real && p.y < height as Real;
            inside.then(|| HitKind::Static { col: p.x as usize, row: p.y as usize })
        };
        for i in 0..scan.readings().len() {
            let reading = scan.readings()[i];
            let noisy = if self.dropout > 0.0 && rng.random::<Real>() < self.dropout {
                scan.mark_dropout(i);
                None
            } else if self.false_hit > 0.0 && rng.random::<Real>() < self.false_hit {
                let true_distance = reading.map_or(max_range, |hit| hit.distance);
                let distance = rng.random::<Real>() * true_distance;
                cell_at(i, distance).map(|kind| Hit { distance, kind })
            } else {
                match reading {
                    Some(hit) if self.range_sigma > 0.0 => {
                        let distance = (hit.distance + self.range_sigma * standard_normal(rng)).max(0.0);
                        let kind = match hit.kind {
                            HitKind::Static { .. } => cell_at(i, distance),
                            mover => Some(mover),
                        };
                        kind.filter(|_| distance < max_range).map(|kind| Hit { distance, kind })
                    }
                    other => other,
                }
            };
            scan.readings_mut()[i] = noisy;
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::grid::OccupancyGrid;
    use crate::math::Pose;
    use crate::sensor::{RangeSensor, SensorModel};

    /// A 40 × 40 room with a wall along x = 30, scanned from (10.5, 20.5).
    fn scan_of_wall(model: SensorModel) -> Scan {
        let mut grid = OccupancyGrid::new_free(40, 40);
        for y in 0..40 {
            grid.cells_mut()[y * 40 + 30] = 1;
        }
        let sensor = RangeSensor::new(&grid, 100.0, model).unwrap();
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(10.5, 20.5, 0.0), &[], &mut scan);
        scan
    }

    #[test]
    fn off_changes_nothing_and_is_skippable() {
        assert!(SensorNoise::OFF.is_off() && SensorNoise::new(0.0, 0.0, 0.0).unwrap().is_off());
        let exact = scan_of_wall(SensorModel::Beams);
        let mut scan = exact.clone();
        SensorNoise::OFF.apply(&mut scan, 40, 40, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(scan, exact);
    }

    #[test]
    fn range_noise_has_the_stated_spread_and_marks_the_cell_at_the_noisy_distance() {
        for model in [SensorModel::Beams, SensorModel::Bins] {
            let exact = scan_of_wall(model);
            let noise = SensorNoise::new(0.5, 0.0, 0.0).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut errors = Vec::new();
            for _ in 0..20 {
                let mut scan = exact.clone();
                noise.apply(&mut scan, 40, 40, &mut rng);
                for i in 0..360 {
                    let (Some(truth), Some(noisy)) = (exact.reading(i), scan.reading(i)) else { continue };
                    errors.push(noisy.distance - truth.distance);
                    let p = scan.pose().position() + scan.direction(i) * noisy.distance;
                    assert_eq!(noisy.cell(), Some((p.x as usize, p.y as usize)), "{model:?} reading {i}");
                }
            }
            let n = errors.len() as Real;
            let mean = errors.iter().sum::<Real>() / n;
            let std = (errors.iter().map(|e| (e - mean).powi(2)).sum::<Real>() / (n - 1.0)).sqrt();
            assert!(n > 1000.0 && mean.abs() < 0.05 && (std - 0.5).abs() < 0.05, "{model:?}: {mean} ± {std}, n {n}");
        }
    }

    #[test]
    fn dropout_and_false_hits_occur_at_their_rates() {
        let exact = scan_of_wall(SensorModel::Beams);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut lost, mut nearer, mut total) = (0, 0, 0);
        for _ in 0..50 {
            let mut scan = exact.clone();
            SensorNoise::new(0.0, 0.1, 0.2).unwrap().apply(&mut scan, 40, 40, &mut rng);
            for i in 0..360 {
                match (exact.reading(i), scan.reading(i)) {
                    (Some(_), None) => lost += 1,
                    (Some(truth), Some(noisy)) if noisy.distance < truth.distance => nearer += 1,
                    (Some(truth), Some(noisy)) => assert_eq!(truth, noisy, "σ = 0 keeps the exact hit"),
                    (None, Some(spurious)) => assert!(spurious.distance < 100.0 && spurious.is_static()),
                    (None, None) => {}
                }
                total += u32::from(exact.reading(i).is_some());
            }
        }
        // Beams toward the wall: spurious returns lie nearer, inside the room.
        let lost_rate = Real::from(lost) / Real::from(total);
        let nearer_rate = Real::from(nearer) / Real::from(total);
        assert!((lost_rate - 0.1).abs() < 0.02, "{lost_rate}");
        assert!((nearer_rate - 0.9 * 0.2).abs() < 0.03, "{nearer_rate}");
    }

    #[test]
    fn bad_parameters_name_their_key() {
        for (sigma, dropout, false_hit, key) in
            [(Real::NAN, 0.0, 0.0, "range_sigma"), (0.0, 1.5, 0.0, "dropout"), (0.0, 0.0, -0.1, "false_hit")]
        {
            let err = SensorNoise::new(sigma, dropout, false_hit).unwrap_err().to_string();
            assert!(err.contains(&format!("sensor.{key}")), "{err}");
        }
    }
}
