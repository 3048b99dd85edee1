//! Moving obstacles: their shapes and their state at one instant.
//!
//! A [`MoverState`] is what the sensor and the collision judge see of a
//! moving obstacle at simulated time `t`; it is also what the simulator hands
//! the planners as a tracked obstacle.

use crate::error::CoreError;
use crate::math::{Point, Real, Vector};

/// The footprint of a moving obstacle, in cells.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum MoverShape {
    /// A disc of the given radius.
    Disc {
        /// Radius, cells.
        radius: Real,
    },
    /// An axis-aligned box with the given half extents.
    Box {
        /// Half the width along x, cells.
        half_width: Real,
        /// Half the height along y, cells.
        half_height: Real,
    },
}

/// A moving obstacle at one instant: where it is and how fast it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoverState {
    /// Index of the obstacle in its scenario.
    pub id: usize,
    /// Footprint.
    pub shape: MoverShape,
    /// Centre, cells.
    pub center: Point,
    /// Velocity, cells/s.
    pub velocity: Vector,
}

impl MoverShape {
    /// Whether the footprint centred at `center` touches the closed cell
    /// square `[col, col + 1] × [row, row + 1]` (touching counts).
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, Point};
    /// let disc = MoverShape::Disc { radius: 0.5 };
    /// assert!(disc.touches_cell(Point::new(2.5, 0.5), 3, 0)); // touches the edge x = 3
    /// assert!(!disc.touches_cell(Point::new(2.4, 0.5), 3, 0));
    /// ```
    pub fn touches_cell(&self, center: Point, col: i64, row: i64) -> bool {
        let (x0, y0) = (col as Real, row as Real);
        match *self {
            MoverShape::Disc { radius } => {
                let dx = (x0 - center.x).max(center.x - (x0 + 1.0)).max(0.0);
                let dy = (y0 - center.y).max(center.y - (y0 + 1.0)).max(0.0);
                dx * dx + dy * dy <= radius * radius
            }
            MoverShape::Box { half_width, half_height } => {
                center.x - half_width <= x0 + 1.0
                    && x0 <= center.x + half_width
                    && center.y - half_height <= y0 + 1.0
                    && y0 <= center.y + half_height
            }
        }
    }

    /// Half extents of the axis-aligned bounding box of the footprint, cells.
    ///
    /// ```
    /// use indoorsim_core::MoverShape;
    /// assert_eq!(MoverShape::Disc { radius: 2.0 }.half_extents(), (2.0, 2.0));
    /// ```
    pub fn half_extents(&self) -> (Real, Real) {
        match *self {
            MoverShape::Disc { radius } => (radius, radius),
            MoverShape::Box { half_width, half_height } => (half_width, half_height),
        }
    }
}

/// How a mover walks its polyline of waypoints `p0, …, pn−1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathMode {
    /// `p0 → … → pn−1 → … → p0`, then again (back and forth along the polyline).
    PingPong,
    /// `p0 → … → pn−1 → p0`, then again (the polyline closed by the leg `pn−1 → p0`).
    Loop,
}

impl PathMode {
    /// The name scenario files use (`ping-pong`, `loop`).
    ///
    /// ```
    /// assert_eq!(indoorsim_core::PathMode::PingPong.as_str(), "ping-pong");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            PathMode::PingPong => "ping-pong",
            PathMode::Loop => "loop",
        }
    }
}

