//! The exact collision judge (SPEC §12): does the robot's disc footprint,
//! swept along a timed motion segment, touch a ground-truth blocked cell or a
//! moving obstacle at the same time?
//!
//! Rules, shared with every checker and the sensor:
//! - a cell is the **closed** square `[c, c+1] × [r, r+1]`; touching counts;
//! - cells outside the map count as blocked, so the blocked outside is the
//!   closed set `x ≤ 0 ∪ x ≥ W ∪ y ≤ 0 ∪ y ≥ H` (a robot touching the map's
//!   border collides);
//! - the footprint is a disc of radius `r ≥ 0` (`r = 0`: a point).
//!
//! Method, all exact up to floating-point rounding (no sampling):
//! - *static, straight travel*: the capsule swept by the disc touches a
//!   square iff the centre's segment enters the square grown by `r` (a
//!   rounded box: two rectangles and four corner discs). Only the cells near
//!   the segment are tested: for each row, a bounding box of the part of the
//!   capsule in that row. The outside is four half-planes, solved linearly;
//! - *static, turning in place*: the robot stands still, so only its position
//!   at the start matters;
//! - *movers*: each mover's motion is piecewise linear in time
//!   ([`MovingObstacle::next_change_after`]); on each piece the robot's centre
//!   relative to the mover moves linearly, so contact is a ray entering a
//!   disc of radius `r + R` (a quadratic in `t`) or, for a box mover, the box
//!   grown by `r` (treated exactly, as a rounded box). While turning in place
//!   the robot stands still but the movers move: any overlap is a collision.
//!
//! - *arcs* (one turn-while-travel step, [`MotionSegment::Arc`]): see
//!   [`arc`] — closed-form against the squares, conservative advancement
//!   against movers.
//!
//! The judge reports the first contact time; a contact at the very start of a
//! segment is reported at its start time.

pub mod arc;

use crate::error::CoreError;
use crate::grid::Occupancy;
use crate::kinematics::MotionSegment;
use crate::math::{Point, Real, Vector};
use crate::obstacles::{MoverShape, MovingObstacle};
use crate::world::World;

/// Slack (cells) by which candidate cell ranges are widened so rounding can
/// never drop a cell that the exact test would find; the exact test decides.
const RANGE_SLACK: Real = 1e-9;

/// What the robot ran into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CollisionWith {
    /// A blocked ground-truth cell or the outside of the map.
    Static,
    /// The moving obstacle with this id.
    Mover {
        /// [`MovingObstacle::id`] of the obstacle.
        id: usize,
    },
    /// The person with this mover id ([`crate::people`]).
    Person {
        /// The person's mover id.
        id: usize,
    },
}

/// The kind of obstacle a collision was with, as run records name it
/// (`"static"`, `"mover"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionKind {
    /// A static obstacle of the global map (or the map's outside).
    Static,
    /// A moving obstacle.
    Mover,
    /// A person.
    Person,
}

impl CollisionWith {
    /// The kind of obstacle, without its identity.
    ///
    /// ```
    /// use indoorsim_core::{CollisionKind, CollisionWith};
    /// assert_eq!(CollisionWith::Mover { id: 3 }.kind(), CollisionKind::Mover);
    /// ```
    pub fn kind(self) -> CollisionKind {
        match self {
            CollisionWith::Static => CollisionKind::Static,
            CollisionWith::Mover { .. } => CollisionKind::Mover,
            CollisionWith::Person { .. } => CollisionKind::Person,
        }
    }
}

/// The first contact along a motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Simulated time of first contact, seconds.
    pub time_s: Real,
    /// Static map or which mover.
    pub with: CollisionWith,
    /// The robot's centre at that time, cells.
    pub position: Point,
}

/// The exact judge for a robot disc of a fixed radius.
///
/// ```
/// use indoorsim_core::{CollisionJudge, CollisionWith, DiffDrive, OccupancyGrid, Point, Pose, World};
/// let world = World::from_grid(OccupancyGrid::from_ascii("
///     ........
///     ........
///     ....#...
///     ........
///     ........
///     ........
/// ").unwrap());
/// let drive = DiffDrive::new(1.0, 1.0, 1.0).unwrap();
/// let judge = CollisionJudge::new(0.0).unwrap();
/// // A point robot on the line x + y = 6.1 clips the corner (4, 2) of the blocked cell by 0.1 cell.
/// let motion = drive.turn_and_travel(Pose::new(1.5, 4.6, 0.0), Point::new(5.5, 0.6), 0.0).unwrap();
/// let hit = judge.first_collision_along(&world, &motion.segments()).unwrap();
/// assert_eq!(hit.with, CollisionWith::Static);
/// // On x + y = 5.9 it passes the corner.
/// let motion = drive.turn_and_travel(Pose::new(1.5, 4.4, 0.0), Point::new(5.5, 0.4), 0.0).unwrap();
/// assert_eq!(judge.first_collision_along(&world, &motion.segments()), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionJudge {
    radius: Real,
}

impl CollisionJudge {
    /// A judge for a disc footprint of `radius` cells (`0` = point robot).
    /// Fails (naming `robot.radius`) when the radius is negative or not finite.
    pub fn new(radius: Real) -> Result<Self, CoreError> {
        if radius.is_finite() && radius >= 0.0 {
            Ok(Self { radius })
        } else {
            Err(CoreError::InvalidParameter {
                name: "robot.radius".to_owned(),
                value: radius,
                expected: ">= 0 and finite".to_owned(),
            })
        }
    }

    /// The footprint radius, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Whether the footprint at `p` touches the static ground truth.
    pub fn position_blocked(&self, world: &World, p: Point) -> bool {
        first_static_contact(world.grid(), p, p, self.radius).is_some()
    }

