//! The robot's local map: what it knows of the static world (SPEC §4).
//!
//! It starts empty and accumulates the static hit cells of every scan over the
//! mission (movers are never inserted: no ghost trails). Planning is
//! optimistic: a cell never seen is free.
//!
//! Beside the raw map the local map keeps an **inflated view** for the robot
//! radius `r`: a cell is blocked there when it is a hit cell or when its closed
//! square lies within distance `< r` of a hit cell's square (so `r = 0`
//! inflates nothing). The view is updated incrementally: each *new* hit cell
//! stamps a precomputed disc-of-cells pattern around itself; nothing is ever
//! rebuilt from scratch.
//!
//! The rule and why strict `<` is conservative: [`crate::inflation`].

use crate::error::{CoreError, MapError};
use crate::grid::{CellState, Occupancy, OccupancyGrid};
use crate::inflation::InflationStencil;
use crate::math::Real;

/// What one [`LocalMap::insert_hits`] call changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LocalMapUpdate {
    /// Hit cells that were not in the map before.
    pub new_hits: usize,
    /// Cells that became blocked in the inflated view.
    pub newly_inflated: usize,
    /// Hit cells outside the map, ignored.
    pub ignored: usize,
}

/// The accumulated static hits and their inflation by the robot radius.
///
/// Both views are [`OccupancyGrid`]s (values 0 free, 1 occupied), so they
/// implement [`Occupancy`] and can be handed out zero-copy; [`LocalMap`]
/// itself implements [`Occupancy`] as the raw view.
///
/// ```
/// use indoorsim_core::{LocalMap, Occupancy};
/// let mut map = LocalMap::new(7, 5, 1.5).unwrap();
/// let update = map.insert_hits([(3, 2), (3, 2)]);
/// assert_eq!(update.new_hits, 1);
/// assert!(map.is_blocked(3, 2) && !map.is_blocked(4, 2));
/// // Neighbours (gap 0) and cells one step beyond (gap 1 < 1.5) are inflated,
/// // diagonal ones two steps away (gap √2 ≈ 1.41 < 1.5) too; three steps away is not.
/// let inflated = map.inflated();
/// assert!(inflated.is_blocked(5, 2) && inflated.is_blocked(5, 4) && !inflated.is_blocked(6, 2));
/// assert_eq!(map.changed_inflated().len(), update.newly_inflated);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LocalMap {
    raw: OccupancyGrid,
    inflated: OccupancyGrid,
    radius: Real,
    /// The cells each new hit inflates.
    stamp: InflationStencil,
    changed_raw: Vec<(usize, usize)>,
    changed_inflated: Vec<(usize, usize)>,
    hit_count: usize,
}

