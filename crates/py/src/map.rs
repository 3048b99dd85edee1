//! `indoorsim.Map`: an occupancy grid owned by Rust, seen from Python as
//! numpy arrays.
//!
//! The pyclass holds an [`OccupancyGrid`] and never mutates it (the class is
//! `frozen`), so [`Map::cells`] can hand out a read-only numpy view of the
//! canonical `u8` storage whose `base` is the `Map` itself: no copy, and the
//! grid lives as long as any view of it.

use indoorsim_sim::{CellState, GeoReference, Occupancy, OccupancyGrid, Real};
use numpy::ndarray::{Array2, ArrayView2};
use numpy::{PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};

use crate::errors::{map_error_to_py, value_error};

/// A 2-d occupancy grid: one `u8` per cell, row-major `H × W`, indexed
/// `[row, col]`, with values 0 free, 1 occupied, 2 unknown.
///
/// Coordinates are continuous cells: origin at the top-left corner, `x` along
/// columns, `y` along rows (down); cell `(c, r)` is the square
/// `[c, c+1] × [r, r+1]`. A map may carry a ROS-style metric reference
/// (`resolution` in metres per cell and `origin`).
#[pyclass(module = "indoorsim", name = "Map", frozen, eq)]
#[derive(Debug, PartialEq)]
pub struct Map {
    grid: OccupancyGrid,
}

impl Map {
    /// Wraps a grid loaded or built on the Rust side.
    pub(crate) fn from_grid(grid: OccupancyGrid) -> Self {
        Self { grid }
    }

    /// The wrapped grid.
    pub(crate) fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }
}

#[pymethods]
impl Map {
    /// Builds a map from a 2-d numpy array indexed ``[row, col]``.
    ///
    /// ``cells`` is either ``bool`` (True = occupied, False = free) or
    /// ``uint8`` with the canonical values 0 free, 1 occupied, 2 unknown (any
    /// other value is rejected). Any memory layout is accepted; the values are
    /// copied, so later changes to ``cells`` do not affect the map.
    ///
    /// ``resolution`` (metres per cell, > 0) and ``origin`` (``(x_m, y_m,
    /// yaw_rad)`` of the bottom-left corner in the ROS world frame, default
    /// ``(0, 0, 0)``) attach a metric reference; ``origin`` needs
    /// ``resolution``.
    ///
    /// Raises ``TypeError`` if ``cells`` is not a numpy array and
    /// ``ValueError`` for a wrong dtype, a number of dimensions other than 2,
    /// an empty shape, an out-of-range cell value, or a non-finite or
    /// non-positive resolution / non-finite origin.
    #[staticmethod]
    #[pyo3(signature = (cells, *, resolution = None, origin = None))]
    fn from_numpy(
        cells: &Bound<'_, PyAny>,
        resolution: Option<f64>,
        origin: Option<(f64, f64, f64)>,
    ) -> PyResult<Self> {
        let georef = georef_from_args(resolution, origin)?;
        // The copy keeps the GIL: `cells` is memory that Python threads may write.
        let (width, height, values) = cells_from_array(cells)?;
        let grid = OccupancyGrid::from_cells(width, height, values).map_err(map_error_to_py)?;
        let grid = match georef {
            Some(georef) => grid.with_georef(georef),
            None => grid,
        };
        Ok(Self { grid })
    }