    /// The first contact of the footprint swept along `segment` with the
    /// static map or a mover, or `None` if it stays clear. On a tie the
    /// static contact is reported. Non-finite segments are reported as a
    /// static contact at the segment's start (they cannot be judged).
    pub fn first_collision(&self, world: &World, segment: &MotionSegment) -> Option<Collision> {
        let (a, b) = match *segment {
            MotionSegment::Turn { position, .. } => (position, position),
            MotionSegment::Straight { start, end, .. } => (start, end),
            MotionSegment::Arc { start, .. } => (start.position(), segment.end_pose().position()),
        };
        let (t0, duration) = (segment.start_s(), segment.duration_s());
        let finite = [a.x, a.y, b.x, b.y, t0, duration].iter().all(|v| v.is_finite());
        if !finite || duration < 0.0 {
            return Some(Collision { time_s: t0, with: CollisionWith::Static, position: a });
        }
        if let MotionSegment::Arc { .. } = segment {
            return arc::first_arc_collision(world, segment, self.radius).map(|(time_s, with)| Collision {
                time_s,
                with,
                position: segment.pose_at(time_s).position(),
            });
        }
        let mut best: Option<(Real, CollisionWith)> = first_static_contact(world.grid(), a, b, self.radius)
            .map(|fraction| (t0 + fraction * duration, CollisionWith::Static));
        for mover in world.movers() {
            if let Some(t) = first_mover_contact(mover, self.radius, a, b, t0, t0 + duration)
                && best.is_none_or(|(bt, _)| t < bt)
            {
                best = Some((t, CollisionWith::Mover { id: mover.id() }));
            }
        }
        best.map(|(time_s, with)| Collision { time_s, with, position: segment.pose_at(time_s).position() })
    }

    /// The first contact along consecutive segments (e.g.
    /// [`crate::TurnAndTravel::segments`]), checked in order.
    pub fn first_collision_along(&self, world: &World, segments: &[MotionSegment]) -> Option<Collision> {
        segments.iter().find_map(|s| self.first_collision(world, s))
    }
}

/// First fraction `f ∈ [0, 1]` at which a disc of radius `radius` centred on
/// `a + f·(b − a)` touches a blocked cell of `grid` (closed squares) or the
/// outside of the map, or `None`. `a == b` checks one position. This is the
/// static half of the judge, usable on any [`Occupancy`] (e.g. the raw local
/// map for an exact-footprint check).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point, first_static_contact};
/// let grid = OccupancyGrid::from_ascii("...\n.#.\n...").unwrap();
/// // From (0.5, 1.5) rightwards, a disc of radius 0.25 first touches x = 1 from x = 0.75: fraction 0.125.
/// let f = first_static_contact(&grid, Point::new(0.5, 1.5), Point::new(2.5, 1.5), 0.25).unwrap();
/// assert!((f - 0.125).abs() < 1e-12);
/// assert_eq!(first_static_contact(&grid, Point::new(0.5, 0.5), Point::new(2.5, 0.5), 0.25), None);
/// ```
pub fn first_static_contact<O: Occupancy + ?Sized>(grid: &O, a: Point, b: Point, radius: Real) -> Option<Real> {
    let (w, h) = (grid.width() as Real, grid.height() as Real);
    let d = b - a;
    // The outside: four closed half-planes.
    let mut best = [
        linear_entry(a.x - radius, b.x - radius),
        linear_entry(w - a.x - radius, w - b.x - radius),
        linear_entry(a.y - radius, b.y - radius),
        linear_entry(h - a.y - radius, h - b.y - radius),
    ]
    .into_iter()
    .flatten()
    .reduce(Real::min);
    if best == Some(0.0) || grid.width() == 0 || grid.height() == 0 {
        return best;
    }
    let half = Vector::new(0.5, 0.5);
    let (y_min, y_max) = (a.y.min(b.y), a.y.max(b.y));
    let row_lo = clamp_index(y_min - radius - 1.0 - RANGE_SLACK, CeilOrFloor::Ceil, grid.height());
    let row_hi = clamp_index(y_max + radius + RANGE_SLACK, CeilOrFloor::Floor, grid.height());
    for row in row_lo..=row_hi {
        // Segment points whose disc can reach row `row` have y in this band.
        let (band_lo, band_hi) = (row as Real - radius - RANGE_SLACK, row as Real + 1.0 + radius + RANGE_SLACK);
        let (f_lo, f_hi) = if d.y == 0.0 {
            if a.y < band_lo || a.y > band_hi {
                continue;
            }
            (0.0, 1.0)
        } else {
            let (f1, f2) = ((band_lo - a.y) / d.y, (band_hi - a.y) / d.y);
            let (lo, hi) = (f1.min(f2).max(0.0), f1.max(f2).min(1.0));
            if lo > hi {
                continue;
            }
            (lo, hi)
        };
        let (x1, x2) = (a.x + d.x * f_lo, a.x + d.x * f_hi);
        let col_lo = clamp_index(x1.min(x2) - radius - 1.0 - RANGE_SLACK, CeilOrFloor::Ceil, grid.width());
        let col_hi = clamp_index(x1.max(x2) + radius + RANGE_SLACK, CeilOrFloor::Floor, grid.width());
        for col in col_lo..=col_hi {
            if !grid.is_blocked(col, row) {
                continue;
            }
            let center = Point::new(col as Real + 0.5, row as Real + 0.5);
            if let Some(f) = rounded_box_entry(a - center, d, 1.0, half, radius)
                && best.is_none_or(|b| f < b)
            {
                best = Some(f);
                if f == 0.0 {
                    return best;
                }
            }
        }
    }
    if best.is_none() && a != b {
        // A contact exactly at the end point can be lost to rounding in the
        // entry fractions; the stationary test at `b` is exact comparisons.
        return first_static_contact(grid, b, b, radius).map(|_| 1.0);
    }
    best
}

