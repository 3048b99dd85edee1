//! Argument conversion shared by the bindings: points from any length-2
//! sequence or 1-d array, and counts and seeds as Python ints whose range
//! errors are `ValueError`s naming the argument (not `OverflowError`).

use indoorsim_sim::{MAX_RUNS, Point, Real, Shard};
use pyo3::prelude::*;

use crate::errors::value_error;

/// The name of a Python value's type, for messages.
pub(crate) fn type_name(value: &Bound<'_, PyAny>) -> String {
    value.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// `N` numbers from a tuple, list, 1-d numpy array or any other sequence
/// of `N` numbers; `what` names the argument and `shape` what it is in
/// messages (`"a point (x, y)"`).
fn numbers<const N: usize>(what: &str, shape: &str, value: &Bound<'_, PyAny>) -> PyResult<[Real; N]> {
    let wrong = || value_error(format!("{what} must be {shape} of {N} numbers, got {}", describe(value)));
    if value.is_instance_of::<pyo3::types::PyString>() {
        return Err(wrong());
    }
    let items: Vec<Bound<'_, PyAny>> = match value.try_iter() {
        Ok(iter) => iter.collect::<PyResult<_>>().map_err(|_| wrong())?,
        Err(_) => return Err(wrong()),
    };
    if items.len() != N {
        return Err(wrong());
    }
    let mut out = [0.0; N];
    for (slot, item) in out.iter_mut().zip(&items) {
        if item.is_instance_of::<pyo3::types::PyString>() {
            return Err(wrong());
        }
        *slot = item.extract::<Real>().map_err(|_| wrong())?;
    }
    Ok(out)
}

/// A value for messages: its repr, shortened, and its type.
fn describe(value: &Bound<'_, PyAny>) -> String {
    let repr = value.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    let repr =
        if repr.chars().count() > 60 { format!("{}…", repr.chars().take(60).collect::<String>()) } else { repr };
    format!("{repr} ({})", type_name(value))
}

/// A point `(x, y)`, cells, from any length-2 sequence or 1-d array.
pub(crate) fn point(what: &str, value: &Bound<'_, PyAny>) -> PyResult<Point> {
    let [x, y] = numbers::<2>(what, "a point (x, y): a sequence", value)?;
    Ok(Point::new(x, y))
}

/// A pose `(x, y, θ)` from any length-3 sequence or 1-d array.
pub(crate) fn pose(what: &str, value: &Bound<'_, PyAny>) -> PyResult<[Real; 3]> {
    numbers::<3>(what, "a pose (x, y, theta): a sequence", value)
}

/// A Python int in `[min, max]`, else `ValueError` "`what` must be an
/// integer `range`, got `value`" (ints beyond 128 bits are Python's
/// `OverflowError`).
fn int_in(what: &str, value: i128, min: u64, max: u64, range: &str) -> PyResult<u64> {
    match u64::try_from(value) {
        Ok(v) if (min..=max).contains(&v) => Ok(v),
        _ => Err(value_error(format!("{what} must be an integer {range}, got {value}"))),
    }
}

/// A seed: any int in `[0, 2**64 - 1]`.
pub(crate) fn seed(value: i128) -> PyResult<u64> {
    int_in("seed", value, 0, u64::MAX, "in [0, 2**64 - 1]")
}

/// A runs count: a non-negative int (sim refuses one outside `[1,
/// MAX_RUNS]` with its own message); a negative one names the range.
pub(crate) fn runs(value: i128) -> PyResult<u64> {
    int_in("runs", value, 0, u64::MAX, &format!("in [1, {MAX_RUNS}]"))
}

/// A thread count: `None` or an int >= 0 (0 = one per core).
pub(crate) fn threads(value: Option<i128>) -> PyResult<usize> {
    match value {
        None => Ok(0),
        Some(v) => Ok(int_in("threads", v, 0, usize::MAX as u64, ">= 0")? as usize),
    }
}

/// A shard `(k, n)`: ints with `0 <= k < n`.
pub(crate) fn shard((index, count): (i128, i128)) -> PyResult<Shard> {
    let invalid = || value_error(format!("shard must be (k, n) with 0 <= k < n, got ({index}, {count})"));
    let (index, count) = (u64::try_from(index).map_err(|_| invalid())?, u64::try_from(count).map_err(|_| invalid())?);
    Shard::new(index, count).map_err(|_| invalid())
}
