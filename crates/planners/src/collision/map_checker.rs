//! The checker a mission builds from its local map: the static map checker
//! (grid traversal over the inflated grid, or parry over the raw grid) plus
//! the tracked movers, updated incrementally after each sensing step.
//!
//! **Default: [`CheckerKind::GridDda`]**, for missions. On a full floor plan
//! (`cargo bench --bench collision`, 1000 random 50-cell segments) the parry
//! BVH walk answers faster (about 0.5–0.7 µs against 0.8–1.3 µs per segment)
//! and is exact, while the grid walk falsely blocks 2.4 % of the free
//! segments at radius 3. But planning happens on a *partial* map: an exact
//! checker lets a route graze a seen cell by a hair and clip the unseen
//! corner beside it (scenario A: 8 of 400 missions collided with `parry`,
//! none with `grid-dda`), and the grid walk's cell-granular margin prevents
//! that. Its incremental update is also cheaper. Exact-footprint queries
//! ([`CollisionChecker::segment_free_exact`], used for a start inside a
//! fresh inflation margin, SPEC §12) are rare: with the grid walk they go to
//! a [`BruteForceChecker`] over a copy of the raw cells (cost proportional to
//! the query's bounding box, nothing to maintain but one byte per new cell),
//! with a parry kind to the parry checker itself. Keeping a parry BVH beside
//! the grid only for those queries cost a third of a mission's CPU time.

use indoorsim_core::inflation::inflate_grid;
use indoorsim_core::{LocalMap, Occupancy, OccupancyGrid, Point, Real};

use crate::collision::error::CollisionError;
use crate::collision::{
    BruteForceChecker, CollisionChecker, GridCells, GridDda, MoverChecker, ParryChecker, ParryQuery, TrackedMover,
};

/// Which static map checker a [`MapChecker`] plans with, selectable by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CheckerKind {
    /// [`GridDda`] over the inflated grid (`grid-dda`, the default):
    /// conservative at `r > 0`, cheapest to update.
    #[default]
    GridDda,
    /// [`ParryChecker`] walking the BVH over raw rectangles (`parry`):
    /// exact and the fastest query on the measured plan.
    Parry,
    /// [`ParryChecker`] with parry's generic compound queries
    /// (`parry-generic`): for comparison.
    ParryGeneric,
}

impl CheckerKind {
    /// Every kind, default first.
    pub const ALL: [CheckerKind; 3] = [CheckerKind::GridDda, CheckerKind::Parry, CheckerKind::ParryGeneric];

    /// The kind called `name` (`grid-dda`, `parry`, `parry-generic`).
    ///
    /// ```
    /// use indoorsim_planners::collision::CheckerKind;
    /// assert_eq!(CheckerKind::from_name("parry").unwrap(), CheckerKind::Parry);
    /// assert!(CheckerKind::from_name("octree").is_err());
    /// ```
    pub fn from_name(name: &str) -> Result<Self, CollisionError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| CollisionError::UnknownChecker { name: name.to_owned() })
    }

    /// The kebab-case name of the kind.
    pub fn name(self) -> &'static str {
        match self {
            CheckerKind::GridDda => "grid-dda",
            CheckerKind::Parry => "parry",
            CheckerKind::ParryGeneric => "parry-generic",
        }
    }
}

/// The static part of a [`MapChecker`]: the planning checker of the chosen
/// kind and an exact checker over the raw cells for exact-footprint queries.
#[derive(Debug, Clone)]
pub struct StaticMapChecker {
    kind: CheckerKind,
    planning: Planning,
}

/// The checkers behind a [`StaticMapChecker`].
#[derive(Debug, Clone)]
enum Planning {
    /// The grid walk plans; exact queries scan the raw cells near them.
    Grid { grid: GridDda, exact: BruteForceChecker },
    /// The parry checker plans and answers exact queries.
    Parry(ParryChecker),
}

