//! Actuator noise (SPEC §13): the drive does not do exactly what it is told.
//!
//! Three standard deviations, all 0 by default (the exact drive):
//! - `turn_sigma` (rad per rad): a commanded rotation `Δθ` becomes
//!   `Δθ·(1 + η)`, `η ~ N(0, turn_sigma²)`;
//! - `travel_sigma` (fraction): a commanded speed `v` becomes `v·(1 + ε)`,
//!   `ε ~ N(0, travel_sigma²)` (so the distance driven in the commanded
//!   time is off by the same fraction);
//! - `heading_drift` (rad per cell): while driving, the heading turns by
//!   `δ` per cell driven, `δ ~ N(0, heading_drift²)` (a yaw rate `δ·v`).
//!
//! The noise is drawn once per **motion command** with
//! [`ActuatorNoise::perturb`]: a turn-and-travel turn or travel, or one
//! turn-while-travel control step. A command with constant body speeds
//! stays one with constant (perturbed) speeds, so the true motion is an
//! exact [`MotionSegment::Arc`] the collision judge can judge exactly.

use crate::error::CoreError;
use crate::kinematics::MotionSegment;
use crate::math::{Real, standard_normal};

/// Actuator noise parameters (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorNoise {
    turn_sigma: Real,
    travel_sigma: Real,
    heading_drift: Real,
}

fn sigma(name: &str, value: Real) -> Result<Real, CoreError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter { name: name.to_owned(), value, expected: ">= 0 and finite".to_owned() })
    }
}

impl ActuatorNoise {
    /// The exact drive.
    pub const OFF: ActuatorNoise = ActuatorNoise { turn_sigma: 0.0, travel_sigma: 0.0, heading_drift: 0.0 };

    /// Noise with these standard deviations; errors name `robot.turn_sigma`,
    /// `robot.travel_sigma` or `robot.heading_drift` when one is negative or
    /// not finite.
    pub fn new(turn_sigma: Real, travel_sigma: Real, heading_drift: Real) -> Result<Self, CoreError> {
        Ok(Self {
            turn_sigma: sigma("robot.turn_sigma", turn_sigma)?,
            travel_sigma: sigma("robot.travel_sigma", travel_sigma)?,
            heading_drift: sigma("robot.heading_drift", heading_drift)?,
        })
    }

    /// Whether every deviation is 0.
    pub fn is_off(&self) -> bool {
        self.turn_sigma == 0.0 && self.travel_sigma == 0.0 && self.heading_drift == 0.0
    }

    /// The true motion of the commanded `segment`: an arc from the same
    /// start pose over the same time with perturbed body speeds. Three
    /// normals are drawn per command, in the order `η`, `ε`, `δ`, whatever
    /// the segment's kind.
    ///
    /// ```
    /// use indoorsim_core::{MotionSegment, Pose, kinematics::noise::ActuatorNoise};
    /// use rand::SeedableRng;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    /// let cmd = MotionSegment::Arc { start: Pose::new(0.0, 0.0, 0.0), speed: 10.0, omega: 0.0, start_s: 0.0, duration_s: 1.0 };
    /// let exact = ActuatorNoise::OFF.perturb(&cmd, &mut rng);
    /// assert_eq!(exact.end_pose(), cmd.end_pose());
    /// let noisy = ActuatorNoise::new(0.0, 0.1, 0.0).unwrap().perturb(&cmd, &mut rng);
    /// assert!(noisy.end_pose().y == 0.0 && noisy.end_pose().x != 10.0);
    /// ```
    pub fn perturb(&self, segment: &MotionSegment, rng: &mut dyn rand::Rng) -> MotionSegment {
        let (eta, epsilon, delta) = (standard_normal(rng), standard_normal(rng), standard_normal(rng));
        let (v, omega) = segment.body_speeds();
        let speed = v * (1.0 + self.travel_sigma * epsilon);
        let omega = omega * (1.0 + self.turn_sigma * eta) + self.heading_drift * delta * speed;
        MotionSegment::Arc {
            start: segment.start_pose(),
            speed: speed.max(0.0),
            omega,
            start_s: segment.start_s(),
            duration_s: segment.duration_s(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Pose;
    use rand::SeedableRng;

    #[test]
    fn rejects_negative_and_nan() {
        assert!(ActuatorNoise::new(-0.1, 0.0, 0.0).is_err());
        assert!(ActuatorNoise::new(0.0, Real::NAN, 0.0).is_err());
        assert!(ActuatorNoise::new(0.0, 0.0, 0.001).is_ok_and(|n| !n.is_off()));
    }

    #[test]
    fn spread_matches_the_sigmas() {
        // 4000 draws of a 1 rad turn with turn_sigma 0.05: sample std of the angle ≈ 0.05.
        let noise = ActuatorNoise::new(0.05, 0.0, 0.0).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let turn = MotionSegment::Turn {
            position: crate::math::Point::new(1.0, 1.0),
            start_heading: 0.0,
            angle: 1.0,
            start_s: 0.0,
            duration_s: 1.0,
        };
        let angles: Vec<Real> = (0..4000)
            .map(|_| {
                let s = noise.perturb(&turn, &mut rng);
                assert_eq!(s.end_pose().position(), turn.end_pose().position(), "a turn stays in place");
                s.rotation_rad()
            })
            .collect();
        let mean = angles.iter().sum::<Real>() / 4000.0;
        let std = (angles.iter().map(|a| (a - mean).powi(2)).sum::<Real>() / 3999.0).sqrt();
        assert!((mean - 1.0).abs() < 0.005 && (std - 0.05).abs() < 0.005, "{mean} {std}");
        // Drift bends a straight travel: 10 cells at δ ~ N(0, 0.01²) rad/cell.
        let drift = ActuatorNoise::new(0.0, 0.0, 0.01).unwrap();
        let travel = MotionSegment::Arc {
            start: Pose::new(0.0, 0.0, 0.0),
            speed: 10.0,
            omega: 0.0,
            start_s: 0.0,
            duration_s: 1.0,
        };
        let bent = drift.perturb(&travel, &mut rng);
        assert!(bent.end_pose().theta != 0.0 && (bent.distance() - 10.0).abs() < 1e-12);
    }
}
