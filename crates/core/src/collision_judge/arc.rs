//! The exact judge for one turn-while-travel step (SPEC §13): the robot's
//! disc swept along a circular arc ([`MotionSegment::Arc`]).
//!
//! - *Static* (closed squares and the outside, the rules of
//!   [`super::first_static_contact`]): the set of centres whose disc touches
//!   a blocked square is that square grown by `r`, a convex rounded box
//!   bounded by four straight sides and four corner quarter-circles. The
//!   centre's path is a circle, so the first contact is the earliest of the
//!   circle's intersections with those sides (circle ∩ line) and corner
//!   circles (circle ∩ circle) — closed-form, no sampling. The arc is cut
//!   into pieces of at most a quarter turn, each written in the rational
//!   parametrisation of its circle through its start point
//!   (`σ = tan(φ/2)/κ`, `κ = ω/v`), so each intersection is one quadratic
//!   in `σ` whose coefficients stay exact as `ω → 0` (a circle centre far
//!   away never enters the arithmetic; a straight step is the case
//!   `κ = 0`). Only cells near each piece are tested.
//! - *Movers and people*: the gap `g(t)` between the robot's disc and a
//!   mover moving linearly (one leg at a time) is a convex function of the
//!   relative position, so along the arc `g'' ≥ −|v·ω|` (the robot's
//!   centripetal acceleration). From any time `t` the gap cannot close
//!   before the root of `g + g'·h − |vω|·h²/2`, so the judge advances by that
//!   `h` (conservative advancement with a second-order bound: it never steps
//!   over a contact, and converges quadratically onto one). Contact is
//!   declared once the gap is below [`CONTACT_GAP`] cells.

use super::CollisionWith;
use crate::grid::Occupancy;
use crate::kinematics::MotionSegment;
use crate::kinematics::arc::pose_after;
use crate::math::{Point, Pose, Real, Vector};
use crate::obstacles::{MoverShape, MovingObstacle};

/// The gap (cells) under which the mover judge declares contact.
pub const CONTACT_GAP: Real = 1e-10;

/// Most advancement steps per mover leg; a search that has not settled by
/// then reports contact where it is (never happens on ordinary inputs: it
/// converges quadratically).
const MAX_ADVANCES: usize = 10_000;

/// The static half of the judge for an arc: the first time offset `τ ∈ [0,
/// duration_s]` (seconds after the start) at which a disc of `radius`
/// centred on the arc from `start` at body speeds `(speed, omega)` touches a
/// blocked cell of `grid` (closed squares) or the outside, or `None`.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Pose, collision_judge::arc::first_static_contact_arc};
/// use std::f64::consts::FRAC_PI_2;
/// let mut grid = OccupancyGrid::new_free(10, 10);
/// grid.cells_mut()[5 * 10 + 6] = 1; // the square [6, 7] × [5, 6]
/// // From (4, 3) facing +x, a quarter circle of radius 1 about (4, 4) to (5, 4): its end
/// // is √2 from the square's corner (6, 5), nearer than any earlier point.
/// let start = Pose::new(4.0, 3.0, 0.0);
/// assert_eq!(first_static_contact_arc(&grid, start, FRAC_PI_2, FRAC_PI_2, 1.0, 1.4), None);
/// let tau = first_static_contact_arc(&grid, start, FRAC_PI_2, FRAC_PI_2, 1.0, 1.5).unwrap();
/// assert!(tau > 0.0 && tau < 1.0);
/// ```
pub fn first_static_contact_arc<O: Occupancy + ?Sized>(
    grid: &O,
    start: Pose,
    speed: Real,
    omega: Real,
    duration_s: Real,
    radius: Real,
) -> Option<Real> {
    let (w, h) = (grid.width() as Real, grid.height() as Real);
    let sweep = (omega * duration_s).abs();
    let pieces = (sweep / std::f64::consts::FRAC_PI_2).ceil().max(1.0);
    let piece_s = duration_s / pieces;
    let mut from = start;
    for k in 0..pieces as usize {
        let offset_s = k as Real * piece_s;
        let length_s = if k + 1 == pieces as usize { duration_s - offset_s } else { piece_s };
        let piece = ArcPiece::new(from, speed, omega, length_s);
        if let Some(tau) = piece.first_contact(grid, w, h, radius) {
            return Some(offset_s + tau);
        }
        from = pose_after(from, speed, omega, length_s);
    }
    None
}

