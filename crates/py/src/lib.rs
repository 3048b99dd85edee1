//! Python bindings of indoorsim, built by maturin as the private native module
//! `indoorsim._indoorsim`.
//!
//! The public Python API is the typed package `indoorsim` (`python/indoorsim`),
//! which re-exports what this module defines and ships the `.pyi` stubs. Each
//! binding here is a thin wrapper over the Rust crates: conversions and
//! validation at the boundary, the work itself in `indoorsim-core` and
//! `indoorsim-sim`. Grids cross the boundary as numpy arrays indexed
//! `[row, col]` (row-major, `H × W`), the canonical storage of
//! [`indoorsim_sim::OccupancyGrid`], so reading them costs no copy.
//!
//! This crate is a `cdylib` with `test = false`: `cargo test --workspace`
//! never links libpython. Its behaviour is tested from Python
//! (`crates/py/tests`, run by `scripts/test-all`).

mod compare;
mod convert;
mod errors;
mod map;
mod picture;
mod pyplanner;
mod records;
mod run;
mod scenario;

/// The native module `indoorsim._indoorsim`; import `indoorsim` instead.
#[pyo3::pymodule]
mod _indoorsim {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::compare::compare;
    #[pymodule_export]
    use crate::errors::{PlanningError, ScenarioWarning};
    #[pymodule_export]
    use crate::map::{_map_from_pickle, Map, load_map};
    #[pymodule_export]
    use crate::picture::{plot, render};
    #[pymodule_export]
    use crate::records::{load_jsonl, merge, save_jsonl};
    #[pymodule_export]
    use crate::run::{RunResult, bench, plan, planners, run, sense, summarize};
    #[pymodule_export]
    use crate::scenario::{_scenario_from_pickle, PyScenario, load_scenario, scenario, scenarios};

    /// Adds the attributes that are not classes or functions.
    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
