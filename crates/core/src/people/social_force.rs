//! The social force model (Helbing & Molnár 1995, "Social force model for
//! pedestrian dynamics", Phys. Rev. E 51, 4282) with the pedestrian
//! interaction and parameters that Moussaïd et al. (2009, "Experimental study
//! of the behavioural mechanisms underlying self-organization in human
//! crowds", Proc. R. Soc. B 276, 2755) fitted to recorded encounters, as
//! PySocialForce (and so robot_sf) uses them. Values and units in
//! `docs/model.md`, "People".
//!
//! A person `i` accelerates by the sum of
//! 1. the **driving** term `(v⁰ᵢ eᵢ − vᵢ) / τ` toward its next waypoint
//!    (Helbing & Molnár, `τ` = 0.5 s);
//! 2. the **interaction with each other pedestrian** `j` (Moussaïd et al.):
//!    with `u` the unit vector from `j` to `i` and `d` the centre distance,
//!    the interaction direction `w = λ(vⱼ − vᵢ) + u`, `B = γ|w|`, `θ` the
//!    signed angle from `u` to `w`:
//!    `f = A e^(−d/B) [e^(−(n′Bθ)²) ŵ − sign(θ) e^(−(nBθ)²) ŵ⊥]`
//!    (a slow-down along `ŵ` and a turn to the side, `ŵ⊥` its left normal).
//!    The robot interacts like a pedestrian;
//! 3. the **repulsion of the nearest wall** (Helbing, Farkas & Vicsek 2000,
//!    "Simulating dynamical features of escape panic", Nature 407, 487):
//!    `A_w e^((r − d)/B_w)` away from the wall, `d` the distance from the
//!    person's centre to the nearest ground-truth occupied square.
//!
//! The body and friction forces of Helbing, Farkas & Vicsek act only on
//! contact and are left out (people's own contacts are not judged). The
//! interaction's lengths are in metres as fitted; [`SocialForce::new`]
//! takes the map's metres per cell and everything else here is in cells.

use crate::math::{Point, Real, Vector};

/// Parameters of the social force model: cells and seconds unless named.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SocialForce {
    /// Metres per cell.
    pub metres_per_cell: Real,
    /// Relaxation time `τ` of the driving term, s.
    pub relaxation_s: Real,
    /// Interaction strength `A`, m/s².
    pub interaction_mps2: Real,
    /// `λ`, weight of the relative velocity in the interaction direction.
    pub lambda: Real,
    /// `γ`, interaction range per unit of `|w|`, m.
    pub gamma_m: Real,
    /// `n`, angular width of the turning term.
    pub n: Real,
    /// `n′`, angular width of the slowing term.
    pub n_prime: Real,
    /// Wall repulsion strength `A_w`, cells/s².
    pub wall_strength: Real,
    /// Wall repulsion range `B_w`, cells.
    pub wall_range: Real,
    /// Speeds are capped at this multiple of the desired speed.
    pub max_speed_factor: Real,
    /// Walls farther than this (cells) do not repel.
    pub wall_cutoff: Real,
    /// Pedestrians whose edges are farther apart than this (cells) do not
    /// interact (see [`INTERACTION_RADIUS_M`]).
    pub person_cutoff: Real,
}

/// Pedestrians farther apart than this (edge to edge, m) are not evaluated:
/// their push is below `A e^(−5/B)`, under 0.1 m/s² up to `B` = 1.4 m (a
/// relative speed of 1.5 m/s), so the interaction of a crowd is a few
/// neighbours per person rather than all pairs. (At 3 m the head-on test
/// drops to 93 of 100 encounters without contact: faster pairs need the
/// early anticipation.)
pub const INTERACTION_RADIUS_M: Real = 5.0;

/// The published values in metres and seconds.
pub mod paper {
    use crate::math::Real;
    /// `τ`, s (Helbing & Molnár 1995).
    pub const RELAXATION_S: Real = 0.5;
    /// `A`, m/s² (Moussaïd et al. 2009).
    pub const INTERACTION_MPS2: Real = 4.5;
    /// `λ` (Moussaïd et al. 2009).
    pub const LAMBDA: Real = 2.0;
    /// `γ` (Moussaïd et al. 2009).
    pub const GAMMA: Real = 0.35;
    /// `n` (Moussaïd et al. 2009).
    pub const N: Real = 2.0;
    /// `n′` (Moussaïd et al. 2009).
    pub const N_PRIME: Real = 3.0;
    /// `A_w`, m/s²: 2000 N on 80 kg (Helbing, Farkas & Vicsek 2000).
    pub const WALL_STRENGTH: Real = 25.0;
    /// `B_w`, m (Helbing, Farkas & Vicsek 2000).
    pub const WALL_RANGE: Real = 0.08;
    /// `v_max / v⁰` (Helbing & Molnár 1995).
    pub const MAX_SPEED_FACTOR: Real = 1.3;
}

