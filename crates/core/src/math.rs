//! Scalar, point and pose types shared by every indoorsim crate.
//!
//! All lengths are in cells, all angles in radians (see the crate docs for
//! the frame).

/// The scalar type of every coordinate, distance and duration.
pub type Real = f64;

/// A position in the map frame, in cells (`x` = column axis, `y` = row axis, down).
pub type Point = nalgebra::Point2<Real>;

/// One draw of N(0, 1) by the Box–Muller transform from two uniforms: the
/// one Gaussian of the sensor and actuator noise models, so both draw the
/// same way from their streams.
pub(crate) fn standard_normal(rng: &mut dyn rand::Rng) -> Real {
    use rand::RngExt as _;
    // 1 − u lies in (0, 1], so the logarithm is finite.
    let u = 1.0 - rng.random::<Real>();
    let v: Real = rng.random();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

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

/// A number as messages print it: the shortest exact decimal between
/// 0.001 and 10⁶, scientific notation outside (so `1e300` is not a
/// 301-digit line, issue 13).
///
/// ```
/// use indoorsim_core::Compact;
/// assert_eq!(Compact(20.0).to_string(), "20");
/// assert_eq!(Compact(0.05).to_string(), "0.05");
/// assert_eq!(Compact(1e300).to_string(), "1e300");
/// assert_eq!(Compact(-2.5e-300).to_string(), "-2.5e-300");
/// assert_eq!(Compact(f64::INFINITY).to_string(), "inf");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub Real);

impl Compact {
    /// [`Compact`] of `*v` (for error attributes that see fields by reference).
    pub fn of(v: &Real) -> Self {
        Self(*v)
    }
}

impl std::fmt::Display for Compact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if v.is_finite() && v != 0.0 && !(1e-3..1e6).contains(&magnitude) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// `text` with every number of more than 17 digits written as [`Compact`]
/// does (`1e300` instead of 301 digits), for messages that quote input.
///
/// ```
/// let long = format!("got `1{}.0`, expected i64", "0".repeat(300));
/// assert_eq!(indoorsim_core::compact_numbers_in(&long), "got `1e300`, expected i64");
/// assert_eq!(indoorsim_core::compact_numbers_in("line 12: 0.05"), "line 12: 0.05");
/// ```
pub fn compact_numbers_in(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let number = &rest[start..];
        let mut end = number.find(|c: char| !c.is_ascii_digit()).unwrap_or(number.len());
        if number[end..].starts_with('.') {
            let fraction = &number[end + 1..];
            end += 1 + fraction.find(|c: char| !c.is_ascii_digit()).unwrap_or(fraction.len());
        }
        let digits = number[..end].bytes().filter(u8::is_ascii_digit).count();
        match number[..end].parse::<Real>() {
            Ok(v) if digits > 17 => out.push_str(&Compact(v).to_string()),
            _ => out.push_str(&number[..end]),
        }
        rest = &number[end..];
    }
    out.push_str(rest);
    out
}