impl StaticMapChecker {
    /// Builds the checker of `kind` for a disc robot of `robot_radius` cells
    /// from the local map's `raw` grid and its `inflated` view (inflated by
    /// the same radius). Fails on a bad radius or grids of different sizes.
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// use indoorsim_planners::collision::{inflate_grid, CheckerKind, CollisionChecker, StaticMapChecker};
    /// let raw = OccupancyGrid::from_ascii("......\n..#...\n......\n......").unwrap();
    /// let checker = StaticMapChecker::new(&raw, &inflate_grid(&raw, 1.0), 1.0, CheckerKind::GridDda).unwrap();
    /// assert!(!checker.is_free(Point::new(2.5, 2.9)));
    /// assert!(checker.is_free_exact(Point::new(4.2, 2.5)));
    /// ```
    pub fn new(
        raw: &impl Occupancy,
        inflated: &impl Occupancy,
        robot_radius: Real,
        kind: CheckerKind,
    ) -> Result<Self, CollisionError> {
        if (raw.width(), raw.height()) != (inflated.width(), inflated.height()) {
            return Err(CollisionError::SizeMismatch {
                raw_width: raw.width(),
                raw_height: raw.height(),
                inflated_width: inflated.width(),
                inflated_height: inflated.height(),
            });
        }
        let planning = match kind {
            CheckerKind::GridDda => {
                let grid = GridDda::new(inflated, robot_radius)?;
                // Radius 0 inflates nothing: a copy of the raw blocked cells.
                Planning::Grid { grid, exact: BruteForceChecker::new(inflate_grid(raw, 0.0), robot_radius) }
            }
            CheckerKind::Parry => Planning::Parry(ParryChecker::with_query(raw, robot_radius, ParryQuery::BvhWalk)?),
            CheckerKind::ParryGeneric => {
                Planning::Parry(ParryChecker::with_query(raw, robot_radius, ParryQuery::Generic)?)
            }
        };
        Ok(Self { kind, planning })
    }

    /// The checker of `kind` over an all-free `width × height` map (a
    /// mission's local map before its first scan) for a disc robot of
    /// `robot_radius` cells. The same as [`StaticMapChecker::new`] on free
    /// grids, without reading any cells on the default kind.
    pub fn empty(width: usize, height: usize, robot_radius: Real, kind: CheckerKind) -> Result<Self, CollisionError> {
        match kind {
            CheckerKind::GridDda => {
                let grid = GridDda::empty(width, height, robot_radius)?;
                let exact = BruteForceChecker::new(OccupancyGrid::new_free(width, height), robot_radius);
                Ok(Self { kind, planning: Planning::Grid { grid, exact } })
            }
            CheckerKind::Parry | CheckerKind::ParryGeneric => {
                let free = OccupancyGrid::new_free(width, height);
                Self::new(&free, &free, robot_radius, kind)
            }
        }
    }

    /// The kind planned with.
    pub fn kind(&self) -> CheckerKind {
        self.kind
    }

    /// Incremental update after a sensing step: `new_raw_cells` became
    /// occupied in the raw grid and `newly_inflated` in the inflated view
    /// (the local map reports both: `changed_raw`, `changed_inflated`). The
    /// grid checker marks the newly inflated cells, so the local map's
    /// inflation rule is the one planned with, and the exact checker's copy
    /// marks the raw ones; the parry checker inserts the raw cells as
    /// rectangles. (The local map only accumulates; after cells become free
    /// again, rebuild with [`StaticMapChecker::new`].)
    pub fn update(&mut self, new_raw_cells: &[(usize, usize)], newly_inflated: &[(usize, usize)]) {
        match &mut self.planning {
            Planning::Grid { grid, exact } => {
                grid.mark_blocked(newly_inflated);
                exact.mark_occupied(new_raw_cells);
            }
            Planning::Parry(parry) => parry.mark_occupied(new_raw_cells),
        }
    }

