//! Moving obstacles: their shapes and their state at one instant.
//!
//! A [`MoverState`] is what the sensor and the collision judge see of a
//! moving obstacle at simulated time `t`; it is also what the simulator hands
//! the planners as a tracked obstacle.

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
