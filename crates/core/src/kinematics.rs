//! Differential-drive kinematics: wheel speeds, and the timed motion
//! segments a motion command turns into.
//!
//! The default strategy is **turn-and-travel** (SPEC §3): rotate in place by
//! the shortest angle at the angular speed `ω`, then drive straight at the
//! linear speed `v`; acceleration is ignored. A motion is a sequence of
//! [`MotionSegment`]s, each with a start time and a duration in simulated
//! seconds, so the collision judge and the mission loop work per segment. The
//! segment enum is `#[non_exhaustive]`; its [`MotionSegment::Arc`] is one
//! control step of turn-while-travel (SPEC §13): both wheel speeds constant,
//! so the centre moves on an exact circular arc (see [`crate::kinematics::arc`]).
//!
//! Handedness: headings grow from `+x` toward `+y` and `y` points down the
//! map, so on the map image (the floor seen from above) a positive `ω` is a
//! clockwise turn, that is a turn to the robot's **right**. The left wheel is
//! therefore the faster one when `ω > 0`.

pub mod arc;
pub mod noise;
pub mod pursuit;

use crate::error::CoreError;
use crate::math::{Point, Pose, Real, Vector, wrap_angle};

/// A differential-drive robot: two wheels `track_width` apart, driven at a
/// constant linear speed when travelling and a constant angular speed when
/// turning in place.
///
/// ```
/// use indoorsim_core::DiffDrive;
/// let drive = DiffDrive::new(2.0, 10.0, 1.0).unwrap();
/// let wheels = drive.wheel_speeds(10.0, 0.0);
/// assert_eq!((wheels.left, wheels.right), (10.0, 10.0));
/// assert!(DiffDrive::new(0.0, 10.0, 1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DiffDrive {
    track_width: Real,
    linear_speed: Real,
    angular_speed: Real,
}

/// Left and right wheel rim speeds, cells/s (positive = forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSpeeds {
    /// Left wheel, cells/s.
    pub left: Real,
    /// Right wheel, cells/s.
    pub right: Real,
}

fn positive(name: &str, value: Real) -> Result<Real, CoreError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter { name: name.to_owned(), value, expected: "> 0 and finite".to_owned() })
    }
}

fn finite(name: &str, value: Real) -> Result<Real, CoreError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter { name: name.to_owned(), value, expected: "finite".to_owned() })
    }
}

impl DiffDrive {
    /// A robot with wheel separation `track_width` (cells), travel speed
    /// `linear_speed` (cells/s) and in-place turn speed `angular_speed`
    /// (rad/s). All three must be positive and finite; errors name
    /// `robot.track_width`, `robot.linear_speed` or `robot.angular_speed`.
    ///
    /// ```
    /// use indoorsim_core::DiffDrive;
    /// let err = DiffDrive::new(1.0, -2.0, 1.0).unwrap_err();
    /// assert_eq!(err.to_string(), "robot.linear_speed must be > 0 and finite, got -2");
    /// ```
    pub fn new(track_width: Real, linear_speed: Real, angular_speed: Real) -> Result<Self, CoreError> {
        Ok(Self {
            track_width: positive("robot.track_width", track_width)?,
            linear_speed: positive("robot.linear_speed", linear_speed)?,
            angular_speed: positive("robot.angular_speed", angular_speed)?,
        })
    }

    /// Wheel separation, cells.
    pub fn track_width(&self) -> Real {
        self.track_width
    }

    /// Travel speed `v`, cells/s.
    pub fn linear_speed(&self) -> Real {
        self.linear_speed
    }

    /// In-place turn speed `ω`, rad/s.
    pub fn angular_speed(&self) -> Real {
        self.angular_speed
    }

