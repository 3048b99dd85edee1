//! The optimum of a (map, radius, start, goal) query, computed once per
//! process: every prepared copy of a scenario (the bench's, a Python
//! variant's, a re-run's) shares one answer, and nothing is computed until a
//! record or the meta line asks for it.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock, PoisonError};

use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};

use super::optimal_path_length;
use crate::scenario::fnv1a64;

/// What identifies a query: the map's size and FNV-1a digest of its cells,
/// and the bits of the radius, start and goal.
type Key = (usize, usize, u64, [u64; 5]);

fn cache() -> &'static Mutex<HashMap<Key, Option<Real>>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Option<Real>>>> = OnceLock::new();
    CACHE.get_or_init(Mutex::default)
}

/// [`optimal_path_length`] of `start → goal` on `grid` inflated by `radius`
/// cells, `None` when unreachable or not computable, remembered for the rest
/// of the process under the map's digest. Two threads asking for a new query
/// at once may both compute it; they get the same answer.
pub fn cached_optimal_length(grid: &OccupancyGrid, radius: Real, start: Point, goal: Point) -> Option<Real> {
    let key = (
        grid.width(),
        grid.height(),
        fnv1a64(grid.cells()),
        [radius.to_bits(), start.x.to_bits(), start.y.to_bits(), goal.x.to_bits(), goal.y.to_bits()],
    );
    if let Some(&known) = cache().lock().unwrap_or_else(PoisonError::into_inner).get(&key) {
        return known;
    }
    let length = optimal_path_length(grid, radius, start, goal).ok().flatten();
    cache().lock().unwrap_or_else(PoisonError::into_inner).insert(key, length);
    length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cached_length_equals_the_direct_computation_and_tells_maps_apart() {
        let open = OccupancyGrid::from_ascii("....\n....").unwrap();
        let pillar = OccupancyGrid::from_ascii(".#..\n....").unwrap();
        let (a, b) = (Point::new(0.5, 0.5), Point::new(3.5, 0.5));
        for grid in [&open, &pillar, &open] {
            let direct = optimal_path_length(grid, 0.0, a, b).unwrap();
            assert_eq!(cached_optimal_length(grid, 0.0, a, b), direct);
        }
        assert!(cached_optimal_length(&pillar, 0.0, a, b).unwrap() > 3.0);
        assert_eq!(cached_optimal_length(&pillar, 0.0, Point::new(1.5, 0.5), b), None, "start blocked");
    }
}
