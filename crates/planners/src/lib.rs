//! Sampling-based planners of indoorsim (RRT family) and the collision
//! checking they plan with. Planners never read map cells directly.

pub mod collision;