    /// Incremental update in both directions, for a log-odds local map
    /// whose cells can become free again: each cell of `changed_raw` takes
    /// its state in `raw`, each of `changed_inflated` its state in
    /// `inflated` (the local map lists both after each update:
    /// [`LocalMap::changed_raw`](indoorsim_core::LocalMap::changed_raw),
    /// [`LocalMap::changed_inflated`](indoorsim_core::LocalMap::changed_inflated)).
    /// The grid checker records the changes for grid planners; a parry
    /// checker re-merges its rectangles when a cell was freed.
    pub fn sync(
        &mut self,
        raw: &impl Occupancy,
        changed_raw: &[(usize, usize)],
        inflated: &impl Occupancy,
        changed_inflated: &[(usize, usize)],
    ) {
        match &mut self.planning {
            Planning::Grid { grid, exact } => {
                grid.sync_cells(changed_inflated, inflated);
                exact.sync_cells(changed_raw, raw);
            }
            Planning::Parry(parry) => parry.sync_cells(changed_raw, raw),
        }
    }
}

impl CollisionChecker for StaticMapChecker {
    fn is_free(&self, p: Point) -> bool {
        match &self.planning {
            Planning::Grid { grid, .. } => grid.is_free(p),
            Planning::Parry(parry) => parry.is_free(p),
        }
    }

    fn resolution(&self) -> Real {
        1.0
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        match &self.planning {
            Planning::Grid { grid, .. } => grid.segment_free(a, b),
            Planning::Parry(parry) => parry.segment_free(a, b),
        }
    }

    fn segment_free_exact(&self, a: Point, b: Point) -> bool {
        match &self.planning {
            Planning::Grid { exact, .. } => exact.segment_free(a, b),
            Planning::Parry(parry) => parry.segment_free(a, b),
        }
    }

    fn is_free_exact(&self, p: Point) -> bool {
        match &self.planning {
            Planning::Grid { exact, .. } => exact.is_free(p),
            Planning::Parry(parry) => parry.is_free(p),
        }
    }

    /// The grid walk's inflated cells (the `grid-dda` kind); the parry kinds
    /// plan on raw rectangles and offer none.
    fn grid_cells(&self) -> Option<&dyn GridCells> {
        match &self.planning {
            Planning::Grid { grid, .. } => Some(grid),
            Planning::Parry(_) => None,
        }
    }
}

/// The checker the mission hands its planners: the local map's static
/// checker plus the tracked movers (static discs for untimed queries,
/// predicted for [`crate::collision::TimedChecker`]).
pub type MapChecker = MoverChecker<StaticMapChecker>;

impl MoverChecker<StaticMapChecker> {
    /// Builds the mission's checker from the local map's `raw` and
    /// `inflated` grids, the robot radius (cells), the checker kind and the
    /// movers tracked at `t_observed` (seconds). The safety margin around
    /// movers is 0; see [`MoverChecker::new`] for another.
    ///
    /// ```
    /// use indoorsim_core::{LocalMap, Point, Vector};
    /// use indoorsim_planners::collision::{CheckerKind, CollisionChecker, MapChecker, TrackedMover};
    /// let mut local = LocalMap::new(30, 30, 1.0).unwrap();
    /// let person = TrackedMover { center: Point::new(15.0, 15.0), velocity: Vector::zeros(), radius: 1.0 };
    /// let mut checker =
    ///     MapChecker::from_local_map(local.raw(), local.inflated(), 1.0, CheckerKind::GridDda, vec![person], 0.0).unwrap();
    /// assert!(!checker.segment_free(Point::new(5.0, 15.0), Point::new(25.0, 15.0)));
    /// assert!(checker.segment_free(Point::new(5.0, 5.0), Point::new(25.0, 5.0)));
    /// // The sensor saw a wall cell at (15, 5): update incrementally.
    /// local.insert_hits([(15, 5)]);
    /// checker.update_map(local.changed_raw(), local.changed_inflated());
    /// assert!(!checker.segment_free(Point::new(5.0, 5.0), Point::new(25.0, 5.0)));
    /// ```
    pub fn from_local_map(
        raw: &impl Occupancy,
        inflated: &impl Occupancy,
        robot_radius: Real,
        kind: CheckerKind,
        movers: Vec<TrackedMover>,
        t_observed: Real,
    ) -> Result<Self, CollisionError> {
        let map = StaticMapChecker::new(raw, inflated, robot_radius, kind)?;
        MoverChecker::new(map, robot_radius, 0.0, movers, t_observed)
    }

