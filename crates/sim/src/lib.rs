//! The mission loop, scenarios, metrics and the benchmark runner of indoorsim.

pub mod optimal;

pub use optimal::{OptimalError, OptimalPath, VisibilityGraph, optimal_path, optimal_path_length};