    /// The canonical cells as a read-only ``uint8[H, W]`` numpy view
    /// (``[row, col]``; 0 free, 1 occupied, 2 unknown).
    ///
    /// No copy is made: the array's ``base`` is this map, which stays alive as
    /// long as the view does. Use ``.copy()`` for a writable array.
    #[getter]
    fn cells<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let map = slf.get();
        let view = ArrayView2::from_shape((map.grid.height(), map.grid.width()), map.grid.cells())
            .map_err(|err| value_error(format!("map cells do not fit the map's shape: {err}")))?;
        // SAFETY: the class is frozen and no method mutates `grid`, so its cell
        // buffer is never written or reallocated while `slf` is alive, and the
        // view holds a reference to `slf` as its base object.
        let array = unsafe { PyArray2::borrow_from_array(&view, slf.clone().into_any()) };
        array.try_readwrite()?.make_nonwriteable();
        Ok(array)
    }

    /// A new ``bool[H, W]`` array (``[row, col]``): True where the cell
    /// blocks motion, i.e. is occupied or unknown (ground truth treats
    /// unknown as occupied).
    #[getter]
    fn blocked<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let blocked: Vec<bool> = self.grid.cells().iter().map(|&v| v != CellState::Free as u8).collect();
        let array = Array2::from_shape_vec((self.grid.height(), self.grid.width()), blocked)
            .map_err(|err| value_error(format!("map cells do not fit the map's shape: {err}")))?;
        Ok(PyArray2::from_owned_array(py, array))
    }

    /// ``(height, width)`` in cells, the numpy shape of ``cells``.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.grid.height(), self.grid.width())
    }

    /// Number of columns (cells along x).
    #[getter]
    fn width(&self) -> usize {
        self.grid.width()
    }

    /// Number of rows (cells along y).
    #[getter]
    fn height(&self) -> usize {
        self.grid.height()
    }

    /// Metres per cell, or ``None`` when the map has no metric reference.
    #[getter]
    fn resolution(&self) -> Option<Real> {
        self.grid.georef().map(|g| g.resolution)
    }

    /// ``(x_m, y_m, yaw_rad)`` of the bottom-left corner of the map in the ROS
    /// world frame, or ``None`` when the map has no metric reference.
    #[getter]
    fn origin(&self) -> Option<(Real, Real, Real)> {
        self.grid.georef().map(|g| (g.origin_x, g.origin_y, g.origin_yaw))
    }

    /// Number of cells in each state, as ``{"free": n, "occupied": n,
    /// "unknown": n}``. Runs without holding the GIL.
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let grid = &self.grid;
        let (free, occupied, unknown) = py.detach(|| grid.counts());
        let dict = PyDict::new(py);
        dict.set_item("free", free)?;
        dict.set_item("occupied", occupied)?;
        dict.set_item("unknown", unknown)?;
        Ok(dict)
    }

    /// Pickles as the cell bytes, the shape and the metric reference (one
    /// copy of the cells each way: about a millisecond for 800 × 600).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = py.import("indoorsim._indoorsim")?.getattr("_map_from_pickle")?;
        let cells = PyBytes::new(py, self.grid.cells());
        let args =
            (cells, self.grid.width(), self.grid.height(), self.resolution(), self.origin()).into_pyobject(py)?;
        Ok((rebuild, args))
    }

    /// ``Map(width=…, height=…, free=…, occupied=…, unknown=…)``, plus the
    /// resolution and origin when the map has them.
    fn __repr__(&self) -> String {
        let (free, occupied, unknown) = self.grid.counts();
        let mut text = format!(
            "Map(width={}, height={}, free={free}, occupied={occupied}, unknown={unknown}",
            self.grid.width(),
            self.grid.height()
        );
        if let Some(g) = self.grid.georef() {
            text.push_str(&format!(
                ", resolution={}, origin=({}, {}, {})",
                py_float(g.resolution),
                py_float(g.origin_x),
                py_float(g.origin_y),
                py_float(g.origin_yaw)
            ));
        }
        text.push(')');
        text
    }
}

/// Formats a float the way Python's `repr` does for the common cases
/// (`1.0`, not `1`).
fn py_float(value: f64) -> String {
    if value.is_finite() && value.fract() == 0.0 { format!("{value:.1}") } else { format!("{value}") }
}