    /// Wheel speeds that give body speed `v` (cells/s) and yaw rate `omega`
    /// (rad/s, positive toward `+y`, i.e. a right turn on the map):
    /// `left = v + ω·W/2`, `right = v − ω·W/2`.
    ///
    /// ```
    /// use indoorsim_core::DiffDrive;
    /// let drive = DiffDrive::new(2.0, 5.0, 1.5).unwrap();
    /// let turn = drive.wheel_speeds(0.0, 1.5); // turning in place to the right
    /// assert_eq!((turn.left, turn.right), (1.5, -1.5));
    /// ```
    pub fn wheel_speeds(&self, v: Real, omega: Real) -> WheelSpeeds {
        let half = 0.5 * omega * self.track_width;
        WheelSpeeds { left: v + half, right: v - half }
    }

    /// Body speeds `(v, ω)` (cells/s, rad/s) from wheel speeds: the inverse
    /// of [`DiffDrive::wheel_speeds`], `v = (l + r)/2`, `ω = (l − r)/W`.
    ///
    /// ```
    /// use indoorsim_core::{DiffDrive, WheelSpeeds};
    /// let drive = DiffDrive::new(2.0, 5.0, 1.5).unwrap();
    /// assert_eq!(drive.body_speeds(WheelSpeeds { left: 3.0, right: 1.0 }), (2.0, 1.0));
    /// ```
    pub fn body_speeds(&self, wheels: WheelSpeeds) -> (Real, Real) {
        (0.5 * (wheels.left + wheels.right), (wheels.left - wheels.right) / self.track_width)
    }

    /// The turn-and-travel motion from `from` to `target`, starting at
    /// simulated time `start_s` (seconds). Fails when the pose, the target or
    /// the time is not finite.
    ///
    /// ```
    /// use indoorsim_core::{DiffDrive, Point, Pose};
    /// use std::f64::consts::FRAC_PI_2;
    /// let drive = DiffDrive::new(1.0, 2.0, FRAC_PI_2).unwrap();
    /// let motion = drive.turn_and_travel(Pose::new(0.0, 0.0, 0.0), Point::new(0.0, 4.0), 10.0).unwrap();
    /// assert!((motion.turn_duration_s() - 1.0).abs() < 1e-12); // a quarter turn at π/2 rad/s
    /// assert!((motion.travel_duration_s() - 2.0).abs() < 1e-12); // 4 cells at 2 cells/s
    /// assert!((motion.end_s() - 13.0).abs() < 1e-12);
    /// ```
    pub fn turn_and_travel(&self, from: Pose, target: Point, start_s: Real) -> Result<TurnAndTravel, CoreError> {
        finite("pose.x", from.x)?;
        finite("pose.y", from.y)?;
        finite("pose.theta", from.theta)?;
        finite("target.x", target.x)?;
        finite("target.y", target.y)?;
        finite("start_s", start_s)?;
        let position = from.position();
        let offset = target - position;
        let distance = offset.norm();
        let (angle, heading) = if distance > 0.0 {
            let heading = offset.y.atan2(offset.x);
            (wrap_angle(heading - from.theta), heading)
        } else {
            (0.0, from.theta)
        };
        let turn_duration_s = angle.abs() / self.angular_speed;
        let turn =
            MotionSegment::Turn { position, start_heading: from.theta, angle, start_s, duration_s: turn_duration_s };
        let travel = MotionSegment::Straight {
            start: position,
            end: target,
            heading,
            start_s: start_s + turn_duration_s,
            duration_s: distance / self.linear_speed,
        };
        Ok(TurnAndTravel { turn, travel })
    }
}