/// First time in `[t0, t1]` (seconds) at which a disc of radius `radius`
/// moving at constant velocity from `a` (at `t0`) to `b` (at `t1`) touches
/// `mover`, or `None`. `a == b` is a robot standing still (turning in place).
///
/// ```
/// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point, first_mover_contact};
/// // A person walking down x = 5 from y = 0 at 1 cell/s; the robot drives along y = 4.
/// let person = MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 },
///     vec![Point::new(5.0, 0.0), Point::new(5.0, 10.0)], 1.0, PathMode::PingPong).unwrap();
/// let t = first_mover_contact(&person, 0.5, Point::new(0.0, 4.0), Point::new(10.0, 4.0), 0.0, 10.0).unwrap();
/// // Robot (t, 4), person (5, t): distance² (t − 5)² + (4 − t)² first equals (0.5 + 0.5)² at t = 4.
/// assert!((t - 4.0).abs() < 1e-12);
/// ```
pub fn first_mover_contact(
    mover: &MovingObstacle,
    radius: Real,
    a: Point,
    b: Point,
    t0: Real,
    t1: Real,
) -> Option<Real> {
    if !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let duration = t1 - t0;
    let velocity = if duration > 0.0 { (b - a) / duration } else { Vector::zeros() };
    let robot = RobotMotion { a, t0, velocity };
    match mover.cycle_duration_s() {
        Some(period) if duration > PERIODIC_CYCLES * period => periodic_contact(mover, radius, &robot, t1, period),
        _ => walk_contact(mover, radius, &robot, t0, t1),
    }
}

/// A motion that spans more than this many cycles of a mover is judged
/// cycle-wise ([`periodic_contact`]), so the work per motion does not grow
/// with speeds; shorter ones leg by leg ([`walk_contact`]).
const PERIODIC_CYCLES: Real = 4.0;

/// Most evaluations of one search over cycles (the search halves or thirds
/// its interval each time, so this covers any `f64` count of cycles).
const MAX_SEARCH_STEPS: usize = 4096;

/// The robot's centre moving at constant velocity: at `a` at time `t0`.
struct RobotMotion {
    a: Point,
    t0: Real,
    velocity: Vector,
}

impl RobotMotion {
    fn at(&self, t: Real) -> Point {
        self.a + self.velocity * (t - self.t0)
    }
}

/// First contact time in `[from, to]`, stepping through the mover's legs
/// one piece of linear motion at a time.
fn walk_contact(mover: &MovingObstacle, radius: Real, robot: &RobotMotion, from: Real, to: Real) -> Option<Real> {
    let shape = mover.shape();
    let mut t = from;
    loop {
        let mut end = mover.next_change_after(t).map_or(to, |c| c.min(to));
        if end < t {
            end = t;
        }
        // The mover moves linearly on [t, end]; read its velocity mid-piece.
        let mid = 0.5 * (t + end);
        let state = mover.state_at(mid);
        let mover_at_t = state.center - state.velocity * (mid - t);
        let relative = robot.at(t) - mover_at_t;
        if let Some(dt) = entry(shape, radius, relative, robot.velocity - state.velocity, end - t) {
            return Some(t + dt);
        }
        if end >= to {
            return None;
        }
        t = end;
    }
}

/// First `τ ∈ [0, tmax]` at which the robot disc of radius `radius` at
/// relative position `p + v·τ` (robot minus mover centre) touches `shape`.
fn entry(shape: MoverShape, radius: Real, p: Vector, v: Vector, tmax: Real) -> Option<Real> {
    match shape {
        MoverShape::Disc { radius: mover_radius } => disc_entry(p, v, tmax, radius + mover_radius),
        MoverShape::Box { half_width, half_height } => {
            rounded_box_entry(p, v, tmax, Vector::new(half_width, half_height), radius)
        }
    }
}

/// Smallest gap between the robot disc and `shape` while the relative
/// position moves from `p` to `p + v·tmax`: negative or zero when they
/// touch. Convex in `p`, which [`periodic_contact`] relies on.
fn gap(shape: MoverShape, radius: Real, p: Vector, v: Vector, tmax: Real) -> Real {
    let q = p + v * tmax;
    match shape {
        MoverShape::Disc { radius: mover_radius } => segment_origin_distance(p, q) - radius - mover_radius,
        MoverShape::Box { half_width, half_height } => {
            let half = Vector::new(half_width, half_height);
            if box_entry(p, v, tmax, -half, half).is_some() {
                return -radius;
            }
            let corners = [half, Vector::new(-half.x, half.y), -half, Vector::new(half.x, -half.y)];
            let to_corners = corners.iter().map(|c| segment_origin_distance(p - c, q - c));
            let to_box = [p, q].into_iter().map(|e| (e.abs() - half).sup(&Vector::zeros()).norm());
            to_corners.chain(to_box).fold(Real::INFINITY, Real::min) - radius
        }
    }
}

/// Distance from the origin to the segment `p → q`.
fn segment_origin_distance(p: Vector, q: Vector) -> Real {
    let d = q - p;
    let length_squared = d.norm_squared();
    let s = if length_squared > 0.0 { (-p.dot(&d) / length_squared).clamp(0.0, 1.0) } else { 0.0 };
    (p + d * s).norm()
}

