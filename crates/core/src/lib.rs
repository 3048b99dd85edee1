#![doc = include_str!("../README.md")]

pub mod collision_judge;
pub mod error;
pub mod grid;
pub mod inflation;
pub mod input;
pub mod kinematics;
pub mod local_map;
pub mod math;
pub mod obstacles;
pub mod people;
pub mod sensor;
pub mod traverse;
pub mod world;

pub use collision_judge::{
    Collision, CollisionJudge, CollisionKind, CollisionWith, first_mover_contact, first_static_contact,
};
pub use error::{CoreError, MapError};
pub use grid::load::{LoadOptions, MapFormat, load, load_with};
pub use grid::movingai::ScenProblem;
pub use grid::{CellState, GeoReference, Occupancy, OccupancyGrid};
pub use kinematics::{DiffDrive, MotionSegment, TurnAndTravel, WheelSpeeds};
pub use local_map::{LocalMap, LocalMapModel, LocalMapUpdate, UnknownCells};
pub use math::{Compact, Point, Pose, Real, Vector, compact_numbers_in, wrap_angle};
pub use obstacles::{MoverShape, MoverState, MovingObstacle, PathMode};
pub use sensor::{Hit, HitKind, RangeSensor, Scan, SensorModel};
pub use world::{World, WorldAt};