/// One timed piece of robot motion, in the map frame (cells, radians,
/// simulated seconds). Each segment is a closed time interval
/// `[start_s, start_s + duration_s]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MotionSegment {
    /// Rotation in place at constant angular speed.
    Turn {
        /// Where the robot stands, cells.
        position: Point,
        /// Heading at the start, radians.
        start_heading: Real,
        /// Signed rotation, radians, in `(−π, π]` for turn-and-travel
        /// (positive toward `+y`).
        angle: Real,
        /// Start time, seconds.
        start_s: Real,
        /// Duration, seconds.
        duration_s: Real,
    },
    /// Straight travel at constant speed with a fixed heading.
    Straight {
        /// Start position, cells.
        start: Point,
        /// End position, cells.
        end: Point,
        /// Heading throughout, radians.
        heading: Real,
        /// Start time, seconds.
        start_s: Real,
        /// Duration, seconds.
        duration_s: Real,
    },
    /// Constant body speeds `(v, ω)` over the whole segment (both wheel
    /// speeds constant): a circular arc of signed radius `v/ω`, or a
    /// straight line when `ω = 0`. Poses are exact ([`arc::pose_after`]).
    Arc {
        /// Pose at the start, cells and radians.
        start: Pose,
        /// Linear speed `v`, cells/s (≥ 0).
        speed: Real,
        /// Yaw rate `ω`, rad/s (positive toward `+y`).
        omega: Real,
        /// Start time, seconds.
        start_s: Real,
        /// Duration, seconds.
        duration_s: Real,
    },
}

impl MotionSegment {
    /// Start time, seconds.
    pub fn start_s(&self) -> Real {
        match *self {
            MotionSegment::Turn { start_s, .. }
            | MotionSegment::Straight { start_s, .. }
            | MotionSegment::Arc { start_s, .. } => start_s,
        }
    }

    /// Duration, seconds.
    pub fn duration_s(&self) -> Real {
        match *self {
            MotionSegment::Turn { duration_s, .. }
            | MotionSegment::Straight { duration_s, .. }
            | MotionSegment::Arc { duration_s, .. } => duration_s,
        }
    }

    /// End time, seconds.
    pub fn end_s(&self) -> Real {
        self.start_s() + self.duration_s()
    }

    /// Path length travelled by the robot's centre, cells (0 for a turn).
    pub fn distance(&self) -> Real {
        match *self {
            MotionSegment::Turn { .. } => 0.0,
            MotionSegment::Straight { start, end, .. } => (end - start).norm(),
            MotionSegment::Arc { speed, duration_s, .. } => speed.abs() * duration_s,
        }
    }

    /// Absolute rotation, radians (0 for straight travel).
    pub fn rotation_rad(&self) -> Real {
        match *self {
            MotionSegment::Turn { angle, .. } => angle.abs(),
            MotionSegment::Straight { .. } => 0.0,
            MotionSegment::Arc { omega, duration_s, .. } => omega.abs() * duration_s,
        }
    }

    /// Fraction of the segment done at time `t`, clamped to `[0, 1]`
    /// (1 for a zero-duration segment once `t` reaches its start).
    fn fraction_at(&self, t: Real) -> Real {
        let duration = self.duration_s();
        if duration > 0.0 {
            ((t - self.start_s()) / duration).clamp(0.0, 1.0)
        } else if t >= self.start_s() {
            1.0
        } else {
            0.0
        }
    }

    /// The pose at simulated time `t`, clamped to the segment's time
    /// interval (before the start: the start pose; after the end: the end
    /// pose). Headings are wrapped into `(−π, π]`.
    ///
    /// ```
    /// use indoorsim_core::{MotionSegment, Point};
    /// let seg = MotionSegment::Straight {
    ///     start: Point::new(0.0, 0.0), end: Point::new(10.0, 0.0), heading: 0.0, start_s: 1.0, duration_s: 2.0,
    /// };
    /// assert_eq!(seg.pose_at(2.0).x, 5.0);
    /// assert_eq!(seg.pose_at(9.0).x, 10.0);
    /// ```
    pub fn pose_at(&self, t: Real) -> Pose {
        let f = self.fraction_at(t);
        match *self {
            MotionSegment::Turn { position, start_heading, angle, .. } => {
                Pose::new(position.x, position.y, wrap_angle(start_heading + angle * f))
            }
            MotionSegment::Straight { start, end, heading, .. } => {
                let p = if f >= 1.0 { end } else { start + (end - start) * f };
                Pose::new(p.x, p.y, wrap_angle(heading))
            }
            MotionSegment::Arc { start, speed, omega, start_s, duration_s } => {
                let tau = (t - start_s).clamp(0.0, duration_s.max(0.0));
                arc::pose_after(start, speed, omega, if f >= 1.0 { duration_s } else { tau })
            }
        }
    }