/// First contact time in `[robot.t0, t1]` for a motion spanning more than
/// [`PERIODIC_CYCLES`] cycles of `period` seconds.
///
/// The mover repeats its cycle exactly, so while it is on leg `j` of cycle
/// `k` the relative position (robot minus mover) is the one of cycle 0
/// shifted by `k · period · robot velocity`. Contact on that leg is the
/// relative start lying in a convex set (the contact region swept back along
/// the leg), so the cycles with contact on leg `j` form an interval of `k`
/// along the line `base + k · shift`, and the first one is found by a
/// ternary then a binary search over `k` on the convex [`gap`]: a few dozen
/// evaluations per leg, whatever the speeds. The part before the first
/// whole cycle and after the last one is walked leg by leg.
fn periodic_contact(mover: &MovingObstacle, radius: Real, robot: &RobotMotion, t1: Real, period: Real) -> Option<Real> {
    let shape = mover.shape();
    let first_cycle = mover.next_cycle_start(robot.t0).map_or(t1, |c| c.min(t1));
    if let Some(t) = walk_contact(mover, radius, robot, robot.t0, first_cycle) {
        return Some(t);
    }
    let cycles = ((t1 - first_cycle) / period).floor();
    if cycles >= 1.0 {
        let shift = robot.velocity * period;
        let mut best: Option<Real> = None;
        for (start, end, offset) in mover.cycle_legs() {
            let leg_s = (end - start).norm() / mover.speed();
            if leg_s.is_nan() || leg_s <= 0.0 {
                continue;
            }
            let relative_velocity = robot.velocity - (end - start) / leg_s;
            let leg_start = first_cycle + offset;
            let base = robot.at(leg_start) - start;
            let at_cycle = |k: Real| base + shift * k;
            let touches = |k: Real| gap(shape, radius, at_cycle(k), relative_velocity, leg_s) <= 0.0;
            let hit = first_touching_cycle(|k| gap(shape, radius, at_cycle(k), relative_velocity, leg_s), cycles)
                .filter(|&k| touches(k))
                .and_then(|k| {
                    entry(shape, radius, at_cycle(k), relative_velocity, leg_s).map(|dt| leg_start + k * period + dt)
                });
            if let Some(t) = hit
                && best.is_none_or(|b| t < b)
            {
                best = Some(t);
            }
        }
        if best.is_some() {
            return best;
        }
    }
    walk_contact(mover, radius, robot, first_cycle + cycles.max(0.0) * period, t1)
}

