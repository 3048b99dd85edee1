//! Fixtures shared by indoorsim's tests, benches and examples; a dev-only
//! crate (`publish = false`), never a dependency of a library.
//!
//! - [`floor_plan`]: the one synthetic floor-plan generator (offices with
//!   jittered rooms, doors and furniture, or a regular grid of square rooms),
//!   as plain cells, with seeded free poses.
//! - [`Draws`]: the seeded integer stream the generator draws from, the
//!   SplitMix64 sequence of [`indoorsim_sim::run_seed`].
//! - [`rooms()`]: the regular rooms plan as an [`indoorsim_core::OccupancyGrid`],
//!   [`room_centre`], and [`GridChecker`], an exact disc checker for planner
//!   tests and benches.
//! - [`three_rooms`]: the small floor plan the planner examples print a plan on.
//!
//! `indoorsim-core`'s own unit tests depend on this crate too (a dev-dependency
//! cycle Cargo allows); they see a second copy of the core types, so
//! [`floor_plan`] and [`Draws`] deal in plain numbers and byte vectors only.

mod draws;
pub mod floor_plan;
mod grid_checker;
mod rooms;
pub mod three_rooms;

pub use draws::Draws;
pub use floor_plan::FloorPlan;
pub use grid_checker::GridChecker;
pub use rooms::{room_centre, rooms};