    /// The velocity of the robot's centre at time `t` (cells/s), clamped to
    /// the segment like [`MotionSegment::pose_at`]; zero for a turn.
    pub fn velocity_at(&self, t: Real) -> Vector {
        match *self {
            MotionSegment::Turn { .. } => Vector::zeros(),
            MotionSegment::Straight { start, end, duration_s, .. } => {
                if duration_s > 0.0 {
                    (end - start) / duration_s
                } else {
                    Vector::zeros()
                }
            }
            MotionSegment::Arc { speed, .. } => {
                let theta = self.pose_at(t).theta;
                Vector::new(theta.cos(), theta.sin()) * speed
            }
        }
    }

    /// The pose at the start of the segment.
    pub fn start_pose(&self) -> Pose {
        self.pose_at(self.start_s())
    }

    /// The pose at the end of the segment.
    pub fn end_pose(&self) -> Pose {
        self.pose_at(self.end_s())
    }

    /// Body speeds `(v, ω)` during the segment (cells/s, rad/s); zero for a
    /// zero-duration segment. Feed them to [`DiffDrive::wheel_speeds`].
    pub fn body_speeds(&self) -> (Real, Real) {
        let duration = self.duration_s();
        if duration <= 0.0 {
            return (0.0, 0.0);
        }
        match *self {
            MotionSegment::Turn { angle, .. } => (0.0, angle / duration),
            MotionSegment::Straight { .. } => (self.distance() / duration, 0.0),
            MotionSegment::Arc { speed, omega, .. } => (speed, omega),
        }
    }
}

/// A turn-and-travel motion: a [`MotionSegment::Turn`] toward the target by
/// the shortest angle (a half turn goes the positive way, toward `+y`),
/// then a [`MotionSegment::Straight`] to the target. Built by
/// [`DiffDrive::turn_and_travel`]; a target on the robot's position gives two
/// zero-length segments.
///
/// ```
/// use indoorsim_core::{DiffDrive, Point, Pose};
/// use std::f64::consts::PI;
/// let drive = DiffDrive::new(1.0, 1.0, 1.0).unwrap();
/// // Heading 170°, target at -170°: the short way is +20°, across ±π.
/// let from = Pose::new(0.0, 0.0, 170f64.to_radians());
/// let target = Point::new((-170f64).to_radians().cos(), (-170f64).to_radians().sin());
/// let motion = drive.turn_and_travel(from, target, 0.0).unwrap();
/// assert!((motion.rotation_rad() - 20f64.to_radians()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnAndTravel {
    turn: MotionSegment,
    travel: MotionSegment,
}

impl TurnAndTravel {
    /// The rotation in place.
    pub fn turn(&self) -> &MotionSegment {
        &self.turn
    }

    /// The straight travel that follows it.
    pub fn travel(&self) -> &MotionSegment {
        &self.travel
    }

    /// Both segments in time order.
    pub fn segments(&self) -> [MotionSegment; 2] {
        [self.turn, self.travel]
    }

    /// Start time, seconds.
    pub fn start_s(&self) -> Real {
        self.turn.start_s()
    }

    /// End time, seconds.
    pub fn end_s(&self) -> Real {
        self.travel.end_s()
    }

    /// Total duration, seconds.
    pub fn duration_s(&self) -> Real {
        self.turn.duration_s() + self.travel.duration_s()
    }

    /// Time spent turning, seconds.
    pub fn turn_duration_s(&self) -> Real {
        self.turn.duration_s()
    }

    /// Time spent travelling, seconds.
    pub fn travel_duration_s(&self) -> Real {
        self.travel.duration_s()
    }