/// Repulsions are cut where `exp(−distance/range)` falls below `exp(−CUTOFF_RANGES)`.
const CUTOFF_RANGES: Real = 8.0;

/// Distances below this (cells) have no direction; such pairs exert nothing.
const DIRECTION_EPS: Real = 1e-9;

/// Another body a person avoids: a pedestrian or the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Centre, cells.
    pub position: Point,
    /// Velocity, cells/s.
    pub velocity: Vector,
    /// Radius, cells.
    pub radius: Real,
}

impl SocialForce {
    /// The published parameter set on a map of `metres_per_cell`.
    ///
    /// ```
    /// use indoorsim_core::people::SocialForce;
    /// let model = SocialForce::new(0.05);
    /// assert!((model.wall_range - 1.6).abs() < 1e-12); // 0.08 m
    /// assert!((model.wall_strength - 500.0).abs() < 1e-9); // 25 m/s²
    /// ```
    pub fn new(metres_per_cell: Real) -> Self {
        let m = metres_per_cell;
        let wall_range = paper::WALL_RANGE / m;
        Self {
            metres_per_cell: m,
            relaxation_s: paper::RELAXATION_S,
            interaction_mps2: paper::INTERACTION_MPS2,
            lambda: paper::LAMBDA,
            gamma_m: paper::GAMMA,
            n: paper::N,
            n_prime: paper::N_PRIME,
            wall_strength: paper::WALL_STRENGTH / m,
            wall_range,
            max_speed_factor: paper::MAX_SPEED_FACTOR,
            wall_cutoff: CUTOFF_RANGES * wall_range,
            person_cutoff: INTERACTION_RADIUS_M / m,
        }
    }

    /// The driving acceleration `(desired − velocity) / τ`, cells/s².
    ///
    /// ```
    /// use indoorsim_core::{Vector, people::SocialForce};
    /// let f = SocialForce::new(0.1).driving(Vector::new(2.0, 0.0), Vector::zeros());
    /// assert_eq!(f, Vector::new(4.0, 0.0));
    /// ```
    pub fn driving(&self, desired: Vector, velocity: Vector) -> Vector {
        (desired - velocity) / self.relaxation_s
    }

    /// The interaction (cells/s²) of `other` with the pedestrian `me`, with
    /// `d` measured edge to edge (the discs' radii off the centre distance,
    /// at least 0); zero when the two centres coincide, and cut where
    /// `d > CUTOFF_RANGES · B` (below e⁻⁸ of `A`) or beyond
    /// [`SocialForce::person_cutoff`]. The angle `θ` comes from [`fast_atan2`].
    ///
    /// ```
    /// use indoorsim_core::{Point, Vector, people::{Body, SocialForce}};
    /// let model = SocialForce::new(0.1);
    /// // Both standing, 1 m apart on the x axis: w = u, B = γ, θ = 0, so the
    /// // push is A·e^(−1/0.35) straight away from the other (m/s², here in cells/s²).
    /// let me = Body { position: Point::origin(), velocity: Vector::zeros(), radius: 0.0 };
    /// let other = Body { position: Point::new(10.0, 0.0), velocity: Vector::zeros(), radius: 0.0 };
    /// let f = model.person_repulsion(&me, &other);
    /// let expected = 4.5 * (-1.0_f64 / 0.35).exp() / 0.1;
    /// assert!((f.x + expected).abs() < 1e-9 && f.y.abs() < 1e-12);
    /// ```
    pub fn person_repulsion(&self, me: &Body, other: &Body) -> Vector {
        let m = self.metres_per_cell;
        let away = me.position - other.position;
        let centres2 = away.norm_squared();
        let reach = self.person_cutoff + me.radius + other.radius;
        if centres2 > reach * reach || centres2 < (DIRECTION_EPS / m) * (DIRECTION_EPS / m) {
            return Vector::zeros();
        }
        let centres = centres2.sqrt();
        let u = away / centres;
        let d = ((centres - (me.radius + other.radius)) * m).max(0.0);
        let w = (other.velocity - me.velocity) * (self.lambda * m) + u;
        let w_len = w.norm();
        let b = self.gamma_m * w_len;
        if b <= 0.0 || d > CUTOFF_RANGES * b {
            return Vector::zeros();
        }
        let w_hat = w / w_len;
        let theta = fast_atan2(u.x * w_hat.y - u.y * w_hat.x, u.dot(&w_hat));
        // e^(−d/B − (nBθ)²) and e^(−d/B − (n′Bθ)²) from two exponentials.
        let q = (b * theta).powi(2);
        let turning = fast_exp(-d / b - self.n * self.n * q);
        let slowing = turning * fast_exp(-(self.n_prime * self.n_prime - self.n * self.n) * q);
        let left = Vector::new(-w_hat.y, w_hat.x);
        let sign = if theta > 0.0 {
            1.0
        } else if theta < 0.0 {
            -1.0
        } else {
            0.0
        };
        (w_hat * slowing - left * (sign * turning)) * (self.interaction_mps2 / m)
    }

