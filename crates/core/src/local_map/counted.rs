//! Reference-counted inflation: the inflated view of a set of blocked cells
//! that can shrink as well as grow (SPEC §13: cells of a log-odds map can
//! become free again).
//!
//! Each inflated cell counts the blocked cells whose stencil
//! ([`InflationStencil`], the rule of [`crate::inflation`]) covers it; it is
//! blocked while the count is positive. Adding a blocked cell increments its
//! stencil, removing one decrements it, so the view always equals a
//! from-scratch inflation of the current blocked cells. The cells whose
//! inflated state flipped are collected with [`Flips`], which drops cells
//! that flipped back within the same update.

use crate::grid::{CellState, Occupancy, OccupancyGrid};
use crate::inflation::InflationStencil;

/// Cells whose state flipped during one update, each listed once, those
/// that flipped an even number of times dropped at [`Flips::finish`].
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Flips {
    /// Per cell: bit 0 = listed in `cells`, bit 1 = odd number of flips.
    marks: Vec<u8>,
    cells: Vec<(usize, usize)>,
}

impl Flips {
    pub(crate) fn new(cells: usize) -> Self {
        Self { marks: vec![0; cells], cells: Vec::new() }
    }

    #[inline]
    pub(crate) fn flip(&mut self, index: usize, col: usize, row: usize) {
        let mark = &mut self.marks[index];
        if *mark & 1 == 0 {
            self.cells.push((col, row));
        }
        *mark = (*mark | 1) ^ 2;
    }

    /// Moves the cells that flipped an odd number of times into `out`
    /// (cleared first) and resets for the next update.
    pub(crate) fn finish(&mut self, width: usize, out: &mut Vec<(usize, usize)>) {
        out.clear();
        for &(col, row) in &self.cells {
            let mark = &mut self.marks[row * width + col];
            if *mark & 2 != 0 {
                out.push((col, row));
            }
            *mark = 0;
        }
        self.cells.clear();
    }
}

/// Per-cell counts behind an inflated view (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CountedInflation {
    counts: Vec<u32>,
}

impl CountedInflation {
    /// All counts 0 for a map of `cells` cells.
    pub(crate) fn new(cells: usize) -> Self {
        Self { counts: vec![0; cells] }
    }

    /// The blocked cell `(col, row)` appeared (`add`) or went away: updates
    /// the counts of its stencil in `inflated` and records the cells whose
    /// state flipped.
    pub(crate) fn change(
        &mut self,
        stencil: &InflationStencil,
        (col, row): (usize, usize),
        add: bool,
        inflated: &mut OccupancyGrid,
        flips: &mut Flips,
    ) {
        let (width, height) = (inflated.width(), inflated.height());
        let cells = inflated.cells_mut();
        let counts = &mut self.counts;
        stencil.for_each_span(col, row, width, height, |r, span| {
            for c in span {
                let index = r * width + c;
                let count = &mut counts[index];
                if add {
                    *count += 1;
                    if *count == 1 {
                        cells[index] = CellState::Occupied as u8;
                        flips.flip(index, c, r);
                    }
                } else {
                    *count -= 1;
                    if *count == 0 {
                        cells[index] = CellState::Free as u8;
                        flips.flip(index, c, r);
                    }
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_drop_cells_that_flipped_back() {
        let mut flips = Flips::new(6);
        flips.flip(1, 1, 0);
        flips.flip(4, 1, 1);
        flips.flip(1, 1, 0);
        flips.flip(4, 1, 1);
        flips.flip(4, 1, 1);
        let mut out = vec![(9, 9)];
        flips.finish(3, &mut out);
        assert_eq!(out, [(1, 1)]);
        flips.finish(3, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn removing_what_was_added_restores_the_view() {
        let stencil = InflationStencil::new(1.5, 10);
        let mut grid = OccupancyGrid::new_free(8, 6);
        let mut counts = CountedInflation::new(48);
        let mut flips = Flips::new(48);
        let mut out = Vec::new();
        counts.change(&stencil, (2, 2), true, &mut grid, &mut flips);
        counts.change(&stencil, (3, 2), true, &mut grid, &mut flips);
        flips.finish(8, &mut out);
        let blocked = out.len();
        assert!(blocked > 9 && grid.cells().iter().filter(|&&v| v != 0).count() == blocked);
        counts.change(&stencil, (2, 2), false, &mut grid, &mut flips);
        counts.change(&stencil, (3, 2), false, &mut grid, &mut flips);
        flips.finish(8, &mut out);
        assert_eq!(out.len(), blocked);
        assert!(grid.cells().iter().all(|&v| v == 0));
    }
}