    /// Absolute rotation, radians.
    pub fn rotation_rad(&self) -> Real {
        self.turn.rotation_rad()
    }

    /// Distance travelled, cells.
    pub fn distance(&self) -> Real {
        self.travel.distance()
    }

    /// The pose at simulated time `t`, clamped to the motion's time interval.
    pub fn pose_at(&self, t: Real) -> Pose {
        if t < self.travel.start_s() { self.turn.pose_at(t) } else { self.travel.pose_at(t) }
    }

    /// The pose at the end: on the target, facing the direction travelled.
    pub fn end_pose(&self) -> Pose {
        self.travel.end_pose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    const EPS: Real = 1e-12;

    fn drive() -> DiffDrive {
        DiffDrive::new(2.0, 4.0, FRAC_PI_2).unwrap()
    }

    fn angle_close(a: Real, b: Real) -> bool {
        wrap_angle(a - b).abs() < 1e-12
    }

    #[test]
    fn turn_and_travel_quarter_turn_right_then_travel() {
        // Facing +x at (1,1), target (1,5): heading +π/2 (toward +y), a quarter turn.
        let m = drive().turn_and_travel(Pose::new(1.0, 1.0, 0.0), Point::new(1.0, 5.0), 2.0).unwrap();
        let MotionSegment::Turn { angle, .. } = *m.turn() else { panic!("first segment must be a turn") };
        assert!((angle - FRAC_PI_2).abs() < EPS);
        assert!((m.turn_duration_s() - 1.0).abs() < EPS);
        assert!((m.travel_duration_s() - 1.0).abs() < EPS);
        assert!((m.duration_s() - 2.0).abs() < EPS);
        assert!((m.end_s() - 4.0).abs() < EPS);
        assert!((m.rotation_rad() - FRAC_PI_2).abs() < EPS);
        assert!((m.distance() - 4.0).abs() < EPS);
        // Half-way through the turn: heading π/4, still at the start.
        let p = m.pose_at(2.5);
        assert!((p.x - 1.0).abs() < EPS && (p.y - 1.0).abs() < EPS && angle_close(p.theta, PI / 4.0));
        // Half-way through the travel: (1, 3) facing +y.
        let p = m.pose_at(3.5);
        assert!((p.x - 1.0).abs() < EPS && (p.y - 3.0).abs() < EPS && angle_close(p.theta, FRAC_PI_2));
        assert_eq!(m.end_pose().position(), Point::new(1.0, 5.0));
    }

    #[test]
    fn turn_and_travel_quarter_turn_left_is_negative() {
        let m = drive().turn_and_travel(Pose::new(0.0, 5.0, 0.0), Point::new(0.0, 2.0), 0.0).unwrap();
        let MotionSegment::Turn { angle, .. } = *m.turn() else { panic!("first segment must be a turn") };
        assert!((angle + FRAC_PI_2).abs() < EPS);
        assert!(angle_close(m.pose_at(0.5).theta, -PI / 4.0));
        assert!((m.travel_duration_s() - 0.75).abs() < EPS);
    }

    #[test]
    fn turn_and_travel_shortest_way_across_pi() {
        // Heading -170°, target at +160°: the short way is -30° (through ±π), not +330°.
        let from = Pose::new(0.0, 0.0, (-170f64).to_radians());
        let dir = 160f64.to_radians();
        let m = drive().turn_and_travel(from, Point::new(3.0 * dir.cos(), 3.0 * dir.sin()), 0.0).unwrap();
        let MotionSegment::Turn { angle, .. } = *m.turn() else { panic!("first segment must be a turn") };
        assert!((angle - (-30f64).to_radians()).abs() < 1e-12);
        assert!((m.turn_duration_s() - (30f64.to_radians() / FRAC_PI_2)).abs() < EPS);
        // Half-way: heading -185° = +175°, wrapped into (-π, π].
        let mid = m.pose_at(0.5 * m.turn_duration_s());
        assert!((mid.theta - 175f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn turn_and_travel_half_turn_goes_positive() {
        let m = drive().turn_and_travel(Pose::new(5.0, 5.0, 0.0), Point::new(1.0, 5.0), 0.0).unwrap();
        let MotionSegment::Turn { angle, .. } = *m.turn() else { panic!("first segment must be a turn") };
        assert!((angle - PI).abs() < EPS);
        assert!((m.turn_duration_s() - 2.0).abs() < EPS);
    }

    #[test]
    fn turn_and_travel_target_on_robot_is_empty() {
        let from = Pose::new(2.0, 3.0, 1.0);
        let m = drive().turn_and_travel(from, Point::new(2.0, 3.0), 7.0).unwrap();
        assert_eq!(m.duration_s(), 0.0);
        assert_eq!(m.rotation_rad(), 0.0);
        assert_eq!(m.end_pose(), from);
        assert_eq!(m.end_s(), 7.0);
    }

    #[test]
    fn turn_and_travel_rejects_non_finite_input() {
        let d = drive();
        assert!(d.turn_and_travel(Pose::new(Real::NAN, 0.0, 0.0), Point::origin(), 0.0).is_err());
        assert!(d.turn_and_travel(Pose::new(0.0, 0.0, 0.0), Point::new(1.0, Real::INFINITY), 0.0).is_err());
        assert!(d.turn_and_travel(Pose::new(0.0, 0.0, 0.0), Point::new(1.0, 1.0), Real::NAN).is_err());
    }

    #[test]
    fn pose_at_clamps_outside_the_motion() {
        let m = drive().turn_and_travel(Pose::new(0.0, 0.0, 0.0), Point::new(4.0, 0.0), 1.0).unwrap();
        assert_eq!(m.pose_at(-5.0), Pose::new(0.0, 0.0, 0.0));
        assert_eq!(m.pose_at(100.0).position(), Point::new(4.0, 0.0));
        assert!((m.pose_at(1.5).x - 2.0).abs() < EPS);
    }

    #[test]
    fn wheel_speeds_round_trip_and_hand_values() {
        let d = DiffDrive::new(0.5, 3.0, 2.0).unwrap();
        let w = d.wheel_speeds(1.0, 2.0);
        assert!((w.left - 1.5).abs() < EPS && (w.right - 0.5).abs() < EPS);
        let (v, omega) = d.body_speeds(w);
        assert!((v - 1.0).abs() < EPS && (omega - 2.0).abs() < EPS);
        let straight = d.wheel_speeds(3.0, 0.0);
        assert_eq!((straight.left, straight.right), (3.0, 3.0));
    }

    #[test]
    fn segment_body_speeds_match_the_drive() {
        let d = drive();
        let m = d.turn_and_travel(Pose::new(0.0, 0.0, 0.0), Point::new(0.0, -8.0), 0.0).unwrap();
        let (v, omega) = m.turn().body_speeds();
        assert!(v == 0.0 && (omega + FRAC_PI_2).abs() < EPS);
        let (v, omega) = m.travel().body_speeds();
        assert!((v - 4.0).abs() < EPS && omega == 0.0);
        let w = d.wheel_speeds(0.0, -FRAC_PI_2);
        assert!((w.left + FRAC_PI_2).abs() < EPS && (w.right - FRAC_PI_2).abs() < EPS);
    }

    #[test]
    fn new_rejects_non_positive_and_nan_parameters() {
        for (w, v, o, field) in [
            (0.0, 1.0, 1.0, "robot.track_width"),
            (1.0, Real::NAN, 1.0, "robot.linear_speed"),
            (1.0, 1.0, -1.0, "robot.angular_speed"),
            (1.0, 1.0, Real::INFINITY, "robot.angular_speed"),
        ] {
            match DiffDrive::new(w, v, o) {
                Err(CoreError::InvalidParameter { name, .. }) => assert_eq!(name, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }
}
