//! Pure pursuit along a route (SPEC §13 turn-while-travel).
//!
//! Each control step the robot aims at the *carrot*: the point `L` cells
//! (the lookahead) further along the route than the robot's projection onto
//! the segment it follows. With `α` the angle from the heading to the
//! carrot and `ℓ` the distance to it (`= L` except near the goal), the arc
//! through the carrot has curvature `2 sin α / ℓ`, so the yaw rate is
//! `ω = 2v sin α / ℓ`, limited to the drive's angular speed. When
//! `|α| > 90°` the robot turns in place toward the carrot instead. Wheel
//! speeds are constant over a step of `1 / control_hz` seconds, so each step
//! is an exact [`MotionSegment::Arc`] (an in-place turn is an arc with
//! `v = 0`). A step toward the goal as carrot is shortened so that it ends
//! on the goal rather than past it.

use crate::kinematics::{DiffDrive, MotionSegment};
use crate::math::{Point, Pose, Real, wrap_angle};

/// Pure-pursuit parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PurePursuit {
    /// Lookahead `L`, cells (> 0).
    pub lookahead: Real,
    /// Control steps per simulated second (> 0).
    pub control_hz: Real,
}

/// Parameter along segment `a → b` of the point nearest `p`, in `[0, 1]`.
fn projection(a: Point, b: Point, p: Point) -> Real {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 > 0.0 { ((p - a).dot(&d) / len2).clamp(0.0, 1.0) } else { 1.0 }
}

/// Distance from `p` to segment `a → b`.
fn segment_distance(a: Point, b: Point, p: Point) -> Real {
    (a + (b - a) * projection(a, b, p) - p).norm()
}

impl PurePursuit {
    /// The carrot for a robot at `p` following `route` toward `route[next]`
    /// (`1 ≤ next < route.len()`): walking the route from `p`'s projection
    /// onto `route[next − 1] → route[next]`, the point where it leaves the
    /// circle of radius `L` about `p` — or the route's end inside it.
    ///
    /// ```
    /// use indoorsim_core::{Point, kinematics::pursuit::PurePursuit};
    /// let pursuit = PurePursuit { lookahead: 5.0, control_hz: 20.0 };
    /// let route = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 10.0)];
    /// // From (1, 1): the corner (4, 0) is √10 < 5 away; (4, 5) is 5 away on the next segment.
    /// assert_eq!(pursuit.carrot(&route, 1, Point::new(1.0, 1.0)), Point::new(4.0, 5.0));
    /// ```
    pub fn carrot(&self, route: &[Point], next: usize, p: Point) -> Point {
        let (a, b) = (route[next - 1], route[next]);
        let mut from = a + (b - a) * projection(a, b, p);
        for &to in &route[next..] {
            if (to - p).norm() >= self.lookahead {
                // `from` lies within L of p (or is the projection); the carrot
                // is where the segment leaves the circle of radius L about p.
                let d = to - from;
                let f = from - p;
                let (qa, qb, qc) =
                    (d.norm_squared(), 2.0 * f.dot(&d), f.norm_squared() - self.lookahead * self.lookahead);
                let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
                let t = ((-qb + disc.sqrt()) / (2.0 * qa)).clamp(0.0, 1.0);
                return from + d * t;
            }
            from = to;
        }
        from
    }

    /// How many route points from `route[next]` on the robot at `p` has
    /// passed or reached. Passed: the route segment nearest the robot,
    /// among those starting within `2L` of path ahead of its projection, lies
    /// beyond them (so a robot that cut a corner, or a hairpin it cannot
    /// turn into, moves on). Reached: the robot is within `tolerance` of the
    /// point. The goal is only ever reached, never passed.
    pub fn passed(&self, route: &[Point], next: usize, p: Point, tolerance: Real) -> usize {
        let (a, b) = (route[next - 1], route[next]);
        let mut ahead = (b - (a + (b - a) * projection(a, b, p))).norm();
        let mut nearest = (segment_distance(a, b, p), next);
        let mut k = next + 1;
        while k < route.len() && ahead <= 2.0 * self.lookahead {
            let d = segment_distance(route[k - 1], route[k], p);
            if d < nearest.0 {
                nearest = (d, k);
            }
            ahead += (route[k] - route[k - 1]).norm();
            k += 1;
        }
        let mut reached = nearest.1;
        while reached < route.len() && (p - route[reached]).norm() <= tolerance {
            reached += 1;
        }
        reached - next
    }

