//! Typed errors of the collision checkers' constructors and updates.

/// Why a collision checker could not be built or updated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A numeric parameter is out of its range (negative, NaN, infinite, …).
    #[error("{name} must be {expected}, got {value}")]
    InvalidParameter {
        /// The parameter's name (`robot_radius`, `safety_margin`, …).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The valid range in words.
        expected: &'static str,
    },
    /// The raw and inflated grids given to one checker differ in size.
    #[error("inflated grid is {inflated_width}x{inflated_height} cells, raw grid is {raw_width}x{raw_height}")]
    SizeMismatch {
        /// Raw grid width, cells.
        raw_width: usize,
        /// Raw grid height, cells.
        raw_height: usize,
        /// Inflated grid width, cells.
        inflated_width: usize,
        /// Inflated grid height, cells.
        inflated_height: usize,
    },
    /// A tracked mover has a non-finite position or velocity, or a bad radius.
    #[error("tracked mover {index}: {field} must be {expected}, got {value}")]
    InvalidMover {
        /// Index of the mover in the list given.
        index: usize,
        /// The field at fault (`center`, `velocity`, `radius`).
        field: &'static str,
        /// The offending value (the first bad component).
        value: f64,
        /// The valid range in words.
        expected: &'static str,
    },
    /// A checker name that [`crate::collision::CheckerKind::from_name`] does not know.
    #[error("unknown collision checker {name:?} (expected one of: parry, grid-dda, parry-generic)")]
    UnknownChecker {
        /// The name given.
        name: String,
    },
}

/// Checks that `value` is finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, CollisionError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CollisionError::InvalidParameter { name, value, expected: ">= 0 and finite" })
    }
}