impl LocalMap {
    /// An empty local map of `width × height` cells for a robot of radius
    /// `radius` cells. Fails on an empty size or a negative or non-finite
    /// radius (named `robot.radius`).
    ///
    /// ```
    /// use indoorsim_core::LocalMap;
    /// assert!(LocalMap::new(10, 10, 0.0).is_ok());
    /// assert!(LocalMap::new(10, 10, -1.0).is_err());
    /// assert!(LocalMap::new(0, 10, 1.0).is_err());
    /// ```
    pub fn new(width: usize, height: usize, radius: Real) -> Result<Self, CoreError> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(CoreError::InvalidParameter {
                name: "robot.radius".to_owned(),
                value: radius,
                expected: ">= 0 and finite".to_owned(),
            });
        }
        let raw = OccupancyGrid::from_cells(width, height, vec![CellState::Free as u8; width * height]).map_err(
            |e| match e {
                MapError::Empty { width, height, .. } => MapError::Empty { path: "<local map>".into(), width, height },
                other => other,
            },
        )?;
        let stamp = InflationStencil::new(radius, width.max(height));
        Ok(Self {
            inflated: raw.clone(),
            raw,
            radius,
            stamp,
            changed_raw: Vec::new(),
            changed_inflated: Vec::new(),
            hit_count: 0,
        })
    }

    /// The robot radius the inflated view is built for, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// The accumulated hit cells (1 = hit, 0 = free or never seen).
    pub fn raw(&self) -> &OccupancyGrid {
        &self.raw
    }

    /// The inflated view (1 = hit or within `< r` of a hit, 0 = free).
    pub fn inflated(&self) -> &OccupancyGrid {
        &self.inflated
    }

    /// Number of distinct hit cells so far.
    pub fn hit_count(&self) -> usize {
        self.hit_count
    }

    /// The hit cells `(col, row)` added by the last [`LocalMap::insert_hits`].
    pub fn changed_raw(&self) -> &[(usize, usize)] {
        &self.changed_raw
    }

    /// The cells `(col, row)` that became blocked in the inflated view in the
    /// last [`LocalMap::insert_hits`], so checkers can update incrementally.
    pub fn changed_inflated(&self) -> &[(usize, usize)] {
        &self.changed_inflated
    }

    /// Adds static hit cells `(col, row)`. Cells already known are skipped,
    /// cells outside the map are ignored and counted; each new cell stamps
    /// the inflation pattern around itself. Replaces the change lists.
    pub fn insert_hits<I: IntoIterator<Item = (usize, usize)>>(&mut self, cells: I) -> LocalMapUpdate {
        self.changed_raw.clear();
        self.changed_inflated.clear();
        let (width, height) = (self.raw.width(), self.raw.height());
        let mut ignored = 0;
        for (col, row) in cells {
            if col >= width || row >= height {
                ignored += 1;
                continue;
            }
            let index = row * width + col;
            if self.raw.cells()[index] != CellState::Free as u8 {
                continue;
            }
            self.raw.cells_mut()[index] = CellState::Occupied as u8;
            self.changed_raw.push((col, row));
            self.stamp_around(col, row);
        }
        self.hit_count += self.changed_raw.len();
        LocalMapUpdate { new_hits: self.changed_raw.len(), newly_inflated: self.changed_inflated.len(), ignored }
    }

    /// Forgets everything (for reuse across missions without reallocating).
    pub fn clear(&mut self) {
        self.raw.cells_mut().fill(CellState::Free as u8);
        self.inflated.cells_mut().fill(CellState::Free as u8);
        self.changed_raw.clear();
        self.changed_inflated.clear();
        self.hit_count = 0;
    }

    fn stamp_around(&mut self, col: usize, row: usize) {
        let (width, height) = (self.inflated.width(), self.inflated.height());
        let cells = self.inflated.cells_mut();
        let changed = &mut self.changed_inflated;
        self.stamp.for_each_span(col, row, width, height, |r, cols| {
            let (lo, base) = (*cols.start(), r * width);
            for (offset, cell) in cells[base + cols.start()..=base + cols.end()].iter_mut().enumerate() {
                if *cell == CellState::Free as u8 {
                    *cell = CellState::Occupied as u8;
                    changed.push((lo + offset, r));
                }
            }
        });
    }
}