    /// The mission's checker before its first scan: an all-free
    /// `width × height` local map (see [`StaticMapChecker::empty`]), no movers.
    pub fn for_empty_map(
        width: usize,
        height: usize,
        robot_radius: Real,
        kind: CheckerKind,
    ) -> Result<Self, CollisionError> {
        let map = StaticMapChecker::empty(width, height, robot_radius, kind)?;
        MoverChecker::new(map, robot_radius, 0.0, Vec::new(), 0.0)
    }

    /// Incremental map update (see [`StaticMapChecker::update`]).
    pub fn update_map(&mut self, new_raw_cells: &[(usize, usize)], newly_inflated: &[(usize, usize)]) {
        self.map_mut().update(new_raw_cells, newly_inflated);
    }

    /// Incremental update in both directions from the last update of
    /// `local` (see [`StaticMapChecker::sync`]): the path for a log-odds
    /// local map, whose cells can become free again.
    pub fn sync_map(&mut self, local: &LocalMap) {
        self.map_mut().sync(local.raw(), local.changed_raw(), local.inflated(), local.changed_inflated());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BruteForceChecker, inflate_grid};
    use indoorsim_core::{LocalMap, OccupancyGrid};

    fn rooms() -> OccupancyGrid {
        OccupancyGrid::from_ascii(
            "####################
             #........#.........#
             #........#.........#
             #..................#
             #........#....##...#
             ##########.........#
             #..................#
             ####################",
        )
        .unwrap()
    }

    #[test]
    fn every_kind_agrees_with_the_reference_on_a_sweep() {
        let raw = rooms();
        for radius in [0.0, 0.5, 1.0] {
            let inflated = inflate_grid(&raw, radius);
            let reference = BruteForceChecker::new(raw.clone(), radius);
            for kind in CheckerKind::ALL {
                let checker = StaticMapChecker::new(&raw, &inflated, radius, kind).unwrap();
                for (i, j) in (0..40).flat_map(|i| (0..40).map(move |j| (i, j))) {
                    let a = Point::new(1.0 + (i % 10) as Real * 1.8, 1.0 + (i / 10) as Real * 1.5);
                    let b = Point::new(1.0 + (j % 10) as Real * 1.8, 1.0 + (j / 10) as Real * 1.5);
                    let exact = reference.segment_free(a, b);
                    assert_eq!(checker.segment_free_exact(a, b), exact, "{kind:?} r {radius} {a:?} {b:?}");
                    if kind == CheckerKind::GridDda && radius > 0.0 {
                        assert!(!checker.segment_free(a, b) || exact, "grid optimistic at {a:?} {b:?}");
                    } else if kind != CheckerKind::ParryGeneric {
                        assert_eq!(checker.segment_free(a, b), exact, "{kind:?} r {radius} {a:?} {b:?}");
                    }
                }
            }
        }
    }

    /// The cells of `rooms()` in two sensing batches (left half, then the rest).
    fn two_scans() -> [Vec<(usize, usize)>; 2] {
        let full = rooms();
        let blocked: Vec<(usize, usize)> =
            (0..20).flat_map(|c| (0..8).map(move |r| (c, r))).filter(|&(c, r)| full.is_blocked(c, r)).collect();
        let (left, right) = blocked.into_iter().partition(|&(c, _)| c < 10);
        [left, right]
    }

    fn assert_same_answers(checker: &MapChecker, reference: &MapChecker, what: &str) {
        for i in 0..200 {
            let a = Point::new(0.5 + (i % 19) as Real, 0.5 + (i % 7) as Real);
            let b = Point::new(19.5 - (i % 13) as Real, 7.5 - (i % 5) as Real);
            assert_eq!(checker.segment_free(a, b), reference.segment_free(a, b), "{what} {a:?} {b:?}");
            assert_eq!(checker.segment_free_exact(a, b), reference.segment_free_exact(a, b), "{what} {a:?} {b:?}");
            assert_eq!(checker.is_free_exact(a), reference.is_free_exact(a), "{what} {a:?}");
        }
    }

