//! Spatial culling of the pedestrian interaction: a sorted cell list.
//!
//! Repulsions vanish beyond a reach (the model's cutoff plus two radii), so
//! with square cells of that side every body that can act on a person lies
//! in the person's cell or one of its 8 neighbours. The list sorts the
//! bodies by cell key once per step (a few dozen keys); a body's place in
//! that order is its rank. Each body's later neighbours (higher ranks) are
//! the rest of its own row of cells and the next row, found with binary
//! searches, so every neighbouring pair is visited once; no per-map buffer, so
//! the cost does not depend on the map's size.

use std::ops::Range;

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
/// The conversion truncates, which is the floor here: it differs from the
/// floor only on negative quotients, and those all saturate to 0 either way.
fn bin(v: Real, side: Real) -> u32 {
    (v / side) as u32
}

/// The key of cell `(column, row)`: row-major, so one row's cells are a run.
fn key(column: u32, row: u32) -> u64 {
    (u64::from(row) << 32) | u64::from(column)
}

impl CellList {
    /// Indexes the `n` bodies (body `i` at `position(i)`) in cells of `side`.
    ///
    /// With as many bodies as last time the previous order is re-keyed and
    /// sorted by insertion: people move little in a step, so it is nearly
    /// sorted already and costs a few comparisons per body. The keys are
    /// distinct (they end in the body index), so any sort gives the same order.
    pub(crate) fn rebuild(&mut self, side: Real, n: usize, position: impl Fn(usize) -> Point) {
        let key_of = |i: usize| {
            let p = position(i);
            key(bin(p.x, side), bin(p.y, side))
        };
        self.side = side;
        if self.keys.len() != n {
            self.keys.clear();
            self.keys.extend((0..n).map(|i| (0, i as u32)));
        }
        for entry in &mut self.keys {
            entry.0 = key_of(entry.1 as usize);
        }
        for i in 1..n {
            let entry = self.keys[i];
            let mut j = i;
            while j > 0 && self.keys[j - 1] > entry {
                self.keys[j] = self.keys[j - 1];
                j -= 1;
            }
            self.keys[j] = entry;
        }
    }

    /// The body of `rank`: ranks are places in cell order (rows, then
    /// columns, then body index), so the bodies of the 3 × 3 cells around a
    /// body come in ascending rank.
    pub(crate) fn body(&self, rank: usize) -> usize {
        self.keys[rank].1 as usize
    }

    /// Every rank above `rank` whose body lies in the 3 × 3 cells around the
    /// body of `rank`, ascending: the rest of its own row of cells, then the
    /// next row (one binary search each). Over all ranks this lists each pair
    /// of neighbouring bodies once.
    #[inline]
    pub(crate) fn later(&self, rank: usize) -> std::iter::Chain<Range<usize>, Range<usize>> {
        let k = self.keys[rank].0;
        let (c, r) = (k as u32, (k >> 32) as u32);
        let (c0, c1) = (c.saturating_sub(1), c.saturating_add(1));
        let own = rank + 1 + self.keys[rank + 1..].partition_point(|&(k, _)| k <= key(c1, r));
        if r == u32::MAX {
            return (rank + 1..own).chain(own..own);
        }
        let start = own + self.keys[own..].partition_point(|&(k, _)| k < key(c0, r + 1));
        let end = start + self.keys[start..].partition_point(|&(k, _)| k <= key(c1, r + 1));
        (rank + 1..own).chain(start..end)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn bin_is_the_saturated_floor(v in -1e4..1e4f64, side in 0.5..200.0f64) {
            prop_assert_eq!(bin(v, side), (v / side).floor() as u32);
        }

        #[test]
        fn later_visits_the_pairs_of_an_all_pairs_search_once_in_rank_order(
            xy in proptest::collection::vec((0.0..200.0f64, 0.0..200.0f64), 1..40),
            side in 1.0..30.0f64,
        ) {
            let points: Vec<Point> = xy.iter().map(|&(x, y)| Point::new(x, y)).collect();
            let mut list = CellList::default();
            // Rebuilt twice: from scratch, then from the first order with the points reversed.
            let reversed: Vec<Point> = points.iter().rev().copied().collect();
            list.rebuild(side, points.len(), |i| reversed[i]);
            list.rebuild(side, points.len(), |i| points[i]);
            let mut found = Vec::new();
            for rank in 0..points.len() {
                let mut previous = rank;
                for j in list.later(rank) {
                    assert!(j > previous, "rank {j} after {previous}");
                    previous = j;
                    let (a, b) = (list.body(rank), list.body(j));
                    found.push((a.min(b), a.max(b)));
                }
            }
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            prop_assert_eq!(sorted.len(), found.len(), "a pair was visited twice");
            // The plain search: every pair whose cells are at most one apart in both axes.
            let cell = |p: &Point| (bin(p.x, side), bin(p.y, side));
            let mut plain = Vec::new();
            for (a, p) in points.iter().enumerate() {
                for (b, q) in points.iter().enumerate().skip(a + 1) {
                    let ((pc, pr), (qc, qr)) = (cell(p), cell(q));
                    if pc.abs_diff(qc) <= 1 && pr.abs_diff(qr) <= 1 {
                        plain.push((a, b));
                    }
                    if (p - q).norm() <= side {
                        prop_assert!(plain.last() == Some(&(a, b)), "missed a pair {} apart", (p - q).norm());
                    }
                }
            }
            prop_assert_eq!(sorted, plain);
            // Ranks follow the cell keys, then the body index.
            let keys: Vec<(u64, usize)> =
                (0..points.len()).map(|r| (key(cell(&points[list.body(r)]).0, cell(&points[list.body(r)]).1), list.body(r))).collect();
            prop_assert!(keys.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