/// `value` (already rounded) clamped to a valid index `0..len` (`len > 0`).
fn clamp_index(value: Real, len: usize) -> usize {
    value.clamp(0.0, (len - 1) as Real) as usize
}

/// Distance from `p` to the closed unit square with lower corner `(x0, y0)`.
fn square_distance(p: Point, x0: Real, y0: Real) -> Real {
    let dx = (x0 - p.x).max(p.x - (x0 + 1.0)).max(0.0);
    let dy = (y0 - p.y).max(p.y - (y0 + 1.0)).max(0.0);
    dx.hypot(dy)
}

/// `tan(x) / x`, with its series near 0.
fn tanc(x: Real) -> Real {
    if x.abs() < 1e-4 { 1.0 + x * x / 3.0 } else { x.tan() / x }
}

/// `atan(x) / x`, with its series near 0.
fn atanc(x: Real) -> Real {
    if x.abs() < 1e-4 { 1.0 - x * x / 3.0 } else { x.atan() / x }
}

/// One piece of an arc, turning at most a quarter circle, in the rational
/// parametrisation of the circle through its start: with `κ = ω/v` the
/// signed curvature, `h` the heading and `n` its normal toward `+y` of the
/// heading, the centre is at
/// `p(σ) = p₀ + (2σ·h + 2σ²κ·n) / (1 + σ²κ²)`, `σ = tan(φ/2)/κ` for the
/// turned angle `φ` (σ is half the arc length when κ → 0). Meeting a line
/// or a circle is then a quadratic in `σ` whose coefficients stay well
/// conditioned for every curvature, straight steps included.
struct ArcPiece {
    start: Point,
    heading: Vector,
    normal: Vector,
    speed: Real,
    kappa: Real,
    /// `σ` at the piece's end.
    sigma_end: Real,
    duration_s: Real,
}

impl ArcPiece {
    fn new(start: Pose, speed: Real, omega: Real, duration_s: Real) -> Self {
        let kappa = if speed > 0.0 { omega / speed } else { 0.0 };
        let half = 0.5 * omega * duration_s;
        let heading = Vector::new(start.theta.cos(), start.theta.sin());
        Self {
            start: start.position(),
            heading,
            normal: Vector::new(-heading.y, heading.x),
            speed,
            kappa,
            sigma_end: 0.5 * speed * duration_s * tanc(half),
            duration_s,
        }
    }

    fn point(&self, sigma: Real) -> Point {
        let k = self.kappa;
        self.start
            + (self.heading * (2.0 * sigma) + self.normal * (2.0 * sigma * sigma * k)) / (1.0 + sigma * sigma * k * k)
    }

    /// Time offset at `σ`: the arc length `2σ·atanc(σκ)` over the speed.
    fn time(&self, sigma: Real) -> Real {
        if self.speed > 0.0 {
            (2.0 * sigma * atanc(sigma * self.kappa) / self.speed).clamp(0.0, self.duration_s)
        } else {
            0.0
        }
    }

    /// The smallest root `σ ∈ [0, σ_end]` of `a σ² + b σ + c` accepted by `keep`.
    fn first_root(&self, a: Real, b: Real, c: Real, keep: impl Fn(Real) -> bool) -> Option<Real> {
        let roots: [Option<Real>; 2] = if a == 0.0 {
            [(b != 0.0).then(|| -c / b), None]
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc < 0.0 {
                return None;
            }
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q == 0.0 { [Some(0.0), None] } else { [Some(q / a), Some(c / q)] }
        };
        let limit = self.sigma_end * (1.0 + 1e-12) + 1e-15;
        roots
            .into_iter()
            .flatten()
            .filter(|&s| (-1e-15..=limit).contains(&s) && keep(s))
            .map(|s| s.max(0.0))
            .reduce(Real::min)
    }

    /// First `σ` on the line `coordinate[axis] = k` with the other coordinate in `[lo, hi]`.
    fn on_line(&self, axis: usize, k: Real, lo: Real, hi: Real) -> Option<Real> {
        let d = k - self.start[axis];
        let kappa = self.kappa;
        let a = 2.0 * kappa * self.normal[axis] - d * kappa * kappa;
        let other = 1 - axis;
        self.first_root(a, 2.0 * self.heading[axis], -d, |s| (lo..=hi).contains(&self.point(s)[other]))
    }

