//! The ground-truth world: the global occupancy grid plus the moving
//! obstacles. It is used only to produce sensor readings and to judge
//! collisions, never for decisions (SPEC §2).

use crate::grid::{Occupancy, OccupancyGrid};
use crate::math::Real;
use crate::obstacles::{MoverState, MovingObstacle};
use crate::people::People;

/// The ground truth: static map (unknown cells count as blocked) and movers.
///
/// ```
/// use indoorsim_core::{MoverShape, MovingObstacle, OccupancyGrid, PathMode, Point, World};
/// let grid = OccupancyGrid::from_ascii("....\n....").unwrap();
/// let mover = MovingObstacle::new(0, MoverShape::Disc { radius: 0.4 },
///     vec![Point::new(0.5, 0.5), Point::new(3.5, 0.5)], 1.0, PathMode::PingPong).unwrap();
/// let world = World::new(grid, vec![mover]);
/// let mut states = Vec::new();
/// world.movers_at(2.0, &mut states);
/// assert_eq!(states[0].center, Point::new(2.5, 0.5));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    grid: OccupancyGrid,
    movers: Vec<MovingObstacle>,
    people: Option<People>,
}

impl World {
    /// A world made of `grid` and `movers` (reported with their own ids).
    pub fn new(grid: OccupancyGrid, movers: Vec<MovingObstacle>) -> Self {
        Self { grid, movers, people: None }
    }

    /// This world with `people` walking in it (none when `people` is empty).
    pub fn with_people(mut self, people: People) -> Self {
        self.people = (!people.is_empty()).then_some(people);
        self
    }

    /// The people, when there are any. They are a stateful simulation, so
    /// their state at a time lives in a mission's [`crate::people::Crowd`].
    pub fn people(&self) -> Option<&People> {
        self.people.as_ref()
    }

    /// A world without movers.
    pub fn from_grid(grid: OccupancyGrid) -> Self {
        Self::new(grid, Vec::new())
    }

    /// The static ground-truth grid (blocked = occupied or unknown).
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The moving obstacles.
    pub fn movers(&self) -> &[MovingObstacle] {
        &self.movers
    }

    /// Whether there is at least one mover.
    pub fn has_movers(&self) -> bool {
        !self.movers.is_empty()
    }

    /// Fills `out` (cleared first) with every mover's state at simulated time
    /// `t` seconds, in mover order. Reusing `out` avoids allocation per step.
    pub fn movers_at(&self, t: Real, out: &mut Vec<MoverState>) {
        out.clear();
        out.extend(self.movers.iter().map(|m| m.state_at(t)));
    }

    /// A snapshot of the world at time `t`: an [`Occupancy`] in which a cell
    /// is blocked when the static map blocks it or a mover's footprint
    /// touches its closed square. Meant for rendering and tests; the judge
    /// and the sensor treat movers as exact shapes instead.
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MovingObstacle, Occupancy, OccupancyGrid, PathMode, Point, World};
    /// let mover = MovingObstacle::new(0, MoverShape::Disc { radius: 0.3 },
    ///     vec![Point::new(1.5, 0.5)], 0.0, PathMode::Loop).unwrap();
    /// let world = World::new(OccupancyGrid::from_ascii("...#").unwrap(), vec![mover]);
    /// let now = world.at(0.0);
    /// assert!(now.is_blocked(1, 0) && now.is_blocked(3, 0));
    /// assert!(!now.is_blocked(0, 0));
    /// ```
    pub fn at(&self, t: Real) -> WorldAt<'_> {
        let mut movers = Vec::with_capacity(self.movers.len());
        self.movers_at(t, &mut movers);
        WorldAt { grid: &self.grid, movers, time_s: t }
    }
}

/// The world frozen at one simulated time (see [`World::at`]).
#[derive(Debug, Clone)]
pub struct WorldAt<'a> {
    grid: &'a OccupancyGrid,
    movers: Vec<MoverState>,
    time_s: Real,
}

impl WorldAt<'_> {
    /// The movers' states at this time.
    pub fn movers(&self) -> &[MoverState] {
        &self.movers
    }

    /// The simulated time of the snapshot, seconds.
    pub fn time_s(&self) -> Real {
        self.time_s
    }
}

impl Occupancy for WorldAt<'_> {
    fn width(&self) -> usize {
        self.grid.width()
    }
    fn height(&self) -> usize {
        self.grid.height()
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.grid.is_blocked(col, row)
            || self.movers.iter().any(|m| m.shape.touches_cell(m.center, col as i64, row as i64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Point;
    use crate::obstacles::{MoverShape, PathMode};

    #[test]
    fn movers_at_clears_and_orders_by_mover() {
        let a =
            MovingObstacle::new(3, MoverShape::Disc { radius: 0.5 }, vec![Point::new(1.0, 1.0)], 0.0, PathMode::Loop)
                .unwrap();
        let b = MovingObstacle::new(
            9,
            MoverShape::Box { half_width: 0.5, half_height: 0.5 },
            vec![Point::new(0.0, 1.0), Point::new(0.0, 3.0)],
            1.0,
            PathMode::Loop,
        )
        .unwrap();
        let world = World::new(OccupancyGrid::new_free(5, 5), vec![a, b]);
        let mut out = vec![world.movers()[0].state_at(0.0); 5];
        world.movers_at(1.0, &mut out);
        assert_eq!(out.len(), 2);
        assert_eq!((out[0].id, out[1].id), (3, 9));
        assert_eq!(out[1].center, Point::new(0.0, 2.0));
        assert!(world.has_movers());
        assert!(!World::from_grid(OccupancyGrid::new_free(1, 1)).has_movers());
    }

    #[test]
    fn at_rasterises_movers_on_closed_squares() {
        let b = MovingObstacle::new(
            0,
            MoverShape::Box { half_width: 0.5, half_height: 0.5 },
            vec![Point::new(1.0, 1.0), Point::new(3.0, 1.0)],
            1.0,
            PathMode::PingPong,
        )
        .unwrap();
        let world = World::new(OccupancyGrid::new_free(5, 3), vec![b]);
        // At t = 0 the box covers [0.5, 1.5]², touching cells 0..=1 in both axes.
        let now = world.at(0.0);
        let blocked: Vec<(usize, usize)> =
            (0..3).flat_map(|r| (0..5).map(move |c| (c, r))).filter(|&(c, r)| now.is_blocked(c, r)).collect();
        assert_eq!(blocked, vec![(0, 0), (1, 0), (0, 1), (1, 1)]);
        // At t = 0.5 it covers [1.0, 2.0] in x: columns 0 (touching x = 1), 1 and 2 (touching x = 2).
        let later = world.at(0.5);
        assert!(later.is_blocked(0, 0) && later.is_blocked(2, 1) && !later.is_blocked(3, 1));
        assert_eq!(later.time_s(), 0.5);
    }
}
