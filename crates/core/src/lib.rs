#![doc = include_str!("../README.md")]

pub mod error;
pub mod grid;
pub mod math;
pub mod obstacles;

pub use error::{CoreError, MapError};
pub use grid::load::{LoadOptions, MapFormat, load, load_with};
pub use grid::movingai::ScenProblem;
pub use grid::{CellState, GeoReference, Occupancy, OccupancyGrid};
pub use math::{Point, Pose, Real, Vector, wrap_angle};
pub use obstacles::{MoverShape, MoverState};