    #[test]
    fn empty_map_checker_matches_a_build_from_free_grids() {
        let free = OccupancyGrid::new_free(20, 8);
        for kind in CheckerKind::ALL {
            let empty = MapChecker::for_empty_map(20, 8, 1.0, kind).unwrap();
            let built = MapChecker::from_local_map(&free, &free, 1.0, kind, vec![], 0.0).unwrap();
            assert_same_answers(&empty, &built, kind.name());
        }
        assert!(MapChecker::for_empty_map(20, 8, -1.0, CheckerKind::GridDda).is_err());
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let err = StaticMapChecker::new(&rooms(), &OccupancyGrid::new_free(3, 3), 0.0, CheckerKind::Parry).unwrap_err();
        assert_eq!(err.to_string(), "inflated grid is 3x3 cells, raw grid is 20x8");
    }

    #[test]
    fn names_round_trip() {
        for kind in CheckerKind::ALL {
            assert_eq!(CheckerKind::from_name(kind.name()).unwrap(), kind);
        }
        assert_eq!(CheckerKind::default(), CheckerKind::GridDda);
        assert_eq!(
            CheckerKind::from_name("grid").unwrap_err().to_string(),
            "unknown collision checker \"grid\" (expected one of: parry, grid-dda, parry-generic)"
        );
    }

    #[test]
    fn sync_from_a_log_odds_map_matches_a_fresh_build() {
        use indoorsim_core::Pose;
        use indoorsim_core::local_map::{LocalMapModel, UnknownCells};
        use indoorsim_core::sensor::{RangeSensor, Scan, SensorModel, SensorNoise};
        use rand::SeedableRng;
        let world = rooms();
        let sensor = RangeSensor::new(&world, 30.0, SensorModel::Beams).unwrap();
        // Phantoms (false hits) appear and are carved away again.
        let noise = SensorNoise::new(0.7, 0.05, 0.2).unwrap();
        let poses = [(2.5, 2.5), (5.5, 3.5), (12.5, 2.5), (15.5, 6.5), (3.5, 6.5), (12.5, 2.5), (2.5, 2.5)];
        let mut scan = Scan::new();
        for kind in CheckerKind::ALL {
            for radius in [0.0, 1.0] {
                for unknown in [UnknownCells::Free, UnknownCells::Blocked] {
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
                    let mut local = LocalMap::with_model(20, 8, radius, LocalMapModel::LogOdds { unknown }).unwrap();
                    let mut checker = MapChecker::for_empty_map(20, 8, radius, kind).unwrap();
                    let mut freed = 0;
                    for (x, y) in poses {
                        sensor.sweep(Pose::new(x, y, 0.3), &[], &mut scan);
                        noise.apply(&mut scan, 20, 8, &mut rng);
                        freed += local.update(&scan).freed;
                        checker.sync_map(&local);
                        let fresh =
                            MapChecker::from_local_map(local.raw(), local.inflated(), radius, kind, vec![], 0.0)
                                .unwrap();
                        assert_same_answers(&checker, &fresh, kind.name());
                    }
                    assert!(freed > 0, "{kind:?} r {radius} {unknown:?}: nothing was freed");
                }
            }
        }
    }

    #[test]
    fn updates_from_the_local_map_match_a_fresh_build() {
        for kind in CheckerKind::ALL {
            for radius in [0.0, 1.0, 2.5] {
                let mut local = LocalMap::new(20, 8, radius).unwrap();
                let mut checker = MapChecker::for_empty_map(20, 8, radius, kind).unwrap();
                for scan in two_scans() {
                    local.insert_hits(scan);
                    checker.update_map(local.changed_raw(), local.changed_inflated());
                    let fresh =
                        MapChecker::from_local_map(local.raw(), local.inflated(), radius, kind, vec![], 0.0).unwrap();
                    assert_same_answers(&checker, &fresh, kind.name());
                }
            }
        }
    }
}
