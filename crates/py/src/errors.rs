//! Python exceptions of the bindings and the mapping of Rust errors onto them.
//!
//! Bad input raises the built-in `ValueError` (or `FileNotFoundError` for a
//! missing file, once maps are loaded from files); failures of a planner raise
//! [`PlanningError`], a `RuntimeError` subclass, so callers can tell "my input
//! was wrong" from "the planner gave up".

use std::fmt::Display;

use indoorsim_sim::{MapError, QueryError, SimError, one_line};
use pyo3::exceptions::{PyFileNotFoundError, PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    indoorsim,
    PlanningError,
    PyRuntimeError,
    "A planner failed to find a route (budget exhausted, start or goal blocked, ...).\n\n\
     Raised by planning and mission calls; it is a RuntimeError because the input was \
     valid but the search did not succeed."
);

pyo3::create_exception!(
    indoorsim,
    ScenarioWarning,
    PyUserWarning,
    "A scenario runs, but not as safely as it may look (e.g. a point robot, or planner.range + \
     robot.radius beyond what 1-degree beams resolve): collisions are possible.\n\n\
     Issued with warnings.warn when a scenario is made or changed; the CLI prints the same text."
);

/// A `ValueError` with `message` on one line, control characters escaped
/// ([`one_line`], the CLI's text too): messages echo file names, keys and
/// values the user gave.
pub(crate) fn value_error(message: impl Display) -> PyErr {
    PyValueError::new_err(one_line(&message.to_string()))
}

/// A `FileNotFoundError` with `message` through [`one_line`].
pub(crate) fn file_not_found(message: impl Display) -> PyErr {
    PyFileNotFoundError::new_err(one_line(&message.to_string()))
}

/// Issues each of `scenario`'s warnings as a Python `ScenarioWarning`
/// (through `warnings.warn`, so filters apply; an "error" filter raises).
pub(crate) fn warn_scenario(py: Python<'_>, scenario: &indoorsim_sim::Scenario) -> PyResult<()> {
    let category = py.get_type::<ScenarioWarning>();
    for warning in scenario.warnings() {
        let message = std::ffi::CString::new(warning.to_string()).unwrap_or_default();
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(())
}

/// Converts a map error into the Python exception a caller expects: every
/// variant known today describes bad input, so it becomes `ValueError` with
/// the error's one-line message (which names the file, field or value).
pub(crate) fn map_error_to_py(err: MapError) -> PyErr {
    value_error(err.to_string())
}

/// Converts a simulator error into a Python exception with the CLI's
/// message: a missing map file raises `FileNotFoundError`, an unknown or
/// badly parameterised planner and every scenario problem raise
/// `ValueError`, a failing thread pool raises `RuntimeError`.
pub(crate) fn sim_error_to_py(err: SimError) -> PyErr {
    match err {
        SimError::Map(MapError::NotFound { .. }) => file_not_found(err.to_string()),
        other if !other.is_bad_input() => PyRuntimeError::new_err(one_line(&other.to_string())),
        other => value_error(other.to_string()),
    }
}

/// Converts a planning-query error: a bad radius, a start or goal outside
/// the map or blocked, and a bad planner are the caller's input
/// (`ValueError`, as the CLI's exit code 2).
pub(crate) fn query_error_to_py(err: QueryError) -> PyErr {
    match err {
        QueryError::Sim(sim) => sim_error_to_py(sim),
        other => value_error(other.to_string()),
    }
}

/// Converts a map-loading error: `FileNotFoundError` for a missing file,
/// `ValueError` with the loader's message otherwise.
pub(crate) fn load_error_to_py(err: MapError) -> PyErr {
    match err {
        MapError::NotFound { .. } => file_not_found(err.to_string()),
        other => value_error(other.to_string()),
    }
}