impl Occupancy for LocalMap {
    fn width(&self) -> usize {
        self.raw.width()
    }
    fn height(&self) -> usize {
        self.raw.height()
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.raw.is_blocked(col, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflation::square_distance_squared;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn brute_inflation(width: usize, height: usize, hits: &BTreeSet<(usize, usize)>, r: Real) -> Vec<u8> {
        let mut cells = vec![0u8; width * height];
        for row in 0..height {
            for col in 0..width {
                let blocked = hits.iter().any(|&h| h == (col, row) || square_distance_squared(h, (col, row)) < r * r);
                cells[row * width + col] = u8::from(blocked);
            }
        }
        cells
    }

    fn blocked_set(grid: &OccupancyGrid) -> BTreeSet<(usize, usize)> {
        (0..grid.height())
            .flat_map(|r| (0..grid.width()).map(move |c| (c, r)))
            .filter(|&(c, r)| grid.is_blocked(c, r))
            .collect()
    }

    #[test]
    fn insert_hits_zero_radius_inflates_nothing() {
        let mut map = LocalMap::new(5, 5, 0.0).unwrap();
        let update = map.insert_hits([(2, 2), (0, 4)]);
        assert_eq!(update, LocalMapUpdate { new_hits: 2, newly_inflated: 2, ignored: 0 });
        assert_eq!(map.inflated(), map.raw());
    }

    #[test]
    fn insert_hits_radius_one_is_the_3x3_block() {
        // r = 1: gap 0 cells (the 3x3 block) are at distance 0; cells two steps
        // away in a straight line are at exactly 1 (not < 1); so only the 3x3 block.
        let mut map = LocalMap::new(7, 7, 1.0).unwrap();
        map.insert_hits([(3, 3)]);
        let expected: BTreeSet<(usize, usize)> = (2..=4).flat_map(|r| (2..=4).map(move |c| (c, r))).collect();
        assert_eq!(blocked_set(map.inflated()), expected);
        // A hair more than 1 adds the cells two steps away along the axes (gap 1 < r),
        // but not the diagonal ones at gap (1, 1) = √2.
        let mut map = LocalMap::new(7, 7, 1.0001).unwrap();
        map.insert_hits([(3, 3)]);
        assert_eq!(blocked_set(map.inflated()).len(), 9 + 4 * 3);
        assert!(map.inflated().is_blocked(5, 4) && !map.inflated().is_blocked(5, 5));
    }

    #[test]
    fn insert_hits_reports_changes_and_ignores_outside() {
        let mut map = LocalMap::new(6, 4, 0.5).unwrap();
        let first = map.insert_hits([(1, 1), (9, 0), (0, 7)]);
        assert_eq!(first, LocalMapUpdate { new_hits: 1, newly_inflated: 9, ignored: 2 });
        assert_eq!(map.changed_raw(), &[(1, 1)]);
        let second = map.insert_hits([(1, 1), (2, 1)]);
        assert_eq!(second.new_hits, 1);
        assert_eq!(map.changed_raw(), &[(2, 1)]);
        // Only the column x = 3 (rows 0..=2) is new in the inflated view.
        let changed: BTreeSet<_> = map.changed_inflated().iter().copied().collect();
        assert_eq!(changed, BTreeSet::from([(3, 0), (3, 1), (3, 2)]));
        assert_eq!(map.hit_count(), 2);
        let none = map.insert_hits([]);
        assert_eq!(none, LocalMapUpdate::default());
        assert!(map.changed_inflated().is_empty());
        map.clear();
        assert_eq!(map.hit_count(), 0);
        assert!(blocked_set(map.inflated()).is_empty());
    }

    #[test]
    fn new_rejects_bad_radius_and_empty_size() {
        assert!(matches!(LocalMap::new(3, 3, Real::NAN), Err(CoreError::InvalidParameter { .. })));
        assert!(matches!(LocalMap::new(3, 0, 1.0), Err(CoreError::Map(MapError::Empty { .. }))));
        // A radius far larger than the map is capped, not a huge allocation.
        let mut map = LocalMap::new(4, 3, 1e12).unwrap();
        map.insert_hits([(0, 0)]);
        assert_eq!(blocked_set(map.inflated()).len(), 12);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn insert_hits_incremental_matches_brute_force(
            width in 1usize..16,
            height in 1usize..16,
            r in prop_oneof![
                Just(0.0), Just(0.5), Just(1.0), Just(1.5), Just(std::f64::consts::SQRT_2), Just(2.0), 0.0..4.0f64
            ],
            batches in prop::collection::vec(prop::collection::vec((0usize..18, 0usize..18), 0..8), 1..6),
        ) {
            let mut map = LocalMap::new(width, height, r).unwrap();
            let mut hits = BTreeSet::new();
            for batch in batches {
                let before = blocked_set(map.inflated());
                let update = map.insert_hits(batch.iter().copied());
                let mut new_hits = BTreeSet::new();
                for &(c, rw) in &batch {
                    if c < width && rw < height && hits.insert((c, rw)) {
                        new_hits.insert((c, rw));
                    }
                }
                prop_assert_eq!(map.changed_raw().iter().copied().collect::<BTreeSet<_>>(), new_hits.clone());
                prop_assert_eq!(update.new_hits, new_hits.len());
                prop_assert_eq!(map.inflated().cells(), &brute_inflation(width, height, &hits, r)[..]);
                let after = blocked_set(map.inflated());
                let changed: BTreeSet<_> = map.changed_inflated().iter().copied().collect();
                prop_assert_eq!(changed.len(), map.changed_inflated().len(), "duplicates in the change list");
                prop_assert_eq!(changed, after.difference(&before).copied().collect::<BTreeSet<_>>());
                prop_assert_eq!(blocked_set(map.raw()), hits.clone());
            }
        }
    }
}