    /// First `σ` within `r` of the point `corner`.
    fn on_circle(&self, corner: Point, r: Real) -> Option<Real> {
        let e = corner - self.start;
        let (along, across) = (e.dot(&self.heading), e.dot(&self.normal));
        let f = e.norm_squared() - r * r;
        let k = self.kappa;
        self.first_root(4.0 - 4.0 * k * across + f * k * k, -4.0 * along, f, |_| true)
    }

    /// First time offset at which the disc touches the outside or a blocked square.
    fn first_contact<O: Occupancy + ?Sized>(&self, grid: &O, w: Real, h: Real, radius: Real) -> Option<Real> {
        let a = self.start;
        if a.x <= radius || a.x >= w - radius || a.y <= radius || a.y >= h - radius {
            return Some(0.0);
        }
        let mut best: Option<Real> = None;
        let mut keep = |sigma: Option<Real>| {
            if let Some(s) = sigma
                && best.is_none_or(|b| s < b)
            {
                best = Some(s);
            }
        };
        let all = (Real::NEG_INFINITY, Real::INFINITY);
        for (axis, k) in [(0, radius), (0, w - radius), (1, radius), (1, h - radius)] {
            keep(self.on_line(axis, k, all.0, all.1));
        }
        // A contact exactly at the end can be lost to rounding in the roots;
        // the end point's own test is exact comparisons.
        let end = self.point(self.sigma_end);
        if end.x <= radius || end.x >= w - radius || end.y <= radius || end.y >= h - radius {
            keep(Some(self.sigma_end));
        }
        if grid.width() > 0 && grid.height() > 0 {
            // The piece lies in the triangle of its ends and its tangents' meeting point.
            let apex = a + self.heading * self.sigma_end;
            let (lo, hi) = (a.inf(&end).inf(&apex), a.sup(&end).sup(&apex));
            let slack = 1e-9;
            let col_lo = clamp_index((lo.x - radius - 1.0 - slack).ceil(), grid.width());
            let col_hi = clamp_index((hi.x + radius + slack).floor(), grid.width());
            let row_lo = clamp_index((lo.y - radius - 1.0 - slack).ceil(), grid.height());
            let row_hi = clamp_index((hi.y + radius + slack).floor(), grid.height());
            for row in row_lo..=row_hi {
                for col in col_lo..=col_hi {
                    if !grid.is_blocked(col, row) {
                        continue;
                    }
                    let (x0, y0) = (col as Real, row as Real);
                    if square_distance(a, x0, y0) <= radius {
                        return Some(0.0);
                    }
                    if square_distance(end, x0, y0) <= radius {
                        keep(Some(self.sigma_end));
                    }
                    keep(self.on_line(0, x0 - radius, y0, y0 + 1.0));
                    keep(self.on_line(0, x0 + 1.0 + radius, y0, y0 + 1.0));
                    keep(self.on_line(1, y0 - radius, x0, x0 + 1.0));
                    keep(self.on_line(1, y0 + 1.0 + radius, x0, x0 + 1.0));
                    if radius > 0.0 {
                        for (cx, cy) in [(x0, y0), (x0 + 1.0, y0), (x0, y0 + 1.0), (x0 + 1.0, y0 + 1.0)] {
                            keep(self.on_circle(Point::new(cx, cy), radius));
                        }
                    }
                }
            }
        }
        best.map(|s| self.time(s))
    }
}

/// The first contact time (absolute, seconds) of the disc of `radius` swept
/// along `segment` (any segment; meant for [`MotionSegment::Arc`]) with
/// `mover`, leg by leg, or `None`.
pub fn first_mover_contact_on(mover: &MovingObstacle, radius: Real, segment: &MotionSegment) -> Option<Real> {
    let (t0, t1) = (segment.start_s(), segment.end_s());
    if !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let accel = centripetal(segment);
    let shape = mover.shape();
    let mut t = t0;
    loop {
        let end = mover.next_change_after(t).map_or(t1, |c| c.min(t1)).max(t);
        let mid = 0.5 * (t + end);
        let state = mover.state_at(mid);
        let (centre_mid, velocity) = (state.center, state.velocity);
        let gap = |at: Real| {
            let q = segment.pose_at(at).position() - (centre_mid + velocity * (at - mid));
            let dq = segment.velocity_at(at) - velocity;
            shape_gap(shape, radius, q, dq)
        };
        if let Some(hit) = advance(gap, accel, t, end) {
            return Some(hit);
        }
        if end >= t1 {
            return None;
        }
        t = end;
    }
}

