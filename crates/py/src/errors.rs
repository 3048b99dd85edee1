//! Python exceptions of the bindings and the mapping of Rust errors onto them.
//!
//! Bad input raises the built-in `ValueError` (or `FileNotFoundError` for a
//! missing file, once maps are loaded from files); failures of a planner raise
//! [`PlanningError`], a `RuntimeError` subclass, so callers can tell "my input
//! was wrong" from "the planner gave up".

use indoorsim_core::MapError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

pyo3::create_exception!(
    indoorsim,
    PlanningError,
    PyRuntimeError,
    "A planner failed to find a route (budget exhausted, start or goal blocked, ...).\n\n\
     Raised by planning and mission calls; it is a RuntimeError because the input was \
     valid but the search did not succeed."
);

/// Converts a map error into the Python exception a caller expects: every
/// variant known today describes bad input, so it becomes `ValueError` with
/// the error's one-line message (which names the file, field or value).
pub(crate) fn map_error_to_py(err: MapError) -> PyErr {
    PyValueError::new_err(err.to_string())
}