/// The first integer `k` in `[0, count)` with `gap(k) <= 0`, for a `gap`
/// convex in `k` (so the `k` with contact form an interval), or `None`.
fn first_touching_cycle(gap: impl Fn(Real) -> Real, count: Real) -> Option<Real> {
    let touches = |k: Real| gap(k) <= 0.0;
    // Ternary search toward the minimum until some k touches.
    let (mut lo, mut hi) = (0.0, count - 1.0);
    let mut touching = None;
    for _ in 0..MAX_SEARCH_STEPS {
        if hi - lo < 3.0 {
            touching = [lo, lo + 1.0, lo + 2.0, hi].into_iter().filter(|&k| k <= hi).find(|&k| touches(k));
            break;
        }
        let third = ((hi - lo) / 3.0).floor();
        let (m1, m2) = (lo + third, hi - third);
        let (g1, g2) = (gap(m1), gap(m2));
        if g1 <= 0.0 {
            touching = Some(m1);
            break;
        }
        if g2 <= 0.0 {
            touching = Some(m2);
            break;
        }
        if g1 < g2 {
            hi = m2 - 1.0;
        } else if g1 > g2 {
            lo = m1 + 1.0;
        } else {
            (lo, hi) = (m1, m2);
        }
    }
    let touching = touching?;
    // Binary search for the first touching k at or before it.
    if touches(0.0) {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (0.0, touching);
    for _ in 0..MAX_SEARCH_STEPS {
        let mid = ((lo + hi) / 2.0).floor();
        if mid <= lo || mid >= hi {
            break;
        }
        if touches(mid) { hi = mid } else { lo = mid }
    }
    Some(hi)
}

enum CeilOrFloor {
    Ceil,
    Floor,
}

/// `value` rounded and clamped to a valid index `0..len` (`len > 0`).
fn clamp_index(value: Real, rounding: CeilOrFloor, len: usize) -> usize {
    let rounded = match rounding {
        CeilOrFloor::Ceil => value.ceil(),
        CeilOrFloor::Floor => value.floor(),
    };
    rounded.clamp(0.0, (len - 1) as Real) as usize
}

/// First `f ∈ [0, 1]` at which the linear function with values `g0` at 0
/// and `g1` at 1 is `<= 0`, or `None`. Both end values are computed directly
/// by the caller, so a contact exactly at the end is never lost to rounding.
fn linear_entry(g0: Real, g1: Real) -> Option<Real> {
    if g0 <= 0.0 {
        Some(0.0)
    } else if g1 <= 0.0 {
        Some((g0 / (g0 - g1)).min(1.0))
    } else {
        None
    }
}

/// First `τ ∈ [0, tmax]` at which `p + v·τ` lies in the closed disc of radius
/// `rho` about the origin.
pub(crate) fn disc_entry(p: Vector, v: Vector, tmax: Real, rho: Real) -> Option<Real> {
    let c = p.norm_squared() - rho * rho;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = v.norm_squared();
    let half_b = p.dot(&v);
    if a == 0.0 || half_b >= 0.0 {
        return None;
    }
    let disc = half_b * half_b - a * c;
    if disc < 0.0 {
        return None;
    }
    // Smaller root of a τ² + 2 half_b τ + c, in the cancellation-free form.
    let tau = c / (-half_b + disc.sqrt());
    (tau <= tmax).then_some(tau)
}

/// First `τ ∈ [0, tmax]` at which `p + v·τ` lies in the closed box
/// `[lo.x, hi.x] × [lo.y, hi.y]` (slab method).
fn box_entry(p: Vector, v: Vector, tmax: Real, lo: Vector, hi: Vector) -> Option<Real> {
    let (mut enter, mut exit) = (0.0 as Real, tmax);
    for axis in 0..2 {
        if v[axis] == 0.0 {
            if p[axis] < lo[axis] || p[axis] > hi[axis] {
                return None;
            }
        } else {
            let (t1, t2) = ((lo[axis] - p[axis]) / v[axis], (hi[axis] - p[axis]) / v[axis]);
            enter = enter.max(t1.min(t2));
            exit = exit.min(t1.max(t2));
            if enter > exit {
                return None;
            }
        }
    }
    Some(enter)
}

/// First `τ ∈ [0, tmax]` at which `p + v·τ` comes within distance `r` of the
/// closed box of half extents `half` centred on the origin (the box grown by
/// `r`: two rectangles and four corner discs).
fn rounded_box_entry(p: Vector, v: Vector, tmax: Real, half: Vector, r: Real) -> Option<Real> {
    let wide = Vector::new(half.x + r, half.y);
    let tall = Vector::new(half.x, half.y + r);
    let mut best = [box_entry(p, v, tmax, -wide, wide), box_entry(p, v, tmax, -tall, tall)]
        .into_iter()
        .flatten()
        .reduce(Real::min);
    if r > 0.0 {
        for corner in [half, Vector::new(-half.x, half.y), -half, Vector::new(half.x, -half.y)] {
            if let Some(t) = disc_entry(p - corner, v, best.unwrap_or(tmax), r) {
                best = Some(best.map_or(t, |b: Real| b.min(t)));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use crate::kinematics::DiffDrive;
    use crate::math::Pose;
    use crate::obstacles::PathMode;
    use proptest::prelude::*;

    // ---------- independent brute-force reference ----------

    fn cross(o: Point, a: Point, b: Point) -> Real {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    }

    fn on_segment(p: Point, a: Point, b: Point) -> bool {
        p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    }

    fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
        let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
        if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
            return true;
        }
        (d1 == 0.0 && on_segment(a, c, d))
            || (d2 == 0.0 && on_segment(b, c, d))
            || (d3 == 0.0 && on_segment(c, a, b))
            || (d4 == 0.0 && on_segment(d, a, b))
    }

    fn point_segment_distance(p: Point, a: Point, b: Point) -> Real {
        let d = b - a;
        let len2 = d.norm_squared();
        let t = if len2 == 0.0 { 0.0 } else { ((p - a).dot(&d) / len2).clamp(0.0, 1.0) };
        (p - (a + d * t)).norm()
    }

    fn point_box_distance(p: Point, lo: Point, hi: Point) -> Real {
        let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
        let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// Distance between segment `a b` and the closed box `[lo, hi]`.
    fn segment_box_distance(a: Point, b: Point, lo: Point, hi: Point) -> Real {
        let corners = [lo, Point::new(hi.x, lo.y), hi, Point::new(lo.x, hi.y)];
        if point_box_distance(a, lo, hi) == 0.0 || point_box_distance(b, lo, hi) == 0.0 {
            return 0.0;
        }
        for i in 0..4 {
            if segments_intersect(a, b, corners[i], corners[(i + 1) % 4]) {
                return 0.0;
            }
        }
        let mut best = point_box_distance(a, lo, hi).min(point_box_distance(b, lo, hi));
        for c in corners {
            best = best.min(point_segment_distance(c, a, b));
        }
        best
    }

    /// Distance from segment `a b` to the nearest blocked square: EVERY
    /// blocked cell of the grid plus every outside cell in a wide ring.
    fn reference_distance(grid: &OccupancyGrid, a: Point, b: Point, radius: Real) -> Real {
        let pad = radius.ceil() as i64 + 4;
        let (w, h) = (grid.width() as i64, grid.height() as i64);
        let mut best = Real::INFINITY;
        for row in -pad..h + pad {
            for col in -pad..w + pad {
                if grid.is_blocked_or_outside(col, row) {
                    let lo = Point::new(col as Real, row as Real);
                    let hi = Point::new(col as Real + 1.0, row as Real + 1.0);
                    best = best.min(segment_box_distance(a, b, lo, hi));
                }
            }
        }
        best
    }

    /// Mover position by walking the unfolded cycle vertex by vertex.
    fn reference_mover_center(waypoints: &[Point], mode: PathMode, speed: Real, phase: Real, t: Real) -> Point {
        let mut cycle: Vec<Point> = waypoints.to_vec();
        match mode {
            PathMode::PingPong => cycle.extend(waypoints.iter().rev().skip(1)),
            PathMode::Loop => cycle.push(waypoints[0]),
        }
        let total: Real = cycle.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        if total == 0.0 || speed == 0.0 {
            return waypoints[0];
        }
        let mut s = ((t + phase) * speed).rem_euclid(total);
        for w in cycle.windows(2) {
            let len = (w[1] - w[0]).norm();
            if s <= len && len > 0.0 {
                return w[0] + (w[1] - w[0]) * (s / len);
            }
            s -= len;
        }
        waypoints[0]
    }

    /// The mover a property test draws: its waypoints, mode, shape and phase.
    fn proptest_mover(
        waypoints: &[(Real, Real)],
        speed: Real,
        ping_pong: bool,
        phase: Real,
        is_box: bool,
        size: (Real, Real),
    ) -> (MovingObstacle, Vec<Point>) {
        let waypoints: Vec<Point> = waypoints.iter().map(|&(x, y)| Point::new(x, y)).collect();
        let mode = if ping_pong { PathMode::PingPong } else { PathMode::Loop };
        let shape = if is_box {
            MoverShape::Box { half_width: size.0, half_height: size.1 }
        } else {
            MoverShape::Disc { radius: size.0 }
        };
        let mover = MovingObstacle::new(0, shape, waypoints.clone(), speed, mode).unwrap().with_phase(phase).unwrap();
        (mover, waypoints)
    }

    fn grid_from(width: usize, height: usize, bits: &[bool]) -> OccupancyGrid {
        let cells = (0..width * height).map(|i| u8::from(bits[i % bits.len()])).collect();
        OccupancyGrid::from_cells(width, height, cells).unwrap()
    }

    // ---------- hand-computed cases ----------

    fn world(text: &str) -> World {
        World::from_grid(OccupancyGrid::from_ascii(text).unwrap())
    }

    const OPEN_10: &str = "
        ..........
        ..........
        ..........
        ..........
        .....#....
        ..........
        ..........
        ..........
        ..........
        ..........";

    fn straight(a: Point, b: Point, start_s: Real, duration_s: Real) -> MotionSegment {
        let d = b - a;
        MotionSegment::Straight { start: a, end: b, heading: d.y.atan2(d.x), start_s, duration_s }
    }

    #[test]
    fn first_collision_corner_clipped_by_a_tenth_is_a_collision() {
        let w = world(OPEN_10);
        let point = CollisionJudge::new(0.0).unwrap();
        // Blocked square [5,6]x[4,5]; the line x + y = 9.1 cuts the corner (5, 4) by 0.1 cell.
        let clip = straight(Point::new(2.0, 7.1), Point::new(7.1, 2.0), 0.0, 1.0);
        let hit = point.first_collision(&w, &clip).unwrap();
        assert_eq!(hit.with, CollisionWith::Static);
        assert!((hit.position.x - 5.0).abs() < 1e-9 && (hit.position.y - 4.1).abs() < 1e-9);
        let miss = straight(Point::new(2.0, 6.9), Point::new(6.9, 2.0), 0.0, 1.0);
        assert_eq!(point.first_collision(&w, &miss), None);
        // A disc of radius 0.5 whose centre passes 0.4 from the corner (4,4)-side diagonal collides, 0.6 not.
        let disc = CollisionJudge::new(0.5).unwrap();
        let s = 0.4 * std::f64::consts::SQRT_2; // offset along x + y to get a distance of 0.4
        let near = straight(Point::new(1.0, 8.0 - s), Point::new(8.0 - s, 1.0), 0.0, 1.0);
        assert!(disc.first_collision(&w, &near).is_some());
        let s = 0.6 * std::f64::consts::SQRT_2;
        let far = straight(Point::new(1.5, 7.5 - s), Point::new(7.5 - s, 1.5), 0.0, 1.0);
        assert_eq!(disc.first_collision(&w, &far), None);
    }

    #[test]
    fn first_collision_touching_an_edge_counts() {
        let w = world(OPEN_10);
        let judge = CollisionJudge::new(0.5).unwrap();
        // Centre on y = 3.5, disc reaches y = 4 = top of the blocked square: touching.
        let touch = straight(Point::new(1.5, 3.5), Point::new(8.5, 3.5), 0.0, 7.0);
        let hit = judge.first_collision(&w, &touch).unwrap();
        assert!((hit.time_s - 3.5).abs() < 1e-12, "{hit:?}"); // x = 5 reached after 3.5 cells
        let clear = straight(Point::new(1.5, 3.49), Point::new(8.5, 3.49), 0.0, 7.0);
        assert_eq!(judge.first_collision(&w, &clear), None);
        // Point robot sliding along the square's top edge.
        let point = CollisionJudge::new(0.0).unwrap();
        assert!(point.first_collision(&w, &straight(Point::new(1.0, 4.0), Point::new(9.0, 4.0), 0.0, 1.0)).is_some());
    }

    #[test]
    fn first_collision_time_of_a_head_on_wall_hit() {
        let w = world(OPEN_10);
        let drive = DiffDrive::new(1.0, 2.0, 1.0).unwrap();
        let judge = CollisionJudge::new(0.25).unwrap();
        let motion = drive.turn_and_travel(Pose::new(0.5, 4.5, 0.0), Point::new(8.5, 4.5), 3.0).unwrap();
        let hit = judge.first_collision_along(&w, &motion.segments()).unwrap();
        // Contact at x = 4.75: 4.25 cells at 2 cells/s after no turn.
        assert!((hit.time_s - (3.0 + 4.25 / 2.0)).abs() < 1e-12);
        assert!((hit.position.x - 4.75).abs() < 1e-12);
    }

    #[test]
    fn first_collision_map_border_is_blocked() {
        let w = world(OPEN_10);
        let point = CollisionJudge::new(0.0).unwrap();
        assert!(point.position_blocked(&w, Point::new(0.0, 3.0)));
        assert!(!point.position_blocked(&w, Point::new(0.01, 3.0)));
        let judge = CollisionJudge::new(0.5).unwrap();
        let seg = straight(Point::new(7.5, 1.5), Point::new(9.5, 1.5), 0.0, 2.0);
        let hit = judge.first_collision(&w, &seg).unwrap();
        assert!((hit.time_s - 2.0).abs() < 1e-12);
        // Far outside the map: no huge loops, immediate contact.
        let far = straight(Point::new(-1e9, -1e9), Point::new(1e9, 2e9), 0.0, 1.0);
        assert_eq!(judge.first_collision(&w, &far).map(|c| c.time_s), Some(0.0));
    }

    #[test]
    fn first_collision_head_on_disc_mover() {
        let mover = MovingObstacle::new(
            3,
            MoverShape::Disc { radius: 0.5 },
            vec![Point::new(10.0, 5.0), Point::new(0.0, 5.0)],
            1.0,
            PathMode::PingPong,
        )
        .unwrap();
        let w = World::new(OccupancyGrid::new_free(12, 12), vec![mover]);
        let judge = CollisionJudge::new(0.5).unwrap();
        let seg = straight(Point::new(1.0, 5.0), Point::new(9.0, 5.0), 0.0, 8.0);
        // Gap 9 closes at 2 cells/s until the distance is 1: t = 4.
        let hit = judge.first_collision(&w, &seg).unwrap();
        assert_eq!(hit.with, CollisionWith::Mover { id: 3 });
        assert!((hit.time_s - 4.0).abs() < 1e-12);
        assert!((hit.position.x - 5.0).abs() < 1e-12);
    }

    #[test]
    fn first_collision_while_turning_in_place_mover_arrives() {
        let mover = MovingObstacle::new(
            0,
            MoverShape::Disc { radius: 0.5 },
            vec![Point::new(8.0, 5.0), Point::new(0.0, 5.0)],
            1.0,
            PathMode::Loop,
        )
        .unwrap();
        let w = World::new(OccupancyGrid::new_free(12, 12), vec![mover]);
        let judge = CollisionJudge::new(0.5).unwrap();
        let turn = MotionSegment::Turn {
            position: Point::new(5.0, 5.0),
            start_heading: 0.0,
            angle: 2.5,
            start_s: 0.0,
            duration_s: 2.5,
        };
        let hit = judge.first_collision(&w, &turn).unwrap();
        assert!((hit.time_s - 2.0).abs() < 1e-12);
        let short = MotionSegment::Turn {
            position: Point::new(5.0, 5.0),
            start_heading: 0.0,
            angle: 1.5,
            start_s: 0.0,
            duration_s: 1.5,
        };
        assert_eq!(judge.first_collision(&w, &short), None);
    }

    #[test]
    fn first_mover_contact_box_mover_edge_and_corner() {
        let mover = MovingObstacle::new(
            0,
            MoverShape::Box { half_width: 1.0, half_height: 0.5 },
            vec![Point::new(5.0, 0.0), Point::new(5.0, 10.0)],
            1.0,
            PathMode::PingPong,
        )
        .unwrap();
        let stand = |x: Real, y: Real| first_mover_contact(&mover, 0.5, Point::new(x, y), Point::new(x, y), 0.0, 9.0);
        // Bottom edge y + 0.5 reaches 4 - 0.5 at y = 3.
        assert!((stand(5.0, 4.0).unwrap() - 3.0).abs() < 1e-12);
        // Corner (6, y + 0.5) comes within 0.5 of (6.3, 4) at y = 3.1.
        assert!((stand(6.3, 4.0).unwrap() - 3.1).abs() < 1e-12);
        assert_eq!(stand(6.6, 4.0), None);
    }

    #[test]
    fn first_mover_contact_follows_the_path_around_a_waypoint() {
        // Mover goes right along y = 0 to (4, 0), then down to (4, 6). Robot stands at (4, 5).
        let mover = MovingObstacle::new(
            0,
            MoverShape::Disc { radius: 0.5 },
            vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 6.0)],
            2.0,
            PathMode::PingPong,
        )
        .unwrap();
        let p = Point::new(4.0, 5.0);
        // Contact when the mover reaches y = 4: 4 + 4 cells at 2 cells/s = 4 s.
        let t = first_mover_contact(&mover, 0.5, p, p, 0.0, 10.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12);
        // Still touching when it comes back up through (4, 4) at t = 6.
        let t = first_mover_contact(&mover, 0.5, p, p, 6.0, 20.0).unwrap();
        assert!((t - 6.0).abs() < 1e-9, "{t}");
        // From t = 6.5 (heading back up, past the robot) the next visit is at t = 14.
        let t = first_mover_contact(&mover, 0.5, p, p, 6.5, 20.0).unwrap();
        assert!((t - 14.0).abs() < 1e-9, "{t}");
    }

    #[test]
    fn first_collision_reports_the_earlier_of_static_and_mover() {
        let mover =
            MovingObstacle::new(1, MoverShape::Disc { radius: 0.5 }, vec![Point::new(3.0, 4.5)], 0.0, PathMode::Loop)
                .unwrap();
        let mut w = World::new(OccupancyGrid::from_ascii(OPEN_10).unwrap(), vec![mover]);
        let judge = CollisionJudge::new(0.5).unwrap();
        let seg = straight(Point::new(1.0, 4.5), Point::new(9.0, 4.5), 0.0, 8.0);
        let hit = judge.first_collision(&w, &seg).unwrap();
        assert_eq!(hit.with, CollisionWith::Mover { id: 1 });
        assert!((hit.time_s - 1.0).abs() < 1e-12);
        w = World::from_grid(w.grid().clone());
        let hit = judge.first_collision(&w, &seg).unwrap();
        assert_eq!(hit.with, CollisionWith::Static);
        assert!((hit.time_s - 3.5).abs() < 1e-12);
    }

    #[test]
    fn issue_13_mover_contact_work_does_not_grow_with_speed() {
        // A person pacing x = 5 between y = 0 and y = 10; the robot crosses
        // its path along y = 4 from x = 0, reaching the contact band
        // (|x − 5| <= 1) at t = 4 s. Fast pacers make the motion span up to
        // 10¹¹ cycles: judged cycle-wise, each call does bounded work.
        let path = vec![Point::new(5.0, 0.0), Point::new(5.0, 10.0)];
        for speed in [1e7, 1e8, 1e12] {
            let person =
                MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 }, path.clone(), speed, PathMode::PingPong)
                    .unwrap();
            let t = first_mover_contact(&person, 0.5, Point::new(0.0, 4.0), Point::new(10.0, 4.0), 0.0, 10.0).unwrap();
            assert!((4.0 - 1e-6..=4.0 + 1e-6).contains(&t), "speed {speed}: contact at {t}");
            // Standing still beside the path for a long turn: no contact.
            let none = first_mover_contact(&person, 0.5, Point::new(7.0, 4.0), Point::new(7.0, 4.0), 0.0, 1e6);
            assert_eq!(none, None, "speed {speed}");
        }
    }

    #[test]
    fn new_rejects_negative_and_nan_radius() {
        assert!(CollisionJudge::new(-0.1).is_err());
        assert!(CollisionJudge::new(Real::NAN).is_err());
        let w = world(OPEN_10);
        let judge = CollisionJudge::new(0.0).unwrap();
        let bad = straight(Point::new(Real::NAN, 1.0), Point::new(2.0, 2.0), 0.0, 1.0);
        assert_eq!(judge.first_collision(&w, &bad).map(|c| c.with), Some(CollisionWith::Static));
    }

    // ---------- property tests against the brute force ----------

    fn coordinate(max: u32) -> impl Strategy<Value = Real> {
        prop_oneof![
            3 => (0..=max).prop_map(Real::from),
            2 => (0..=2 * max).prop_map(|h| Real::from(h) * 0.5),
            2 => 0.0..=Real::from(max),
            1 => ((0..=max), prop::sample::select(vec![-0.1, 0.1, 1e-9, -1e-9])).prop_map(|(i, e)| Real::from(i) + e),
        ]
    }

    fn radius() -> impl Strategy<Value = Real> {
        prop_oneof![
            2 => Just(0.0),
            2 => prop::sample::select(vec![0.25, 0.5, 1.0, 1.5, std::f64::consts::FRAC_1_SQRT_2]),
            2 => 0.0..2.5f64,
        ]
    }

    prop_compose! {
        fn static_case()(w in 3usize..12, h in 3usize..12, bits in prop::collection::vec(prop::bool::weighted(0.18), 1..150))
            (ax in coordinate(w as u32), ay in coordinate(h as u32), bx in coordinate(w as u32), by in coordinate(h as u32),
             axis in 0..4u8, r in radius(), w in Just(w), h in Just(h), bits in Just(bits))
            -> (OccupancyGrid, Point, Point, Real)
        {
            // axis 0 and 1 force axis-aligned segments.
            let a = Point::new(ax, ay);
            let b = match axis { 0 => Point::new(bx, ay), 1 => Point::new(ax, by), _ => Point::new(bx, by) };
            (grid_from(w, h, &bits), a, b, r)
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1500))]

        #[test]
        fn first_static_contact_matches_brute_force((grid, a, b, r) in static_case()) {
            let reference = reference_distance(&grid, a, b, r);
            let judged = first_static_contact(&grid, a, b, r);
            if reference <= r - 1e-9 || reference == r {
                prop_assert!(judged.is_some(), "missed: reference distance {reference}, r {r}");
            }
            if reference > r + 1e-9 {
                prop_assert!(judged.is_none(), "false contact {judged:?}: reference distance {reference}, r {r}");
            }
            if let Some(f) = judged {
                prop_assert!((0.0..=1.0).contains(&f));
                let p = a + (b - a) * f;
                let at = reference_distance(&grid, p, p, r);
                prop_assert!(at <= r + 1e-9, "no contact at reported fraction {f}: {at}");
                if f > 1e-6 {
                    let before = a + (b - a) * (f - 1e-6);
                    let prefix = reference_distance(&grid, a, before, r);
                    prop_assert!(prefix >= r - 1e-9, "earlier contact before {f}: {prefix}");
                }
            }
        }

        #[test]
        fn first_mover_contact_matches_dense_sampling(
            waypoints in prop::collection::vec((0.0..20.0f64, 0.0..20.0f64), 1..4),
            speed in prop_oneof![Just(0.0), 0.1..4.0f64],
            ping_pong in any::<bool>(),
            phase in -10.0..10.0f64,
            is_box in any::<bool>(),
            size in (0.2..2.0f64, 0.2..2.0f64),
            a in (0.0..20.0f64, 0.0..20.0f64),
            b in (0.0..20.0f64, 0.0..20.0f64),
            standing in prop::bool::weighted(0.25),
            t0 in -5.0..5.0f64,
            duration in 0.0..12.0f64,
            r in radius(),
        ) {
            let (mover, waypoints) = proptest_mover(&waypoints, speed, ping_pong, phase, is_box, size);
            let (mode, shape) = (mover.mode(), mover.shape());
            let a = Point::new(a.0, a.1);
            let b = if standing { a } else { Point::new(b.0, b.1) };
            let t1 = t0 + duration;
            let distance_at = |t: Real| {
                let robot = if duration > 0.0 { a + (b - a) * ((t - t0) / duration) } else { a };
                let c = reference_mover_center(&waypoints, mode, speed, phase, t);
                match shape {
                    MoverShape::Disc { radius } => (robot - c).norm() - radius,
                    MoverShape::Box { half_width, half_height } => point_box_distance(
                        robot,
                        Point::new(c.x - half_width, c.y - half_height),
                        Point::new(c.x + half_width, c.y + half_height),
                    ),
                }
            };
            let judged = first_mover_contact(&mover, r, a, b, t0, t1);
            if let Some(tc) = judged {
                prop_assert!(tc >= t0 - 1e-12 && tc <= t1 + 1e-12, "time {tc} outside [{t0}, {t1}]");
                let at = distance_at(tc);
                prop_assert!(at <= r + 1e-7, "no contact at reported time {tc}: distance {at}");
            }
            let horizon = judged.unwrap_or(t1);
            let samples = 4000;
            for i in 0..=samples {
                let t = t0 + duration * Real::from(i) / Real::from(samples);
                if t >= horizon - 1e-9 {
                    break;
                }
                let d = distance_at(t);
                prop_assert!(d >= r - 1e-7, "contact at t = {t} (distance {d}) before the judged {judged:?}");
            }
        }

        /// Issue 13: a motion spanning many mover cycles is judged cycle-wise;
        /// it must find the same first contact as walking every leg.
        #[test]
        fn issue_13_periodic_contact_matches_the_leg_walk(
            waypoints in prop::collection::vec((0.0..20.0f64, 0.0..20.0f64), 2..5),
            speed in 1.0..40.0f64,
            ping_pong in any::<bool>(),
            phase in 0.0..10.0f64,
            is_box in any::<bool>(),
            size in (0.2..2.0f64, 0.2..2.0f64),
            a in (0.0..20.0f64, 0.0..20.0f64),
            b in (0.0..20.0f64, 0.0..20.0f64),
            standing in prop::bool::weighted(0.2),
            t0 in -5.0..5.0f64,
            cycles in 4.5..80.0f64,
            r in radius(),
        ) {
            let (mover, _) = proptest_mover(&waypoints, speed, ping_pong, phase, is_box, size);
            let shape = mover.shape();
            let Some(period) = mover.cycle_duration_s() else { return Ok(()) };
            let a = Point::new(a.0, a.1);
            let b = if standing { a } else { Point::new(b.0, b.1) };
            let t1 = t0 + cycles * period;
            let judged = first_mover_contact(&mover, r, a, b, t0, t1);
            let robot = RobotMotion { a, t0, velocity: (b - a) / (t1 - t0) };
            let walked = walk_contact(&mover, r, &robot, t0, t1);
            match (judged, walked) {
                (Some(j), Some(w)) => prop_assert!((j - w).abs() <= 1e-6 * (1.0 + w.abs()), "judged {j}, walked {w}"),
                (None, None) => {}
                (one, other) => {
                    // Only a grazing contact (gap within rounding) may be seen by one method alone.
                    let t = one.or(other).unwrap();
                    let state = mover.state_at(t);
                    let p = robot.at(t) - state.center;
                    let g = gap(shape, r, p, Vector::zeros(), 0.0);
                    prop_assert!(g.abs() < 1e-6, "judged {judged:?}, walked {walked:?}, gap {g} at {t}");
                }
            }
        }
    }
}