    /// The next control step from `pose` at simulated time `start_s` toward
    /// `carrot`; `is_goal` shortens a straight-ahead step that would pass
    /// the carrot. A carrot on the robot gives a zero-length step.
    pub fn step(&self, drive: &DiffDrive, pose: Pose, carrot: Point, is_goal: bool, start_s: Real) -> MotionSegment {
        let dt = 1.0 / self.control_hz;
        let offset = carrot - pose.position();
        let distance = offset.norm();
        let (v, w_max) = (drive.linear_speed(), drive.angular_speed());
        if distance == 0.0 {
            return MotionSegment::Arc { start: pose, speed: 0.0, omega: 0.0, start_s, duration_s: 0.0 };
        }
        let alpha = wrap_angle(offset.y.atan2(offset.x) - pose.theta);
        if alpha.abs() > std::f64::consts::FRAC_PI_2 {
            let duration_s = dt.min(alpha.abs() / w_max);
            let omega = w_max * alpha.signum();
            return MotionSegment::Arc { start: pose, speed: 0.0, omega, start_s, duration_s };
        }
        let omega = (2.0 * v * alpha.sin() / distance).clamp(-w_max, w_max);
        // Toward the goal: stop on it (the arc through it is 2ℓ·α/(2 sin α) long).
        let to_carrot = if alpha == 0.0 { distance } else { distance * alpha / alpha.sin() };
        let duration_s = if is_goal { dt.min(to_carrot / v) } else { dt };
        MotionSegment::Arc { start: pose, speed: v, omega, start_s, duration_s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn pursuit() -> PurePursuit {
        PurePursuit { lookahead: 10.0, control_hz: 20.0 }
    }

    #[test]
    fn carrot_walks_the_route_and_stops_at_its_end() {
        let route = [Point::new(0.0, 0.0), Point::new(3.0, 0.0), Point::new(3.0, 4.0)];
        assert_eq!(pursuit().carrot(&route, 1, Point::new(0.0, -1.0)), Point::new(3.0, 4.0));
        let short = PurePursuit { lookahead: 2.0, control_hz: 20.0 };
        let c = short.carrot(&route, 2, Point::new(3.0, 1.0));
        assert!((c - Point::new(3.0, 3.0)).norm() < 1e-12, "{c:?}");
    }

    #[test]
    fn passed_counts_reached_and_cut_corners() {
        let route = [Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(10.0, 10.0), Point::new(0.0, 10.0)];
        let p = pursuit();
        assert_eq!(p.passed(&route, 1, Point::new(5.0, 0.0), 1.0), 0);
        assert_eq!(p.passed(&route, 1, Point::new(9.5, 0.5), 1.0), 1, "within tolerance");
        assert_eq!(p.passed(&route, 1, Point::new(8.0, 5.0), 1.0), 1, "cut the corner, nearer the next segment");
        assert_eq!(p.passed(&route, 3, Point::new(0.5, 10.0), 1.0), 1, "the goal within tolerance");
        assert_eq!(p.passed(&route, 3, Point::new(2.0, 10.0), 1.0), 0, "the goal is never passed, only reached");
    }

    #[test]
    fn step_is_an_arc_through_the_carrot_limited_by_the_drive() {
        let drive = DiffDrive::new(10.0, 20.0, FRAC_PI_2).unwrap();
        let p = pursuit();
        let pose = Pose::new(0.0, 0.0, 0.0);
        // Carrot straight ahead: ω = 0.
        let MotionSegment::Arc { omega, speed, duration_s, .. } =
            p.step(&drive, pose, Point::new(10.0, 0.0), false, 0.0)
        else {
            panic!("an arc")
        };
        assert_eq!((omega, speed, duration_s), (0.0, 20.0, 0.05));
        // Carrot at 30°, 10 away: ω = 2·20·0.5/10 = 2, limited to π/2.
        let c = Point::new(10.0 * 30f64.to_radians().cos(), 10.0 * 30f64.to_radians().sin());
        let MotionSegment::Arc { omega, .. } = p.step(&drive, pose, c, false, 0.0) else { panic!("an arc") };
        assert_eq!(omega, FRAC_PI_2);
        // Carrot behind: turn in place at the angular speed.
        let MotionSegment::Arc { speed, omega, .. } = p.step(&drive, pose, Point::new(-1.0, 1.0), false, 0.0) else {
            panic!("an arc")
        };
        assert_eq!((speed, omega), (0.0, FRAC_PI_2));
        // The goal 0.5 ahead: the step stops on it.
        let s = p.step(&drive, pose, Point::new(0.5, 0.0), true, 3.0);
        assert!((s.end_pose().x - 0.5).abs() < 1e-12 && (s.end_s() - 3.025).abs() < 1e-12);
    }
}
