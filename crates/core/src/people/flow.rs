//! Flows of people (SPEC §13 `[[flows]]`): people who appear at a rate in a
//! spawn rectangle, walk to a point of a destination rectangle and vanish
//! there.
//!
//! Arrivals are a Poisson process: the gaps between spawns are exponential
//! with mean `60 / rate_per_min` seconds. A spawn draws its position and
//! destination uniformly in the rectangles; a position whose disc would
//! overlap the robot, another person, a wall or the map's edge is drawn
//! again (up to [`SPAWN_TRIES`] times), and when all fail the spawn waits for
//! the next step, as it does while [`MAX_CROWD`] people are in the world.
//! Every draw comes from the crowd's flow stream, itself
//! seeded from the people's stream, so spawn times and positions replay by
//! seed.

use crate::error::CoreError;
use crate::math::{Point, Real};

use super::DesiredSpeed;

/// Positions drawn per spawn and step before the spawn waits for the next step.
pub const SPAWN_TRIES: usize = 16;

/// Flows spawn nobody while this many people are in the world (the spawn
/// waits), so a step's work stays bounded whatever the rates.
pub const MAX_CROWD: usize = 256;

/// An axis-aligned rectangle, cells: `min` is its corner of smallest
/// coordinates, `max` the opposite one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Area {
    /// Corner of smallest `x` and `y`, cells.
    pub min: Point,
    /// Corner of largest `x` and `y`, cells.
    pub max: Point,
}

impl Area {
    /// A uniform point of the rectangle.
    pub(crate) fn sample(&self, rng: &mut dyn rand::Rng) -> Point {
        Point::new(lerp(self.min.x, self.max.x, unit(rng)), lerp(self.min.y, self.max.y, unit(rng)))
    }
}

/// `a + (b − a)·t`.
fn lerp(a: Real, b: Real, t: Real) -> Real {
    a + (b - a) * t
}

/// A uniform draw in [0, 1).
fn unit(rng: &mut dyn rand::Rng) -> Real {
    (rng.next_u64() >> 11) as Real / (1u64 << 53) as Real
}

/// One flow as a scenario describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowSpec {
    /// Mean spawns per minute of simulated time.
    pub rate_per_min: Real,
    /// Where people appear.
    pub spawn: Area,
    /// Where they walk to (a uniform point of it) and vanish.
    pub destination: Area,
    /// Radius of each person's disc, cells.
    pub radius: Real,
    /// Desired speed of each person.
    pub speed: DesiredSpeed,
    /// Whether the flow's people walk as if the robot were not there.
    pub ignores_robot: bool,
    /// How long the flow has been running when the mission starts, s: the
    /// crowd is simulated from `−phase_s` (the robot standing at its start).
    pub phase_s: Real,
}

/// When a flow spawns next.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FlowClock {
    /// Simulated time of the next spawn, s.
    pub(crate) next_s: Real,
}

impl FlowClock {
    /// The clock of `flow`, whose first spawn follows one gap after `−phase_s`.
    pub(crate) fn new(flow: &FlowSpec, rng: &mut dyn rand::Rng) -> Self {
        Self { next_s: -flow.phase_s + gap_s(flow, rng) }
    }

    /// After a spawn: the next one is a gap later.
    pub(crate) fn spawned(&mut self, flow: &FlowSpec, rng: &mut dyn rand::Rng) {
        self.next_s += gap_s(flow, rng);
    }
}

/// An exponential gap with mean `60 / rate_per_min` seconds.
fn gap_s(flow: &FlowSpec, rng: &mut dyn rand::Rng) -> Real {
    -(1.0 - unit(rng)).ln() * 60.0 / flow.rate_per_min
}

fn invalid(name: String, value: Real, expected: &str) -> CoreError {
    CoreError::InvalidParameter { name, value, expected: expected.to_owned() }
}

impl FlowSpec {
    /// Checks the values of flow `index` (errors name `flows[i].…`).
    pub(crate) fn validate(&self, index: usize) -> Result<(), CoreError> {
        let key = |k: &str| format!("flows[{index}].{k}");
        if !(self.rate_per_min.is_finite() && self.rate_per_min > 0.0) {
            return Err(invalid(key("rate_per_min"), self.rate_per_min, "> 0 and finite"));
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(invalid(key("radius"), self.radius, "> 0 and finite"));
        }
        if let DesiredSpeed::Fixed(v) = self.speed
            && !(v.is_finite() && v > 0.0)
        {
            return Err(invalid(key("speed"), v, "> 0 and finite"));
        }
        if !(self.phase_s.is_finite() && self.phase_s >= 0.0) {
            return Err(invalid(key("phase"), self.phase_s, ">= 0 and finite"));
        }
        for (name, area) in [("spawn", &self.spawn), ("destination", &self.destination)] {
            for (axis, lo, hi) in [("x", area.min.x, area.max.x), ("y", area.min.y, area.max.y)] {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(invalid(key(&format!("{name}.{axis}")), hi - lo, "finite with min <= max"));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn flow(rate_per_min: Real) -> FlowSpec {
        let area = Area { min: Point::new(0.0, 0.0), max: Point::new(10.0, 5.0) };
        FlowSpec {
            rate_per_min,
            spawn: area,
            destination: area,
            radius: 1.0,
            speed: DesiredSpeed::Fixed(1.0),
            ignores_robot: false,
            phase_s: 0.0,
        }
    }

    #[test]
    fn gaps_are_exponential_with_the_rate() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let f = flow(30.0);
        let gaps: Vec<Real> = (0..20_000).map(|_| gap_s(&f, &mut rng)).collect();
        let mean = gaps.iter().sum::<Real>() / gaps.len() as Real;
        assert!((mean - 2.0).abs() < 0.05, "mean gap {mean} s, expected 2 s");
        let above = gaps.iter().filter(|g| **g > 2.0).count() as Real / gaps.len() as Real;
        assert!((above - (-1.0_f64).exp()).abs() < 0.01, "P(gap > mean) = {above}");
    }

    #[test]
    fn samples_fill_the_rectangle() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let area = Area { min: Point::new(2.0, 3.0), max: Point::new(4.0, 7.0) };
        let points: Vec<Point> = (0..4000).map(|_| area.sample(&mut rng)).collect();
        assert!(points.iter().all(|p| (2.0..4.0).contains(&p.x) && (3.0..7.0).contains(&p.y)));
        let left = points.iter().filter(|p| p.x < 3.0).count();
        assert!((1800..2200).contains(&left), "{left} of 4000 in the left half");
    }

    #[test]
    fn bad_values_name_the_field() {
        assert_eq!(
            flow(0.0).validate(2).unwrap_err().to_string(),
            "flows[2].rate_per_min must be > 0 and finite, got 0"
        );
        let mut f = flow(1.0);
        f.destination.max.x = -1.0;
        assert!(f.validate(0).unwrap_err().to_string().starts_with("flows[0].destination.x"));
    }
}