    /// The repulsion (cells/s²) of a wall whose nearest point to a person
    /// of `radius` at `position` is `nearest`: `A_w e^((r − d)/B_w)` away
    /// from the wall, `d` the centre's distance; zero when the person's edge
    /// is farther than [`SocialForce::wall_cutoff`] or the centre is on the wall.
    ///
    /// ```
    /// use indoorsim_core::{Point, people::SocialForce};
    /// let model = SocialForce::new(0.1);
    /// // Centre 0.4 m from a wall on the left, radius 0.25 m: 25·e^(−0.15/0.08) m/s², pointing right.
    /// let f = model.wall_repulsion(Point::new(4.0, 7.0), 2.5, Point::new(0.0, 7.0));
    /// assert!((f.x - 25.0 * (-0.15_f64 / 0.08).exp() / 0.1).abs() < 1e-9 && f.y == 0.0);
    /// ```
    pub fn wall_repulsion(&self, position: Point, radius: Real, nearest: Point) -> Vector {
        let away = position - nearest;
        let d = away.norm();
        if d < DIRECTION_EPS || d - radius > self.wall_cutoff {
            return Vector::zeros();
        }
        away * (self.wall_strength * ((radius - d) / self.wall_range).exp() / d)
    }

    /// `velocity` capped at `max_speed_factor × desired_speed` (cells/s).
    pub fn cap_speed(&self, velocity: Vector, desired_speed: Real) -> Vector {
        let limit = self.max_speed_factor * desired_speed;
        let speed = velocity.norm();
        if speed > limit && speed > 0.0 { velocity * (limit / speed) } else { velocity }
    }
}

