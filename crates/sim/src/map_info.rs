//! What `indoorsim map info` reports about a map file: size, ROS
//! georeference and cell counts by state.

use indoorsim_core::{Occupancy, OccupancyGrid, Real};
use serde::Serialize;

/// A map's size, georeference and cell counts.
///
/// ```
/// use indoorsim_sim::{MapInfo, OccupancyGrid};
/// let grid = OccupancyGrid::from_ascii("..#\n.?.").unwrap();
/// let info = MapInfo::of("m.txt", &grid);
/// assert_eq!((info.width, info.height, info.free, info.occupied, info.unknown), (3, 2, 4, 1, 1));
/// assert_eq!(info.resolution, None);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapInfo {
    /// The map file as given.
    pub file: String,
    /// Width, cells.
    pub width: usize,
    /// Height, cells.
    pub height: usize,
    /// Metres per cell, for ROS maps.
    pub resolution: Option<Real>,
    /// ROS origin `[x_m, y_m, yaw_rad]` of the lower-left corner, for ROS maps.
    pub origin: Option<[Real; 3]>,
    /// Occupied cells.
    pub occupied: usize,
    /// Free cells.
    pub free: usize,
    /// Unknown cells.
    pub unknown: usize,
}

impl MapInfo {
    /// The report of `grid`, loaded from `file`.
    pub fn of(file: impl Into<String>, grid: &OccupancyGrid) -> Self {
        let (free, occupied, unknown) = grid.counts();
        let georef = grid.georef();
        Self {
            file: file.into(),
            width: grid.width(),
            height: grid.height(),
            resolution: georef.map(|g| g.resolution),
            origin: georef.map(|g| [g.origin_x, g.origin_y, g.origin_yaw]),
            occupied,
            free,
            unknown,
        }
    }
}