/// A moving obstacle of the ground truth: a shape that moves at constant
/// speed along a polyline of waypoints, ping-pong or loop.
///
/// At simulated time `t` (seconds) the mover has travelled the arc length
/// `speed · (t + phase_s)` along its path, wrapped over one cycle (so
/// negative times work too). With a single waypoint, a zero-length path or
/// zero speed the mover stands still on the first waypoint. Motion is
/// piecewise linear in time: constant velocity along each leg, with changes
/// only at the waypoints ([`MovingObstacle::next_change_after`]), which is what
/// lets the collision judge solve contacts exactly.
///
/// ```
/// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
/// let mover = MovingObstacle::new(
///     0,
///     MoverShape::Disc { radius: 0.5 },
///     vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0)],
///     2.0,
///     PathMode::PingPong,
/// )
/// .unwrap();
/// // After 3 s it has walked 6 cells: to the end (4) and 2 back.
/// let state = mover.state_at(3.0);
/// assert_eq!(state.center, Point::new(2.0, 0.0));
/// assert_eq!(state.velocity.x, -2.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MovingObstacle {
    id: usize,
    shape: MoverShape,
    waypoints: Vec<Point>,
    speed: Real,
    mode: PathMode,
    phase_s: Real,
    /// Legs of one unfolded cycle (ping-pong: forward then backward legs).
    legs: Vec<(Point, Point)>,
    /// Arc length at the start of each leg; the last entry is the cycle length.
    breaks: Vec<Real>,
}

fn invalid(name: String, value: Real, expected: &str) -> CoreError {
    CoreError::InvalidParameter { name, value, expected: expected.to_owned() }
}

