//! The planner tests' plan and exact checker, from the shared fixtures crate.

pub(crate) use indoorsim_testkit::{GridChecker, room_centre, rooms};