/// The first contact (absolute time, mover id) of a disc of `radius` swept
/// along `segment` with any of `bodies`, each a disc `(id, centre at
/// time_s, velocity, radius)` moving linearly on `[from, to]` — the people
/// of one social-force step.
pub fn first_body_contact(
    segment: &MotionSegment,
    radius: Real,
    bodies: impl Iterator<Item = (usize, Point, Vector, Real)>,
    time_s: Real,
    from: Real,
    to: Real,
) -> Option<(Real, usize)> {
    let accel = centripetal(segment);
    let mut best: Option<(Real, usize)> = None;
    for (id, centre, velocity, body_radius) in bodies {
        let gap = |at: Real| {
            let q = segment.pose_at(at).position() - (centre + velocity * (at - time_s));
            let dq = segment.velocity_at(at) - velocity;
            shape_gap(MoverShape::Disc { radius: body_radius }, radius, q, dq)
        };
        let horizon = best.map_or(to, |(t, _)| t);
        if let Some(t) = advance(gap, accel, from, horizon)
            && best.is_none_or(|(b, _)| t < b)
        {
            best = Some((t, id));
        }
    }
    best
}

/// Bound on the robot centre's acceleration along `segment`, cells/s².
fn centripetal(segment: &MotionSegment) -> Real {
    let (v, w) = segment.body_speeds();
    match segment {
        MotionSegment::Arc { .. } => (v * w).abs(),
        _ => 0.0,
    }
}

/// The gap between the robot disc (radius `radius`) and `shape` at
/// relative position `q` (robot minus shape centre), and its rate of change
/// at relative velocity `dq` (a subgradient where the gap is not smooth).
fn shape_gap(shape: MoverShape, radius: Real, q: Vector, dq: Vector) -> (Real, Real) {
    match shape {
        MoverShape::Disc { radius: mover_radius } => {
            let d = q.norm();
            let slope = if d > 0.0 { q.dot(&dq) / d } else { -dq.norm() };
            (d - radius - mover_radius, slope)
        }
        MoverShape::Box { half_width, half_height } => {
            let outside = Vector::new((q.x.abs() - half_width).max(0.0), (q.y.abs() - half_height).max(0.0));
            let d = outside.norm();
            if d == 0.0 {
                return (-radius, 0.0);
            }
            let direction = Vector::new(outside.x * q.x.signum(), outside.y * q.y.signum()) / d;
            (d - radius, direction.dot(&dq))
        }
    }
}

/// Conservative advancement on `[from, to]`: the first time the gap of
/// `gap(t) = (g, g')` drops to [`CONTACT_GAP`], given `g'' ≥ −accel`.
fn advance(gap: impl Fn(Real) -> (Real, Real), accel: Real, from: Real, to: Real) -> Option<Real> {
    let mut t = from;
    for _ in 0..MAX_ADVANCES {
        let (g, slope) = gap(t);
        if g <= CONTACT_GAP {
            return Some(t);
        }
        // Root of g + slope·h − accel·h²/2 = 0, cancellation-free.
        let denominator = -slope + (slope * slope + 2.0 * accel * g).sqrt();
        if denominator.is_nan() || denominator <= 0.0 {
            return None;
        }
        let h = 2.0 * g / denominator;
        if t >= to || t + h > to {
            // No contact before `to`; the end itself is checked exactly.
            return (t < to && gap(to).0 <= CONTACT_GAP).then_some(to);
        }
        t += h;
    }
    Some(t)
}

/// Every obstacle of the judge's world met along an arc: static first on a tie.
pub(crate) fn first_arc_collision(
    world: &crate::world::World,
    segment: &MotionSegment,
    radius: Real,
) -> Option<(Real, CollisionWith)> {
    let MotionSegment::Arc { start, speed, omega, start_s, duration_s } = *segment else {
        return None;
    };
    let mut best = first_static_contact_arc(world.grid(), start, speed, omega, duration_s, radius)
        .map(|tau| (start_s + tau, CollisionWith::Static));
    for mover in world.movers() {
        if let Some(t) = first_mover_contact_on(mover, radius, segment)
            && best.is_none_or(|(bt, _)| t < bt)
        {
            best = Some((t, CollisionWith::Mover { id: mover.id() }));
        }
    }
    best
}

#[cfg(test)]
mod tests;