impl MovingObstacle {
    /// A mover with identifier `id` (reported in [`MoverState::id`] and in
    /// collisions), footprint `shape`, waypoints in cells, `speed` in
    /// cells/s and path `mode`, starting on the first waypoint at `t = 0`.
    ///
    /// Errors name the field as `movers[id].…`: an empty waypoint list,
    /// non-finite waypoints, a negative or non-finite speed, or a
    /// non-positive or non-finite shape dimension.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let disc = MoverShape::Disc { radius: 0.5 };
    /// assert!(MovingObstacle::new(1, disc, vec![], 1.0, PathMode::Loop).is_err());
    /// let err = MovingObstacle::new(1, disc, vec![Point::origin()], -1.0, PathMode::Loop).unwrap_err();
    /// assert_eq!(err.to_string(), "movers[1].speed must be >= 0 and finite, got -1");
    /// ```
    pub fn new(
        id: usize,
        shape: MoverShape,
        waypoints: Vec<Point>,
        speed: Real,
        mode: PathMode,
    ) -> Result<Self, CoreError> {
        if waypoints.is_empty() {
            return Err(invalid(format!("movers[{id}].path"), 0.0, "a list of at least 1 waypoint"));
        }
        for (index, p) in waypoints.iter().enumerate() {
            for (axis, value) in [("x", p.x), ("y", p.y)] {
                if !value.is_finite() {
                    return Err(invalid(format!("movers[{id}].path[{index}].{axis}"), value, "finite"));
                }
            }
        }
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(invalid(format!("movers[{id}].speed"), speed, ">= 0 and finite"));
        }
        let dims: &[(&str, Real)] = match &shape {
            MoverShape::Disc { radius } => &[("radius", *radius)],
            MoverShape::Box { half_width, half_height } => {
                &[("half_width", *half_width), ("half_height", *half_height)]
            }
        };
        for &(field, value) in dims {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(format!("movers[{id}].{field}"), value, "> 0 and finite"));
            }
        }
        let mut legs: Vec<(Point, Point)> = waypoints.windows(2).map(|w| (w[0], w[1])).collect();
        match mode {
            PathMode::PingPong => {
                let back: Vec<(Point, Point)> = legs.iter().rev().map(|&(a, b)| (b, a)).collect();
                legs.extend(back);
            }
            PathMode::Loop => {
                if waypoints.len() > 1 {
                    legs.push((waypoints[waypoints.len() - 1], waypoints[0]));
                }
            }
        }
        let mut breaks = Vec::with_capacity(legs.len() + 1);
        let mut total = 0.0;
        breaks.push(0.0);
        for (a, b) in &legs {
            total += (b - a).norm();
            breaks.push(total);
        }
        Ok(Self { id, shape, waypoints, speed, mode, phase_s: 0.0, legs, breaks })
    }

    /// The same mover shifted in time by `phase_s` seconds: its state at `t`
    /// is the unshifted state at `t + phase_s`. Fails on a non-finite phase.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let path = vec![Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
    /// let mover = MovingObstacle::new(0, MoverShape::Disc { radius: 1.0 }, path, 1.0, PathMode::Loop)
    ///     .unwrap()
    ///     .with_phase(2.5)
    ///     .unwrap();
    /// assert_eq!(mover.state_at(0.0).center, Point::new(2.5, 0.0));
    /// ```
    pub fn with_phase(mut self, phase_s: Real) -> Result<Self, CoreError> {
        if !phase_s.is_finite() {
            return Err(invalid(format!("movers[{}].phase_s", self.id), phase_s, "finite"));
        }
        self.phase_s = phase_s;
        Ok(self)
    }

    /// The identifier given at construction.
    pub fn id(&self) -> usize {
        self.id
    }

    /// The footprint.
    pub fn shape(&self) -> MoverShape {
        self.shape
    }

    /// The waypoints, cells.
    pub fn waypoints(&self) -> &[Point] {
        &self.waypoints
    }

    /// The constant speed along the path, cells/s.
    pub fn speed(&self) -> Real {
        self.speed
    }

    /// How the path is walked.
    pub fn mode(&self) -> PathMode {
        self.mode
    }

    /// The time offset, seconds (see [`MovingObstacle::with_phase`]).
    pub fn phase_s(&self) -> Real {
        self.phase_s
    }

    /// Arc length of one cycle, cells (ping-pong: twice the polyline length;
    /// loop: the polyline plus its closing leg).
    pub fn cycle_length(&self) -> Real {
        self.breaks[self.breaks.len() - 1]
    }

    /// Duration of one cycle in seconds, or `None` for a mover that stands still.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let path = vec![Point::new(0.0, 0.0), Point::new(3.0, 4.0)];
    /// let m = MovingObstacle::new(0, MoverShape::Disc { radius: 1.0 }, path, 2.0, PathMode::PingPong).unwrap();
    /// assert_eq!(m.cycle_duration_s(), Some(5.0));
    /// ```
    pub fn cycle_duration_s(&self) -> Option<Real> {
        (!self.is_stationary()).then(|| self.cycle_length() / self.speed)
    }

    /// Whether the mover never moves (one waypoint, zero-length path or zero speed).
    pub fn is_stationary(&self) -> bool {
        self.speed == 0.0 || self.cycle_length() == 0.0
    }

    /// The legs of one cycle in order (ping-pong: out and back), each as its
    /// start point, end point and the time into the cycle at which the mover
    /// sets out on it, seconds (not finite for a mover of speed 0, see
    /// [`MovingObstacle::is_stationary`]).
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let path = vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0)];
    /// let m = MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 }, path, 2.0, PathMode::PingPong).unwrap();
    /// let legs: Vec<_> = m.cycle_legs().collect();
    /// assert_eq!(legs, vec![(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.0), (Point::new(4.0, 0.0), Point::new(0.0, 0.0), 2.0)]);
    /// ```
    pub fn cycle_legs(&self) -> impl Iterator<Item = (Point, Point, Real)> + '_ {
        self.legs.iter().zip(&self.breaks).map(|(&(a, b), &arc)| (a, b, arc / self.speed))
    }

    /// The first time at or after `t` (seconds) at which the mover starts a
    /// cycle (sets out on its first leg), or `None` for a stationary mover or
    /// a non-finite `t`.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let path = vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0)];
    /// let m = MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 }, path, 2.0, PathMode::PingPong).unwrap();
    /// assert_eq!(m.next_cycle_start(1.0), Some(4.0));
    /// assert_eq!(m.next_cycle_start(8.0), Some(8.0));
    /// ```
    pub fn next_cycle_start(&self, t: Real) -> Option<Real> {
        if self.is_stationary() || !t.is_finite() {
            return None;
        }
        let s = self.arc_at(t);
        Some(if s == 0.0 { t } else { t + (self.cycle_length() - s) / self.speed })
    }

    /// Arc length into the cycle at time `t`, in `[0, cycle_length)`.
    fn arc_at(&self, t: Real) -> Real {
        let cycle = self.cycle_length();
        let s = ((t + self.phase_s) * self.speed).rem_euclid(cycle);
        if s.is_finite() && s < cycle { s } else { 0.0 }
    }

    /// Index of the leg that arc length `s` lies on (`breaks[i] <= s < breaks[i + 1]`).
    fn leg_at(&self, s: Real) -> usize {
        let i = self.breaks.partition_point(|&b| b <= s).saturating_sub(1);
        i.min(self.legs.len() - 1)
    }

    /// Position and velocity at simulated time `t` (seconds). On a waypoint
    /// the velocity is that of the leg being entered. A non-finite `t` gives
    /// the state at the start of the cycle.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let square = vec![Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0)];
    /// let m = MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 }, square, 1.0, PathMode::Loop).unwrap();
    /// let s = m.state_at(7.0); // 7 cells: three legs and one more cell on the closing leg
    /// assert_eq!(s.center, Point::new(0.0, 1.0));
    /// assert_eq!((s.velocity.x, s.velocity.y), (0.0, -1.0));
    /// ```
    pub fn state_at(&self, t: Real) -> MoverState {
        if self.is_stationary() {
            return MoverState { id: self.id, shape: self.shape, center: self.waypoints[0], velocity: Vector::zeros() };
        }
        let s = self.arc_at(t);
        let i = self.leg_at(s);
        let (a, b) = self.legs[i];
        let length = self.breaks[i + 1] - self.breaks[i];
        let direction = (b - a) / length;
        let center = a + direction * (s - self.breaks[i]).min(length);
        MoverState { id: self.id, shape: self.shape, center, velocity: direction * self.speed }
    }

    /// The first time strictly after `t` at which the mover reaches a
    /// waypoint (and may change velocity), or `None` when it never changes
    /// (stationary, or `t` so large that time no longer advances in `f64`).
    /// Between `t` and that time the motion is linear.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, PathMode, Point};
    /// let path = vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0)];
    /// let m = MovingObstacle::new(0, MoverShape::Disc { radius: 0.5 }, path, 2.0, PathMode::PingPong).unwrap();
    /// assert_eq!(m.next_change_after(0.5), Some(2.0));
    /// assert_eq!(m.next_change_after(2.0), Some(4.0));
    /// ```
    pub fn next_change_after(&self, t: Real) -> Option<Real> {
        if self.is_stationary() || !t.is_finite() {
            return None;
        }
        let s = self.arc_at(t);
        let first = self.leg_at(s);
        let cycle = self.cycle_length();
        let legs = self.legs.len();
        for step in 0..=2 * legs {
            let index = first + step;
            let end = self.breaks[index % legs + 1] + cycle * (index / legs) as Real;
            let candidate = t + (end - s) / self.speed;
            if candidate > t {
                return Some(candidate);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc() -> MoverShape {
        MoverShape::Disc { radius: 0.5 }
    }

    fn close(a: Point, b: Point) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn state_at_ping_pong_hand_computed_times() {
        // Path (0,0) -> (3,0) -> (3,4): length 7, cycle 14 cells, speed 2 => 7 s.
        let path = vec![Point::new(0.0, 0.0), Point::new(3.0, 0.0), Point::new(3.0, 4.0)];
        let m = MovingObstacle::new(4, disc(), path, 2.0, PathMode::PingPong).unwrap();
        let cases = [
            (0.0, Point::new(0.0, 0.0), Vector::new(2.0, 0.0)),
            (1.0, Point::new(2.0, 0.0), Vector::new(2.0, 0.0)),
            (1.5, Point::new(3.0, 0.0), Vector::new(0.0, 2.0)),
            (3.0, Point::new(3.0, 3.0), Vector::new(0.0, 2.0)),
            (3.5, Point::new(3.0, 4.0), Vector::new(0.0, -2.0)),
            (5.0, Point::new(3.0, 1.0), Vector::new(0.0, -2.0)),
            (6.0, Point::new(2.0, 0.0), Vector::new(-2.0, 0.0)),
            (7.0, Point::new(0.0, 0.0), Vector::new(2.0, 0.0)),
            (8.0, Point::new(2.0, 0.0), Vector::new(2.0, 0.0)),
            (-1.0, Point::new(2.0, 0.0), Vector::new(-2.0, 0.0)),
        ];
        for (t, center, velocity) in cases {
            let s = m.state_at(t);
            assert!(close(s.center, center), "t = {t}: {:?} != {center:?}", s.center);
            assert!((s.velocity - velocity).norm() < 1e-12, "t = {t}: {:?}", s.velocity);
            assert_eq!(s.id, 4);
        }
    }

    #[test]
    fn state_at_loop_hand_computed_times() {
        // Triangle (0,0) -> (4,0) -> (4,3), closing leg 5 long: cycle 12, speed 1.
        let path = vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 3.0)];
        let m = MovingObstacle::new(0, disc(), path, 1.0, PathMode::Loop).unwrap();
        assert!(close(m.state_at(2.0).center, Point::new(2.0, 0.0)));
        assert!(close(m.state_at(5.0).center, Point::new(4.0, 1.0)));
        let s = m.state_at(9.5); // 2.5 cells along (4,3) -> (0,0)
        assert!(close(s.center, Point::new(2.0, 1.5)));
        assert!((s.velocity - Vector::new(-0.8, -0.6)).norm() < 1e-12);
        assert!(close(m.state_at(12.0).center, Point::origin()));
        assert!(close(m.state_at(26.0).center, Point::new(2.0, 0.0)));
        assert_eq!(m.cycle_duration_s(), Some(12.0));
    }

    #[test]
    fn state_at_phase_shifts_time() {
        let path = vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0)];
        let m = MovingObstacle::new(0, disc(), path, 1.0, PathMode::PingPong).unwrap().with_phase(5.0).unwrap();
        let s = m.state_at(1.0); // arc 6: at 2 going back
        assert!(close(s.center, Point::new(2.0, 0.0)));
        assert_eq!(s.velocity, Vector::new(-1.0, 0.0));
    }

    #[test]
    fn state_at_stationary_movers_stand_on_first_waypoint() {
        let one = MovingObstacle::new(0, disc(), vec![Point::new(3.0, 2.0)], 5.0, PathMode::Loop).unwrap();
        let still =
            MovingObstacle::new(1, disc(), vec![Point::new(1.0, 1.0), Point::new(5.0, 1.0)], 0.0, PathMode::PingPong)
                .unwrap();
        let dup = MovingObstacle::new(2, disc(), vec![Point::new(1.0, 1.0); 3], 1.0, PathMode::Loop).unwrap();
        for m in [&one, &still, &dup] {
            assert!(m.is_stationary());
            assert_eq!(m.state_at(17.3).velocity, Vector::zeros());
            assert_eq!(m.state_at(17.3).center, m.waypoints()[0]);
            assert_eq!(m.next_change_after(1.0), None);
            assert_eq!(m.cycle_duration_s(), None);
        }
    }

    #[test]
    fn state_at_skips_zero_length_legs() {
        let path = vec![Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)];
        let m = MovingObstacle::new(0, disc(), path, 1.0, PathMode::PingPong).unwrap();
        let s = m.state_at(2.0);
        assert!(close(s.center, Point::new(2.0, 0.0)));
        assert_eq!(s.velocity, Vector::new(0.0, 1.0));
        assert_eq!(m.next_change_after(2.0), Some(4.0));
    }

    #[test]
    fn state_at_non_finite_time_does_not_panic() {
        let path = vec![Point::new(0.0, 0.0), Point::new(2.0, 0.0)];
        let m = MovingObstacle::new(0, disc(), path, 1.0, PathMode::Loop).unwrap();
        assert_eq!(m.state_at(Real::NAN).center, Point::origin());
        assert_eq!(m.state_at(Real::INFINITY).center, Point::origin());
        assert_eq!(m.next_change_after(Real::NAN), None);
    }

    #[test]
    fn next_change_after_is_strictly_later_and_motion_is_linear_between() {
        let path = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 0.3), Point::new(5.0, 2.0)];
        let m = MovingObstacle::new(0, disc(), path, 1.7, PathMode::Loop).unwrap().with_phase(0.37).unwrap();
        let mut t = -3.0;
        for _ in 0..200 {
            let next = m.next_change_after(t).unwrap();
            assert!(next > t);
            let mid = 0.5 * (t + next);
            let (a, b, c) = (m.state_at(t), m.state_at(mid), m.state_at(next - 1e-9));
            let predicted = b.center + b.velocity * (next - 1e-9 - mid);
            assert!((predicted - c.center).norm() < 1e-6, "nonlinear piece at t = {t}");
            let back = b.center - b.velocity * (mid - t);
            assert!((back - a.center).norm() < 1e-6, "nonlinear piece at t = {t}");
            t = next;
        }
    }

    #[test]
    fn new_rejects_bad_input_naming_the_field() {
        let p = vec![Point::origin()];
        let cases: Vec<(Result<MovingObstacle, CoreError>, &str)> = vec![
            (MovingObstacle::new(2, disc(), vec![], 1.0, PathMode::Loop), "movers[2].path"),
            (MovingObstacle::new(2, disc(), p.clone(), -0.5, PathMode::Loop), "movers[2].speed"),
            (MovingObstacle::new(2, disc(), p.clone(), Real::NAN, PathMode::Loop), "movers[2].speed"),
            (MovingObstacle::new(2, disc(), p.clone(), Real::INFINITY, PathMode::Loop), "movers[2].speed"),
            (
                MovingObstacle::new(2, disc(), vec![Point::origin(), Point::new(1.0, Real::NAN)], 1.0, PathMode::Loop),
                "movers[2].path[1].y",
            ),
            (
                MovingObstacle::new(2, MoverShape::Disc { radius: 0.0 }, p.clone(), 1.0, PathMode::Loop),
                "movers[2].radius",
            ),
            (
                MovingObstacle::new(
                    2,
                    MoverShape::Box { half_width: 1.0, half_height: Real::NAN },
                    p.clone(),
                    1.0,
                    PathMode::Loop,
                ),
                "movers[2].half_height",
            ),
            (
                MovingObstacle::new(2, disc(), p.clone(), 1.0, PathMode::Loop).and_then(|m| m.with_phase(Real::NAN)),
                "movers[2].phase_s",
            ),
        ];
        for (result, field) in cases {
            match result {
                Err(CoreError::InvalidParameter { name, .. }) => assert_eq!(name, field),
                other => panic!("{field}: expected an error, got {other:?}"),
            }
        }
        let msg = MovingObstacle::new(7, disc(), vec![], 1.0, PathMode::Loop).unwrap_err().to_string();
        assert_eq!(msg, "movers[7].path must be a list of at least 1 waypoint, got 0");
    }

    #[test]
    fn touches_cell_box_touching_edge_counts() {
        let b = MoverShape::Box { half_width: 1.0, half_height: 0.5 };
        assert!(b.touches_cell(Point::new(1.0, 0.5), 2, 0));
        assert!(!b.touches_cell(Point::new(0.9, 0.5), 2, 0));
        assert!(b.touches_cell(Point::new(0.5, 1.5), 0, 2));
        assert!(!b.touches_cell(Point::new(0.5, 1.4), 0, 2));
    }
}
