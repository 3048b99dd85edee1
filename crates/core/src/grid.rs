//! The occupancy grid: canonical cell storage, bounds, and the [`Occupancy`]
//! query trait shared by the global map, the local map and its inflated view.

use std::path::PathBuf;

use crate::error::MapError;
use crate::math::{Point, Real};

/// Default upper bound on the number of cells of a loaded map (2^28), so a
/// hostile file cannot make the loader allocate without bound.
pub const DEFAULT_CELL_LIMIT: u64 = 1 << 28;

/// What is known about one cell. The discriminants are the canonical `u8`
/// values stored in [`OccupancyGrid::cells`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum CellState {
    /// Traversable.
    Free = 0,
    /// Occupied by a static obstacle.
    Occupied = 1,
    /// Not known (ROS maps); ground truth treats it as occupied.
    Unknown = 2,
}

impl CellState {
    /// The state stored as `value`; any value other than 0 and 2 is occupied.
    pub fn from_u8(value: u8) -> Self {
        match value {
            0 => CellState::Free,
            2 => CellState::Unknown,
            _ => CellState::Occupied,
        }
    }
}

/// Read access to a grid of blocked/free cells.
///
/// Implemented by the global map, the local map and its inflated view, so the
/// sensor, the traversal code and the collision checkers are generic over it.
/// Coordinates are cell indices; cells outside `width × height` do not exist
/// and callers decide how to treat them (see [`Occupancy::is_blocked_or_outside`]).
pub trait Occupancy {
    /// Number of columns.
    fn width(&self) -> usize;
    /// Number of rows.
    fn height(&self) -> usize;
    /// Whether cell `(col, row)` blocks motion. Panics may occur out of bounds.
    fn is_blocked(&self, col: usize, row: usize) -> bool;

    /// Whether `(col, row)` is a cell of the grid.
    fn contains_cell(&self, col: i64, row: i64) -> bool {
        col >= 0 && row >= 0 && (col as u64) < self.width() as u64 && (row as u64) < self.height() as u64
    }

    /// Like [`Occupancy::is_blocked`], but cells outside the grid count as
    /// blocked (the robot may not leave the map).
    fn is_blocked_or_outside(&self, col: i64, row: i64) -> bool {
        !self.contains_cell(col, row) || self.is_blocked(col as usize, row as usize)
    }

    /// Whether the continuous point `p` (cells) lies inside the map's extent
    /// `[0, width] × [0, height]`.
    fn contains_point(&self, p: Point) -> bool {
        p.x >= 0.0 && p.y >= 0.0 && p.x <= self.width() as Real && p.y <= self.height() as Real
    }
}

/// How a grid maps onto the world in metres (ROS `map_server` convention).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GeoReference {
    /// Metres per cell.
    pub resolution: Real,
    /// World x of the bottom-left corner of the bottom-left cell, metres.
    pub origin_x: Real,
    /// World y of that corner, metres.
    pub origin_y: Real,
    /// World yaw of the map, radians (counter-clockwise).
    pub origin_yaw: Real,
}

impl GeoReference {
    /// Converts a position `(x, y)` in cells and a heading `theta` in our frame
    /// into the ROS world frame of a map `height` cells tall:
    /// `x_m = ox + x·res`, `y_m = oy + (height − y)·res`, `yaw_m = origin_yaw − θ`.
    ///
    /// ```
    /// use indoorsim_core::GeoReference;
    /// let geo = GeoReference { resolution: 0.05, origin_x: -10.0, origin_y: -10.0, origin_yaw: 0.0 };
    /// let (x, y, yaw) = geo.to_metres(0.0, 384.0, 0.0, 384);
    /// assert_eq!((x, y, yaw), (-10.0, -10.0, 0.0));
    /// ```
    pub fn to_metres(&self, x: Real, y: Real, theta: Real, height: usize) -> (Real, Real, Real) {
        (
            self.origin_x + x * self.resolution,
            self.origin_y + (height as Real - y) * self.resolution,
            self.origin_yaw - theta,
        )
    }
}

/// A grid of cells stored as one `u8` per cell ([`CellState`] values),
/// row-major `height × width`, indexed `[row, col]`.
///
/// This is both the ground-truth global map (where unknown counts as
/// blocked) and the storage behind the local map.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    cells: Vec<u8>,
    georef: Option<GeoReference>,
}

impl OccupancyGrid {
    /// An all-free grid of `width × height` cells.
    ///
    /// ```
    /// use indoorsim_core::{Occupancy, OccupancyGrid};
    /// let grid = OccupancyGrid::new_free(3, 2);
    /// assert_eq!(grid.cells().len(), 6);
    /// assert!(!grid.is_blocked(2, 1));
    /// ```
    pub fn new_free(width: usize, height: usize) -> Self {
        Self { width, height, cells: vec![CellState::Free as u8; width * height], georef: None }
    }

