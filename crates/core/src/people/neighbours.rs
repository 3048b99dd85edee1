//! Spatial culling of the pedestrian interaction: a sorted cell list.
//!
//! Repulsions vanish beyond a reach (the model's cutoff plus two radii), so
//! with square cells of that side every body that can act on a person lies
//! in the person's cell or one of its 8 neighbours. The list sorts the
//! bodies by cell key once per step (a few dozen keys) and answers each
//! query with three binary searches, one per row of neighbour cells; no
//! per-map buffer, so its cost does not depend on the map's size.

use crate::math::{Point, Real};

/// Bodies sorted by the cell that holds them.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct CellList {
    /// Side of a cell, cells of the map.
    side: Real,
    /// `(cell key, body index)`, sorted.
    keys: Vec<(u64, u32)>,
}

/// The cell column or row of a coordinate (negative and huge values saturate).
fn bin(v: Real, side: Real) -> u32 {
    (v / side).floor() as u32
}

/// The key of cell `(column, row)`: row-major, so one row's cells are a run.
fn key(column: u32, row: u32) -> u64 {
    (u64::from(row) << 32) | u64::from(column)
}

impl CellList {
    /// Indexes `positions` (body `i` at `positions[i]`) in cells of `side`.
    pub(crate) fn rebuild(&mut self, side: Real, positions: impl Iterator<Item = Point>) {
        self.side = side;
        self.keys.clear();
        self.keys.extend(positions.enumerate().map(|(i, p)| (key(bin(p.x, side), bin(p.y, side)), i as u32)));
        self.keys.sort_unstable();
    }

    /// Calls `visit` with the index of every body in the 3 × 3 cells around
    /// `p`, in key order (so the same bodies come in the same order).
    pub(crate) fn near(&self, p: Point, mut visit: impl FnMut(usize)) {
        let (c, r) = (bin(p.x, self.side), bin(p.y, self.side));
        let (c0, c1) = (c.saturating_sub(1), c.saturating_add(1));
        for row in r.saturating_sub(1)..=r.saturating_add(1) {
            let (lo, hi) = (key(c0, row), key(c1, row));
            let start = self.keys.partition_point(|&(k, _)| k < lo);
            for &(k, i) in &self.keys[start..] {
                if k > hi {
                    break;
                }
                visit(i as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn near_finds_every_body_within_one_side(
            xy in proptest::collection::vec((0.0..200.0f64, 0.0..200.0f64), 1..40),
            side in 1.0..30.0f64,
        ) {
            let points: Vec<Point> = xy.iter().map(|&(x, y)| Point::new(x, y)).collect();
            let mut list = CellList::default();
            list.rebuild(side, points.iter().copied());
            for p in &points {
                let mut found = Vec::new();
                list.near(*p, |i| found.push(i));
                let mut sorted = found.clone();
                sorted.sort_unstable();
                sorted.dedup();
                prop_assert_eq!(sorted.len(), found.len(), "a body was visited twice");
                for (i, q) in points.iter().enumerate() {
                    if (p - q).norm() <= side {
                        prop_assert!(found.contains(&i), "missed body {} at {}", i, (p - q).norm());
                    }
                }
            }
        }
    }
}