/// `eˣ` within a relative 1e-9 for `x ≤ 0` (0 below −700): `2ᵏ · p(r)` with
/// `r = x − k ln 2`, `|r| ≤ ln 2 / 2`, and `p` the degree-9 Taylor polynomial;
/// plain arithmetic, so the same bits on every platform.
///
/// ```
/// use indoorsim_core::people::social_force::fast_exp;
/// assert!((fast_exp(-1.0) / (-1.0_f64).exp() - 1.0).abs() < 1e-9);
/// assert_eq!(fast_exp(-800.0), 0.0);
/// ```
pub fn fast_exp(x: Real) -> Real {
    if x < -700.0 {
        return 0.0;
    }
    let k = (x * std::f64::consts::LOG2_E).round();
    let r = x - k * std::f64::consts::LN_2;
    let mut p = 1.0 / 362_880.0;
    for c in [1.0 / 40_320.0, 1.0 / 5040.0, 1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0] {
        p = p * r + c;
    }
    p * Real::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// `atan2(y, x)` within 1e-5 rad, from a minimax polynomial of `atan` on
/// [−1, 1] (Abramowitz & Stegun 4.4.49's form): plain arithmetic, so the same
/// bits on every platform, and several times cheaper than `libm`'s.
///
/// ```
/// use indoorsim_core::people::social_force::fast_atan2;
/// assert!((fast_atan2(1.0, -1.0) - 0.75 * std::f64::consts::PI).abs() < 1e-5);
/// assert_eq!(fast_atan2(0.0, 0.0), 0.0);
/// ```
pub fn fast_atan2(y: Real, x: Real) -> Real {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let a = ax.min(ay) / ax.max(ay);
    let s = a * a;
    let mut r = ((((-0.0117212 * s + 0.05265332) * s - 0.11643287) * s + 0.19354346) * s - 0.33262347) * s + 0.99997726;
    r *= a;
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 { -r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_exp_is_within_1e_9_of_exp() {
        for i in 0..=70_000 {
            let x = -700.0 + i as Real * 0.01;
            let (fast, exact) = (fast_exp(x), x.exp());
            assert!((fast / exact - 1.0).abs() < 1e-9, "{x}: {fast} vs {exact}");
        }
        assert_eq!(fast_exp(0.0), 1.0);
    }

    #[test]
    fn fast_atan2_is_within_1e_5_of_atan2() {
        for i in 0..20_000 {
            let angle = -3.2 + 6.4 * i as Real / 20_000.0;
            for radius in [1e-6, 1.0, 7e5] {
                let (y, x) = (radius * angle.sin(), radius * angle.cos());
                assert!((fast_atan2(y, x) - y.atan2(x)).abs() < 1e-5, "{y} {x}");
            }
        }
        assert_eq!(fast_atan2(0.0, -1.0), std::f64::consts::PI);
        assert_eq!(fast_atan2(-2.0, 0.0), -std::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn person_repulsion_matches_a_hand_computation_off_axis() {
        // i at the origin standing, j at (1 m, 1 m) walking at (−1, 0) m/s, 1 cell = 0.5 m.
        let model = SocialForce::new(0.5);
        let other = Body { position: Point::new(2.0, 2.0), velocity: Vector::new(-2.0, 0.0), radius: 0.4 };
        let me = Body { position: Point::origin(), velocity: Vector::zeros(), radius: 0.6 };
        let f = model.person_repulsion(&me, &other) * 0.5;
        let centres: Real = 2.0_f64.sqrt();
        let u = Vector::new(-1.0, -1.0) / centres;
        let d = centres - 0.5; // edge to edge: radii 0.2 m + 0.3 m
        let w = Vector::new(-2.0, 0.0) + u;
        let b = 0.35 * w.norm();
        let w_hat = w / w.norm();
        let theta = (u.x * w_hat.y - u.y * w_hat.x).atan2(u.dot(&w_hat));
        let left = Vector::new(-w_hat.y, w_hat.x);
        let expected = 4.5
            * (w_hat * (-d / b - (3.0 * b * theta).powi(2)).exp()
                - left * (theta.signum() * (-d / b - (2.0 * b * theta).powi(2)).exp()));
        // The fast atan2 and exp are within 1e-5 rad and 1e-9: a relative 1e-4 here.
        assert!((f - expected).norm() < 1e-4 * expected.norm(), "{f:?} vs {expected:?}");
    }

    #[test]
    fn person_repulsion_turns_both_of_an_offset_head_on_pair_apart() {
        // Two walkers on nearly the same line, toward each other, 3 m apart.
        let model = SocialForce::new(0.1);
        let (a, b) = (Point::new(0.0, 0.0), Point::new(30.0, 1.0));
        let (va, vb) = (Vector::new(13.0, 0.0), Vector::new(-13.0, 0.0));
        let (a, b) = (Body { position: a, velocity: va, radius: 2.5 }, Body { position: b, velocity: vb, radius: 2.5 });
        let (fa, fb) = (model.person_repulsion(&a, &b), model.person_repulsion(&b, &a));
        assert!(fa.x < 0.0 && fb.x > 0.0, "both slow down: {fa:?} {fb:?}");
        assert!(fa.y < 0.0 && fb.y > 0.0, "both step aside, away from each other: {fa:?} {fb:?}");
    }

    #[test]
    fn repulsions_vanish_beyond_their_cutoffs() {
        let model = SocialForce::new(0.1);
        let far = Body { position: Point::new(400.0, 0.0), velocity: Vector::zeros(), radius: 2.5 };
        let me = Body { position: Point::origin(), velocity: Vector::zeros(), radius: 2.5 };
        assert_eq!(model.person_repulsion(&me, &far), Vector::zeros());
        // Head-on at 2.6 m/s, so B ≈ 2.2 m, but beyond the 5 m radius.
        let fast = Body { position: Point::new(55.5, 0.0), velocity: Vector::new(-26.0, 0.0), radius: 2.5 };
        assert_eq!(model.person_repulsion(&me, &fast), Vector::zeros());
        let near = Body { position: Point::new(54.5, 0.0), ..fast };
        assert!(model.person_repulsion(&me, &near).x < 0.0);
        let wall = Point::new(model.wall_cutoff + 3.5, 0.0);
        assert_eq!(model.wall_repulsion(Point::origin(), 2.5, wall), Vector::zeros());
    }

    #[test]
    fn cap_speed_limits_to_the_factor() {
        let model = SocialForce::new(0.1);
        let capped = model.cap_speed(Vector::new(30.0, 40.0), 10.0);
        assert!((capped.norm() - 13.0).abs() < 1e-12);
        assert_eq!(model.cap_speed(Vector::new(3.0, 4.0), 10.0), Vector::new(3.0, 4.0));
    }
}
