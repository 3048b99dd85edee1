//! The regular rooms plan ([`FloorPlan::rooms`]) as a grid, and where its
//! rooms are.

use indoorsim_core::{OccupancyGrid, Point, Real};

use crate::FloorPlan;

/// [`FloorPlan::rooms`] as an [`OccupancyGrid`]: `cols × rows` square rooms
/// of `room` cells with a `door`-cell door in every wall between neighbours.
///
/// ```
/// use indoorsim_core::Occupancy;
/// let grid = indoorsim_testkit::rooms(2, 1, 30, 4, 3);
/// let centre = indoorsim_testkit::room_centre(1, 0, 30);
/// assert!(!grid.is_blocked(centre.x as usize, centre.y as usize));
/// ```
pub fn rooms(cols: usize, rows: usize, room: usize, door: usize, seed: u64) -> OccupancyGrid {
    let plan = FloorPlan::rooms(cols, rows, room, door, seed);
    OccupancyGrid::from_cells(plan.width, plan.height, plan.cells).expect("a generated plan has valid cells")
}

/// Centre of room `(i, j)` of a [`rooms`] grid with rooms of `room` cells:
/// `(i·room + room/2 + 0.5, j·room + room/2 + 0.5)`, a cell centre.
pub fn room_centre(i: usize, j: usize, room: usize) -> Point {
    Point::new((i * room + room / 2) as Real + 0.5, (j * room + room / 2) as Real + 0.5)
}
