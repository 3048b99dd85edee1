//! Scalar, point and pose types shared by every indoorsim crate.
//!
//! All lengths are in cells, all angles in radians (see the crate docs for
//! the frame).

/// The scalar type of every coordinate, distance and duration.
pub type Real = f64;

/// A position in the map frame, in cells (`x` = column axis, `y` = row axis, down).
pub type Point = nalgebra::Point2<Real>;

/// A displacement in the map frame, in cells.
pub type Vector = nalgebra::Vector2<Real>;

/// A robot pose: position in cells and heading `theta` in radians from `+x`
/// toward `+y`.
///
/// ```
/// use indoorsim_core::Pose;
/// let pose = Pose::new(2.0, 3.0, 0.5);
/// assert_eq!(pose.position().x, 2.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// Column-axis coordinate, cells.
    pub x: Real,
    /// Row-axis coordinate (down), cells.
    pub y: Real,
    /// Heading, radians from `+x` toward `+y`.
    pub theta: Real,
}

impl Pose {
    /// A pose at `(x, y)` cells with heading `theta` radians.
    pub fn new(x: Real, y: Real, theta: Real) -> Self {
        Self { x, y, theta }
    }

    /// The position part of the pose.
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

/// Wraps an angle into `(-π, π]`.
///
/// ```
/// use indoorsim_core::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
/// assert!((wrap_angle(-PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
pub fn wrap_angle(angle: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}