/// Validates `resolution` / `origin` and builds the metric reference.
fn georef_from_args(resolution: Option<f64>, origin: Option<(f64, f64, f64)>) -> PyResult<Option<GeoReference>> {
    let Some(resolution) = resolution else {
        return match origin {
            Some(_) => Err(value_error("origin needs a resolution (metres per cell)")),
            None => Ok(None),
        };
    };
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(value_error(format!("resolution must be > 0 and finite, got {resolution}")));
    }
    let (origin_x, origin_y, origin_yaw) = origin.unwrap_or((0.0, 0.0, 0.0));
    for (name, value) in [("origin x", origin_x), ("origin y", origin_y), ("origin yaw", origin_yaw)] {
        if !value.is_finite() {
            return Err(value_error(format!("{name} must be finite, got {value}")));
        }
    }
    Ok(Some(GeoReference { resolution, origin_x, origin_y, origin_yaw }))
}

/// Copies a 2-d `bool` or `uint8` numpy array into canonical cell values,
/// row-major. Returns `(width, height, cells)`.
fn cells_from_array(cells: &Bound<'_, PyAny>) -> PyResult<(usize, usize, Vec<u8>)> {
    let py = cells.py();
    let array = cells.cast::<PyUntypedArray>().map_err(|_| {
        let type_name = cells.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
        PyTypeError::new_err(format!("cells must be a numpy.ndarray, got {type_name}"))
    })?;
    if array.ndim() != 2 {
        return Err(value_error(format!(
            "cells must be a 2-d array indexed [row, col], got {} dimensions (shape {:?})",
            array.ndim(),
            array.shape()
        )));
    }
    let (height, width) = (array.shape()[0], array.shape()[1]);
    if height == 0 || width == 0 {
        return Err(value_error(format!("cells must not be empty, got shape ({height}, {width})")));
    }
    let dtype = array.dtype();
    let values = if dtype.is_equiv_to(&numpy::dtype::<bool>(py)) {
        let typed: PyReadonlyArray2<'_, bool> = array.extract()?;
        typed.as_array().iter().map(|&b| if b { CellState::Occupied as u8 } else { CellState::Free as u8 }).collect()
    } else if dtype.is_equiv_to(&numpy::dtype::<u8>(py)) {
        let typed: PyReadonlyArray2<'_, u8> = array.extract()?;
        let view = typed.as_array();
        if let Some(((row, col), &value)) = view.indexed_iter().find(|(_, v)| **v > CellState::Unknown as u8) {
            return Err(value_error(format!(
                "cells[{row}, {col}] is {value}; uint8 cells must be 0 (free), 1 (occupied) or 2 (unknown)"
            )));
        }
        view.iter().copied().collect()
    } else {
        return Err(value_error(format!("cells must have dtype bool or uint8, got {dtype}")));
    };
    Ok((width, height, values))
}

/// Loads a map file: an image (PNG, GIF, PGM/PNM, BMP), a ROS map
/// (``.yaml`` + image, with resolution and origin) or a MovingAI ``.map``.
///
/// Raises ``FileNotFoundError`` for a missing file and ``ValueError`` for
/// anything else wrong with it (same messages as the CLI). Runs without the GIL.
#[pyfunction]
pub(crate) fn load_map(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Map> {
    let grid = py.detach(|| indoorsim_sim::load_map(&path)).map_err(crate::errors::load_error_to_py)?;
    Ok(Map::from_grid(grid))
}

/// Rebuilds a pickled map (see `Map.__reduce__`): row-major cell bytes of a
/// `width × height` grid and its optional metric reference, checked as
/// `Map.from_numpy` checks them.
#[pyfunction]
#[pyo3(signature = (cells, width, height, resolution, origin))]
pub(crate) fn _map_from_pickle(
    cells: &[u8],
    width: usize,
    height: usize,
    resolution: Option<f64>,
    origin: Option<(f64, f64, f64)>,
) -> PyResult<Map> {
    let georef = georef_from_args(resolution, origin)?;
    if let Some(value) = cells.iter().find(|&&v| v > CellState::Unknown as u8) {
        return Err(value_error(format!("pickled map cell value {value} is not 0, 1 or 2")));
    }
    let grid = OccupancyGrid::from_cells(width, height, cells.to_vec()).map_err(map_error_to_py)?;
    Ok(Map {
        grid: match georef {
            Some(georef) => grid.with_georef(georef),
            None => grid,
        },
    })
}
