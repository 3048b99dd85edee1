#![doc = include_str!("../README.md")]

pub mod error;
pub mod grid;
pub mod math;
pub mod obstacles;
pub mod sensor;
pub mod traverse;

pub use error::{CoreError, MapError};
pub use grid::{CellState, GeoReference, Occupancy, OccupancyGrid};
pub use math::{Point, Pose, Real, Vector, wrap_angle};
pub use obstacles::{MoverShape, MoverState};