    /// Builds a grid from canonical cell values (row-major, `[row, col]`).
    /// Fails if the grid is empty or `cells.len() != width * height`.
    ///
    /// ```
    /// use indoorsim_core::{Occupancy, OccupancyGrid};
    /// let grid = OccupancyGrid::from_cells(2, 1, vec![0, 1]).unwrap();
    /// assert!(grid.is_blocked(1, 0));
    /// assert!(OccupancyGrid::from_cells(2, 2, vec![0]).is_err());
    /// ```
    pub fn from_cells(width: usize, height: usize, cells: Vec<u8>) -> Result<Self, MapError> {
        if width == 0 || height == 0 {
            return Err(MapError::Empty { path: PathBuf::from("<memory>"), width, height });
        }
        if cells.len() != width * height {
            return Err(MapError::Ascii {
                line: 0,
                message: format!("expected {} cells for {width}x{height}, got {}", width * height, cells.len()),
            });
        }
        Ok(Self { width, height, cells, georef: None })
    }

    /// Parses a small ASCII picture: `.` free, `#` or `@` occupied, `?`
    /// unknown. Blank lines are skipped and each line is trimmed, so indented
    /// raw strings work.
    ///
    /// ```
    /// use indoorsim_core::{CellState, OccupancyGrid};
    /// let grid = OccupancyGrid::from_ascii(".#\n?.").unwrap();
    /// assert_eq!(grid.state(1, 0), CellState::Occupied);
    /// assert_eq!(grid.state(0, 1), CellState::Unknown);
    /// assert!(OccupancyGrid::from_ascii(".x").is_err());
    /// ```
    pub fn from_ascii(text: &str) -> Result<Self, MapError> {
        let mut width = 0;
        let mut cells = Vec::new();
        let mut height = 0;
        for (index, line) in text.lines().map(str::trim).filter(|l| !l.is_empty()).enumerate() {
            let line_no = index + 1;
            let count = line.chars().count();
            if height == 0 {
                width = count;
            } else if count != width {
                return Err(MapError::Ascii {
                    line: line_no,
                    message: format!("row has {count} cells, expected {width}"),
                });
            }
            for ch in line.chars() {
                cells.push(match ch {
                    '.' => CellState::Free as u8,
                    '#' | '@' => CellState::Occupied as u8,
                    '?' => CellState::Unknown as u8,
                    other => {
                        return Err(MapError::Ascii {
                            line: line_no,
                            message: format!("unknown cell character {other:?}"),
                        });
                    }
                });
            }
            height += 1;
        }
        Self::from_cells(width, height, cells)
    }

    /// The canonical cell values, row-major `[row, col]`.
    pub fn cells(&self) -> &[u8] {
        &self.cells
    }

    /// Mutable access to the canonical cell values.
    pub fn cells_mut(&mut self) -> &mut [u8] {
        &mut self.cells
    }

    /// The state of cell `(col, row)`.
    pub fn state(&self, col: usize, row: usize) -> CellState {
        CellState::from_u8(self.cells[row * self.width + col])
    }

    /// Sets the state of cell `(col, row)`.
    pub fn set_state(&mut self, col: usize, row: usize, state: CellState) {
        self.cells[row * self.width + col] = state as u8;
    }

    /// The metric reference of the map, when it came with one (ROS maps).
    pub fn georef(&self) -> Option<&GeoReference> {
        self.georef.as_ref()
    }

    /// Attaches a metric reference (used by the ROS loader).
    pub fn with_georef(mut self, georef: GeoReference) -> Self {
        self.georef = Some(georef);
        self
    }

    /// Number of cells in each state: `(free, occupied, unknown)`.
    ///
    /// ```
    /// use indoorsim_core::OccupancyGrid;
    /// assert_eq!(OccupancyGrid::from_ascii("..#?").unwrap().counts(), (2, 1, 1));
    /// ```
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut counts = [0usize; 3];
        for &v in &self.cells {
            counts[CellState::from_u8(v) as usize] += 1;
        }
        (counts[0], counts[1], counts[2])
    }
}

impl Occupancy for OccupancyGrid {
    fn width(&self) -> usize {
        self.width
    }
    fn height(&self) -> usize {
        self.height
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.cells[row * self.width + col] != CellState::Free as u8
    }
}

impl<T: Occupancy + ?Sized> Occupancy for &T {
    fn width(&self) -> usize {
        (**self).width()
    }
    fn height(&self) -> usize {
        (**self).height()
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        (**self).is_blocked(col, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_ascii_ragged_rows_names_the_line() {
        let err = OccupancyGrid::from_ascii("...\n..").unwrap_err();
        assert_eq!(err, MapError::Ascii { line: 2, message: "row has 2 cells, expected 3".into() });
    }

    #[test]
    fn is_blocked_or_outside_outside_is_blocked() {
        let grid = OccupancyGrid::new_free(2, 2);
        assert!(grid.is_blocked_or_outside(-1, 0));
        assert!(grid.is_blocked_or_outside(0, 2));
        assert!(!grid.is_blocked_or_outside(1, 1));
    }

    #[test]
    fn from_ascii_empty_is_an_error() {
        assert!(matches!(OccupancyGrid::from_ascii(""), Err(MapError::Empty { .. })));
    }
}
