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

use std::sync::LazyLock;

use crate::math::{Point, Real, Vector};
use crate::sensor::jump_simd::portable_forced;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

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

/// `L` pedestrian pairs for [`SocialForce::interactions`], one field per
/// argument of [`SocialForce::interaction`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Encounters<const L: usize> {
    /// From the other's centre to mine, cells.
    pub(crate) away_x: [Real; L],
    /// From the other's centre to mine, cells.
    pub(crate) away_y: [Real; L],
    /// Squared centre distance, cells².
    pub(crate) centres2: [Real; L],
    /// The other's velocity minus mine, cells/s.
    pub(crate) relative_x: [Real; L],
    /// The other's velocity minus mine, cells/s.
    pub(crate) relative_y: [Real; L],
    /// Sum of the radii, cells.
    pub(crate) radii: [Real; L],
}

impl<const L: usize> Encounters<L> {
    /// `L` lanes of zeros (a cut push: zero `centres2`).
    pub(crate) fn zeroed() -> Self {
        let zero = [0.0; L];
        Self { away_x: zero, away_y: zero, centres2: zero, relative_x: zero, relative_y: zero, radii: zero }
    }
}

/// A pair's push from [`SocialForce::interactions_all`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Push {
    /// The push (cells/s²), `+0` where it is cut.
    pub(crate) force: Vector,
    /// Whether the push is not cut ([`SocialForce::interaction`] is `Some`).
    pub(crate) kept: bool,
}

/// The constants of [`SocialForce::in_reach`] (see [`SocialForce::reach_test`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ReachTest {
    /// [`SocialForce::person_cutoff`], cells.
    cutoff: Real,
    /// Squared centre distances below this (cells²) have no direction.
    coincide2: Real,
}

impl ReachTest {
    /// [`SocialForce::in_reach`] of radii `me` and `other` at squared centre
    /// distance `centres2` (cells²).
    #[inline]
    pub(crate) fn passes(&self, centres2: Real, me: Real, other: Real) -> bool {
        let reach = self.cutoff + me + other;
        // `|` rather than `||`: no branch on data that flips pair to pair.
        !((centres2 > reach * reach) | (centres2 < self.coincide2))
    }
}

