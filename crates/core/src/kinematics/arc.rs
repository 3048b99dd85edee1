//! Exact poses along a constant-wheel-speed step (SPEC §13 turn-while-travel).
//!
//! With both wheel speeds constant the body speeds `(v, ω)` are constant, so
//! after `τ` seconds the heading is `θ₀ + ωτ` and the centre has moved along
//! the chord of the arc: length `vτ · sinc(ωτ/2)` in the direction
//! `θ₀ + ωτ/2` (with `sinc x = sin x / x`). Written this way the formula has
//! no `v/ω` term, so it is exact and stable for every `ω`, including the
//! straight case `ω = 0`.

use crate::math::{Point, Pose, Real, Vector, wrap_angle};

/// `sin(x) / x`, with its Taylor series near 0 (where the quotient would
/// lose precision); 1 at `x = 0`.
///
/// ```
/// use indoorsim_core::kinematics::arc::sinc;
/// assert_eq!(sinc(0.0), 1.0);
/// assert!((sinc(std::f64::consts::FRAC_PI_2) - 2.0 / std::f64::consts::PI).abs() < 1e-15);
/// ```
pub fn sinc(x: Real) -> Real {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// The centre's displacement after `tau` seconds at body speeds `(speed,
/// omega)` from heading `theta` (cells): the chord of the arc.
pub fn chord(theta: Real, speed: Real, omega: Real, tau: Real) -> Vector {
    let half = 0.5 * omega * tau;
    let length = speed * tau * sinc(half);
    let direction = theta + half;
    Vector::new(direction.cos(), direction.sin()) * length
}

/// The pose after `tau` seconds at constant body speeds `(speed, omega)`
/// (cells/s, rad/s) from `start`; the heading is wrapped into `(−π, π]`.
///
/// ```
/// use indoorsim_core::{Pose, kinematics::arc::pose_after};
/// use std::f64::consts::PI;
/// // A quarter circle of radius 2 to the right (toward +y): from (0, 0)
/// // facing +x to (2, 2) facing +y.
/// let end = pose_after(Pose::new(0.0, 0.0, 0.0), PI, PI / 2.0, 1.0);
/// assert!((end.x - 2.0).abs() < 1e-12 && (end.y - 2.0).abs() < 1e-12);
/// assert!((end.theta - PI / 2.0).abs() < 1e-12);
/// ```
pub fn pose_after(start: Pose, speed: Real, omega: Real, tau: Real) -> Pose {
    let p = start.position() + chord(start.theta, speed, omega, tau);
    Pose::new(p.x, p.y, wrap_angle(start.theta + omega * tau))
}

/// The centre of the arc's circle and its signed radius `v/ω` (positive:
/// the centre lies to `+y` of the heading, a right turn on the map), or
/// `None` for a straight step (`ω = 0` or `v = 0`).
pub fn circle(start: Pose, speed: Real, omega: Real) -> Option<(Point, Real)> {
    if omega == 0.0 || speed == 0.0 {
        return None;
    }
    let radius = speed / omega;
    let normal = Vector::new(-start.theta.sin(), start.theta.cos());
    Some((start.position() + normal * radius, radius))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Euler integration with a million tiny steps: an independent reference.
    fn integrate(start: Pose, v: Real, w: Real, tau: Real) -> Pose {
        let n = 200_000;
        let dt = tau / Real::from(n);
        let (mut x, mut y, mut th) = (start.x, start.y, start.theta);
        for _ in 0..n {
            let mid = th + 0.5 * w * dt;
            x += v * dt * mid.cos();
            y += v * dt * mid.sin();
            th += w * dt;
        }
        Pose::new(x, y, wrap_angle(th))
    }

    #[test]
    fn straight_and_in_place_limits() {
        let p = pose_after(Pose::new(1.0, 2.0, 0.5), 3.0, 0.0, 2.0);
        assert!((p.x - (1.0 + 6.0 * 0.5f64.cos())).abs() < 1e-12 && (p.y - (2.0 + 6.0 * 0.5f64.sin())).abs() < 1e-12);
        let q = pose_after(Pose::new(1.0, 2.0, 0.5), 0.0, 1.0, 2.0);
        assert_eq!(q.position(), Point::new(1.0, 2.0));
        assert!((q.theta - 2.5).abs() < 1e-12);
        assert_eq!(circle(Pose::new(0.0, 0.0, 0.0), 1.0, 0.0), None);
    }

    #[test]
    fn the_circle_holds_every_pose() {
        let start = Pose::new(3.0, -1.0, 2.0);
        let (c, r) = circle(start, 2.0, -0.7).unwrap();
        for k in 0..10 {
            let p = pose_after(start, 2.0, -0.7, Real::from(k) * 0.9).position();
            assert!(((p - c).norm() - r.abs()).abs() < 1e-12);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn pose_after_matches_fine_integration(
            x in -50.0..50.0f64, y in -50.0..50.0f64, th in -4.0..4.0f64,
            v in 0.0..30.0f64, w in prop_oneof![Just(0.0), -3.0..3.0f64, -1e-6..1e-6f64], tau in 0.0..2.0f64,
        ) {
            let start = Pose::new(x, y, th);
            let exact = pose_after(start, v, w, tau);
            let reference = integrate(start, v, w, tau);
            prop_assert!((exact.position() - reference.position()).norm() < 1e-6, "{exact:?} vs {reference:?}");
            prop_assert!(wrap_angle(exact.theta - reference.theta).abs() < 1e-9);
        }
    }
}