/// `L` lanes of `f(lane)`.
#[inline(always)]
fn lanes<const L: usize>(f: impl FnMut(usize) -> Real) -> [Real; L] {
    std::array::from_fn(f)
}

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
        let away = me.position - other.position;
        let centres2 = away.norm_squared();
        if !self.in_reach(centres2, me.radius, other.radius) {
            return Vector::zeros();
        }
        self.interaction(away, centres2, other.velocity - me.velocity, me.radius + other.radius)
            .unwrap_or_else(Vector::zeros)
    }

    /// Whether a pedestrian of radius `me` can feel one of radius `other`
    /// whose centre is `centres2` (squared, cells²) away: within
    /// [`SocialForce::person_cutoff`] edge to edge, and not on the same spot.
    /// The first test of [`SocialForce::person_repulsion`], which is zero
    /// where this is `false`.
    #[inline]
    pub(crate) fn in_reach(&self, centres2: Real, me: Real, other: Real) -> bool {
        self.reach_test().passes(centres2, me, other)
    }

    /// [`SocialForce::in_reach`] with its constants computed once, for
    /// testing many pairs.
    #[inline]
    pub(crate) fn reach_test(&self) -> ReachTest {
        let m = self.metres_per_cell;
        ReachTest { cutoff: self.person_cutoff, coincide2: (DIRECTION_EPS / m) * (DIRECTION_EPS / m) }
    }

    /// The rest of [`SocialForce::person_repulsion`] for a pair in reach:
    /// `away` from the other's centre to mine (cells, `centres2` its squared
    /// length), `relative` the other's velocity minus mine (cells/s),
    /// `radii` the two radii summed (cells); `None` where the push is cut
    /// (below e⁻⁸ of its strength), which is the same both ways.
    #[inline]
    pub(crate) fn interaction(&self, away: Vector, centres2: Real, relative: Vector, radii: Real) -> Option<Vector> {
        let one = Encounters {
            away_x: [away.x],
            away_y: [away.y],
            centres2: [centres2],
            relative_x: [relative.x],
            relative_y: [relative.y],
            radii: [radii],
        };
        let [push] = self.interactions(&one);
        push
    }

    /// The constants of [`SocialForce::interactions`], computed once per
    /// batch the same way on every path.
    #[inline]
    pub(crate) fn coefficients(&self) -> Coefficients {
        let m = self.metres_per_cell;
        Coefficients {
            m,
            lambda_m: self.lambda * m,
            gamma_m: self.gamma_m,
            nn: self.n * self.n,
            widths: self.n_prime * self.n_prime - self.n * self.n,
            strength: self.interaction_mps2 / m,
        }
    }

    /// [`SocialForce::interaction`] of `L` pairs at once, lane by lane with
    /// the same operations (so the same bits). Without branches (the cut
    /// and the signs are selects), the lanes' long chains of arithmetic
    /// (two square roots, four divisions, an arctangent, two exponentials)
    /// overlap, and the compiler packs pairs of lanes into vector registers.
    #[inline]
    pub(crate) fn interactions<const L: usize>(&self, e: &Encounters<L>) -> [Option<Vector>; L] {
        interactions_portable(&self.coefficients(), e)
    }

    /// [`SocialForce::interactions`] of every pair of `batches`, appended to
    /// `out` lane by lane, on `path`: its kernel if the CPU runs it, else
    /// the portable lanes; the same bits on every path.
    pub(crate) fn interactions_all(&self, path: PairPath, batches: &[Encounters<8>], out: &mut Vec<Push>) {
        let k = self.coefficients();
        #[cfg(target_arch = "x86_64")]
        match path {
            PairPath::Avx512 if avx512_available() => {
                // SAFETY: the CPU has AVX-512 F and DQ (detected).
                unsafe { avx512::interactions(&k, batches, out) };
                return;
            }
            PairPath::Avx2 if avx2_available() => {
                // SAFETY: the CPU has AVX2 (detected).
                unsafe { avx2::interactions(&k, batches, out) };
                return;
            }
            _ => {}
        }
        let _ = path;
        for batch in batches {
            out.extend(
                interactions_portable(&k, batch)
                    .map(|f| Push { force: f.unwrap_or_else(Vector::zeros), kept: f.is_some() }),
            );
        }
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

/// The instruction set the pair batches run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PairPath {
    /// 512-bit AVX-512 F and DQ, one register per batch (x86-64, detected at run time).
    Avx512,
    /// 256-bit AVX2, two registers per batch (x86-64, detected at run time).
    Avx2,
    /// Portable code for the build's baseline target (SSE2 on x86-64).
    Portable,
}

impl PairPath {
    /// The paths this CPU can run, fastest first (tests of "every path"
    /// iterate over these).
    pub(crate) fn supported() -> Vec<PairPath> {
        let mut paths = Vec::new();
        if avx512_available() {
            paths.push(PairPath::Avx512);
        }
        if avx2_available() {
            paths.push(PairPath::Avx2);
        }
        paths.push(PairPath::Portable);
        paths
    }
}

/// Whether this CPU runs AVX-512 F and DQ (the standard library caches the detection).
fn avx512_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512dq") {
        return true;
    }
    false
}

/// Whether this CPU runs AVX2.
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        return true;
    }
    false
}

/// The path of [`SocialForce::interactions_all`] in this process's steps:
/// the fastest the CPU runs, or portable when `INDOORSIM_FORCE_PORTABLE` is
/// `1` (as for the sensor, [`crate::sensor::jump_simd::jump_path`]).
/// Decided on the first call.
pub(crate) fn pair_path() -> PairPath {
    static PATH: LazyLock<PairPath> =
        LazyLock::new(|| if portable_forced() { PairPath::Portable } else { PairPath::supported()[0] });
    *PATH
}

/// Per-batch constants of the pair interaction (cells, seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficients {
    /// Metres per cell.
    m: Real,
    /// `λ` times metres per cell (relative velocities are in cells/s).
    lambda_m: Real,
    /// `γ`, m.
    gamma_m: Real,
    /// `n²`.
    nn: Real,
    /// `n′² − n²`.
    widths: Real,
    /// `A` in cells/s².
    strength: Real,
}

/// The portable lanes of [`SocialForce::interactions`].
#[inline]
fn interactions_portable<const L: usize>(k: &Coefficients, e: &Encounters<L>) -> [Option<Vector>; L] {
    let m = k.m;
    let centres = lanes::<L>(|l| e.centres2[l].sqrt());
    let (ux, uy) = (lanes::<L>(|l| e.away_x[l] / centres[l]), lanes::<L>(|l| e.away_y[l] / centres[l]));
    let d = lanes::<L>(|l| ((centres[l] - e.radii[l]) * m).max(0.0));
    let (wx, wy) =
        (lanes::<L>(|l| e.relative_x[l] * k.lambda_m + ux[l]), lanes::<L>(|l| e.relative_y[l] * k.lambda_m + uy[l]));
    let w_len = lanes::<L>(|l| (wx[l] * wx[l] + wy[l] * wy[l]).sqrt());
    let b = lanes::<L>(|l| k.gamma_m * w_len[l]);
    let (hx, hy) = (lanes::<L>(|l| wx[l] / w_len[l]), lanes::<L>(|l| wy[l] / w_len[l]));
    let theta = lanes::<L>(|l| fast_atan2(ux[l] * hy[l] - uy[l] * hx[l], ux[l] * hx[l] + uy[l] * hy[l]));
    // e^(−d/B − (nBθ)²) and e^(−d/B − (n′Bθ)²) from two exponentials.
    let q = lanes::<L>(|l| (b[l] * theta[l]).powi(2));
    let turning = lanes::<L>(|l| fast_exp(-d[l] / b[l] - k.nn * q[l]));
    let slowing = lanes::<L>(|l| turning[l] * fast_exp(-k.widths * q[l]));
    let side = lanes::<L>(|l| select(theta[l] > 0.0, 1.0, select(theta[l] < 0.0, -1.0, 0.0)) * turning[l]);
    // ŵ·slowing − ŵ⊥·side, ŵ⊥ = (−ŵy, ŵx) the left normal.
    let fx = lanes::<L>(|l| (hx[l] * slowing[l] - -hy[l] * side[l]) * k.strength);
    let fy = lanes::<L>(|l| (hy[l] * slowing[l] - hx[l] * side[l]) * k.strength);
    std::array::from_fn(|l| (!(b[l] <= 0.0 || d[l] > CUTOFF_RANGES * b[l])).then(|| Vector::new(fx[l], fy[l])))
}

/// The coefficients of the degree-9 Taylor polynomial of `eʳ`, highest first.
const EXP_TAYLOR: [Real; 10] =
    [1.0 / 362_880.0, 1.0 / 40_320.0, 1.0 / 5040.0, 1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0];

/// `eˣ` within a relative 1e-9 for `x ≤ 0` (0 below −700): `2ᵏ · p(r)` with
/// `r = x − k ln 2`, `|r| ≤ ln 2 / 2`, and `p` the degree-9 Taylor polynomial;
/// plain arithmetic, so the same bits on every platform.
///
/// ```
/// use indoorsim_core::people::social_force::fast_exp;
/// assert!((fast_exp(-1.0) / (-1.0_f64).exp() - 1.0).abs() < 1e-9);
/// assert_eq!(fast_exp(-800.0), 0.0);
/// ```
#[inline]
pub fn fast_exp(x: Real) -> Real {
    let underflow = x < -700.0;
    let x = select(underflow, -700.0, x);
    let k = round_half_away(x * std::f64::consts::LOG2_E);
    let r = x - k as Real * std::f64::consts::LN_2;
    let mut p = EXP_TAYLOR[0];
    for &c in &EXP_TAYLOR[1..] {
        p = p * r + c;
    }
    select(underflow, 0.0, p * Real::from_bits(((k + 1023) as u64) << 52))
}

/// `if condition { yes } else { no }` for two values already computed: a
/// select rather than a branch, so data-dependent conditions (the signs of
/// an angle, the cut of a pair) cost no misprediction.
#[inline(always)]
pub(crate) fn select(condition: bool, yes: Real, no: Real) -> Real {
    // A mask of all ones or all zeros picks the bits of one side.
    let mask = u64::from(condition).wrapping_neg();
    Real::from_bits((yes.to_bits() & mask) | (no.to_bits() & !mask))
}

/// `y.round()` (half away from zero) as an integer, for `|y| < 2⁶³`, in
/// integer arithmetic: the same value as `f64::round`, which on the baseline
/// x86-64 target is a call into libm (no `roundsd` before SSE4.1).
#[inline]
fn round_half_away(y: Real) -> i64 {
    let magnitude = y.abs();
    let whole = magnitude as i64;
    // Exact: `magnitude − whole` is the fractional part (Sterbenz for `whole ≥ 1`).
    let rounded = whole + i64::from(magnitude - whole as Real >= 0.5);
    if y < 0.0 { -rounded } else { rounded }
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
#[inline]
pub fn fast_atan2(y: Real, x: Real) -> Real {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let a = ax.min(ay) / ax.max(ay);
    let s = a * a;
    let mut r = ((((-0.0117212 * s + 0.05265332) * s - 0.11643287) * s + 0.19354346) * s - 0.33262347) * s + 0.99997726;
    r *= a;
    r = select(ay > ax, FRAC_PI_2 - r, r);
    r = select(x < 0.0, PI - r, r);
    r = select(y < 0.0, -r, r);
    select(ax == 0.0 && ay == 0.0, 0.0, r)
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// The interaction as first written (branches, `f64::round`), the
    /// reference the branch-free lanes must match bit for bit.
    fn reference_repulsion(model: &SocialForce, me: &Body, other: &Body) -> Vector {
        fn exp(x: Real) -> Real {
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
        fn atan2(y: Real, x: Real) -> Real {
            use std::f64::consts::{FRAC_PI_2, PI};
            let (ax, ay) = (x.abs(), y.abs());
            if ax == 0.0 && ay == 0.0 {
                return 0.0;
            }
            let a = ax.min(ay) / ax.max(ay);
            let s = a * a;
            let mut r =
                ((((-0.0117212 * s + 0.05265332) * s - 0.11643287) * s + 0.19354346) * s - 0.33262347) * s + 0.99997726;
            r *= a;
            if ay > ax {
                r = FRAC_PI_2 - r;
            }
            if x < 0.0 {
                r = PI - r;
            }
            if y < 0.0 { -r } else { r }
        }
        let m = model.metres_per_cell;
        let away = me.position - other.position;
        let centres2 = away.norm_squared();
        let reach = model.person_cutoff + me.radius + other.radius;
        if centres2 > reach * reach || centres2 < (DIRECTION_EPS / m) * (DIRECTION_EPS / m) {
            return Vector::zeros();
        }
        let centres = centres2.sqrt();
        let u = away / centres;
        let d = ((centres - (me.radius + other.radius)) * m).max(0.0);
        let w = (other.velocity - me.velocity) * (model.lambda * m) + u;
        let w_len = w.norm();
        let b = model.gamma_m * w_len;
        if b <= 0.0 || d > CUTOFF_RANGES * b {
            return Vector::zeros();
        }
        let w_hat = w / w_len;
        let theta = atan2(u.x * w_hat.y - u.y * w_hat.x, u.dot(&w_hat));
        let q = (b * theta).powi(2);
        let turning = exp(-d / b - model.n * model.n * q);
        let slowing = turning * exp(-(model.n_prime * model.n_prime - model.n * model.n) * q);
        let left = Vector::new(-w_hat.y, w_hat.x);
        let sign = if theta > 0.0 {
            1.0
        } else if theta < 0.0 {
            -1.0
        } else {
            0.0
        };
        (w_hat * slowing - left * (sign * turning)) * (model.interaction_mps2 / m)
    }

    /// A body on a coarse lattice (so coordinates and velocities often
    /// coincide exactly, the cases where signs of zero matter).
    fn lattice_body() -> impl Strategy<Value = Body> {
        (-40i32..40, -40i32..40, -8i32..8, -8i32..8, 1i32..4).prop_map(|(x, y, vx, vy, r)| Body {
            position: Point::new(x as Real * 1.5, y as Real * 1.5),
            velocity: Vector::new(vx as Real * 2.5, vy as Real * 2.5),
            radius: r as Real * 1.25,
        })
    }

    fn bits(v: Vector) -> (u64, u64) {
        (v.x.to_bits(), v.y.to_bits())
    }

    /// The batch of `L` encounters with these offsets (`me − other`),
    /// relative velocities (`other − me`) and pairs (for the radii).
    fn batch_of<const L: usize>(away: &[Vector], relative: &[Vector], pairs: &[(Body, Body)]) -> Encounters<L> {
        Encounters::<L> {
            away_x: std::array::from_fn(|l| away[l].x),
            away_y: std::array::from_fn(|l| away[l].y),
            centres2: std::array::from_fn(|l| away[l].norm_squared()),
            relative_x: std::array::from_fn(|l| relative[l].x),
            relative_y: std::array::from_fn(|l| relative[l].y),
            radii: std::array::from_fn(|l| pairs[l].0.radius + pairs[l].1.radius),
        }
    }

    proptest! {
        #[test]
        fn person_repulsion_matches_the_reference_bit_for_bit(
            me in lattice_body(),
            other in lattice_body(),
            jitter in proptest::collection::vec(-1.0..1.0f64, 4),
            metres in 0.03..0.2f64,
        ) {
            let model = SocialForce::new(metres);
            let moved = Body {
                position: other.position + Vector::new(jitter[0], jitter[1]),
                velocity: other.velocity + Vector::new(jitter[2], jitter[3]),
                ..other
            };
            for other in [other, moved] {
                prop_assert_eq!(bits(model.person_repulsion(&me, &other)), bits(reference_repulsion(&model, &me, &other)));
            }
        }

        #[test]
        fn four_lanes_match_one_lane_bit_for_bit(
            pairs in proptest::collection::vec((lattice_body(), lattice_body()), 4),
            metres in 0.03..0.2f64,
        ) {
            let model = SocialForce::new(metres);
            let away: Vec<Vector> = pairs.iter().map(|(me, other)| me.position - other.position).collect();
            let relative: Vec<Vector> = pairs.iter().map(|(me, other)| other.velocity - me.velocity).collect();
            let batch = batch_of::<4>(&away, &relative, &pairs);
            let four = model.interactions(&batch);
            for l in 0..4 {
                let one = model.interaction(away[l], batch.centres2[l], relative[l], batch.radii[l]);
                prop_assert_eq!(four[l].map(bits), one.map(bits));
            }
        }

        #[test]
        fn eight_lanes_match_one_lane_bit_for_bit_on_every_path(
            pairs in proptest::collection::vec((lattice_body(), lattice_body()), 8),
            jitter in proptest::collection::vec(-3.0..3.0f64, 8),
            metres in 0.03..0.2f64,
        ) {
            let model = SocialForce::new(metres);
            // Lattice pairs (exact zeros and ties), half of them moved off the lattice.
            let away: Vec<Vector> = pairs
                .iter()
                .enumerate()
                .map(|(l, (me, other))| me.position - other.position + Vector::new(jitter[l], 0.0) * (l % 2) as Real)
                .collect();
            let relative: Vec<Vector> = pairs
                .iter()
                .enumerate()
                .map(|(l, (me, other))| other.velocity - me.velocity + Vector::new(0.0, jitter[l]) * (l % 2) as Real)
                .collect();
            let batch = batch_of::<8>(&away, &relative, &pairs);
            for path in PairPath::supported() {
                let mut eight = Vec::new();
                model.interactions_all(path, &[batch, batch], &mut eight);
                prop_assert_eq!(eight.len(), 16);
                for (l, push) in eight.iter().enumerate() {
                    let one = model.interaction(away[l % 8], batch.centres2[l % 8], relative[l % 8], batch.radii[l % 8]);
                    prop_assert_eq!(push.kept, one.is_some(), "{:?} lane {}", path, l);
                    prop_assert_eq!(bits(push.force), bits(one.unwrap_or_else(Vector::zeros)), "{:?} lane {}", path, l);
                }
            }
        }

        #[test]
        fn round_half_away_matches_f64_round(whole in -2000i64..2000, frac in 0.0..1.0f64) {
            for y in [whole as Real + frac, whole as Real + 0.5, whole as Real - 0.5, 0.5 - Real::EPSILON / 4.0] {
                prop_assert_eq!(round_half_away(y) as Real, y.round(), "{}", y);
            }
        }
    }

    #[test]
    fn the_pair_path_follows_the_cpu_and_the_environment() {
        let path = pair_path();
        eprintln!("pair interactions run on {path:?} (this CPU: {:?})", PairPath::supported());
        let fastest = PairPath::supported()[0];
        assert_eq!(path, if portable_forced() { PairPath::Portable } else { fastest });
    }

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
