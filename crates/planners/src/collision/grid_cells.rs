//! The cell view grid planners (`a-star`, `theta-star`, `d-star-lite`) plan
//! on: a small capability trait a grid checker offers through
//! [`CollisionChecker::grid_cells`](crate::collision::CollisionChecker::grid_cells),
//! so grid planners read cells only through it — never the world, never the
//! raw local map.
//!
//! Its contract ties the cells to the checker's own answers: a cell is
//! *blocked* when its closed square is inflated (SPEC §12) or a footprint
//! centred at the cell's centre would leave the map, and then for two
//! 4-adjacent free cells the straight segment between their centres is free
//! on the checker, and so is the diagonal segment between two diagonal free
//! cells whose two side cells are free (it passes through the corner they
//! share). A route through free cell centres is therefore free without a
//! single segment check.
//!
//! Changes are told by revision: [`GridCells::revision`] names the view's
//! identity and how many cell changes it has seen; [`GridCells::changes_since`]
//! lists the cells whose state changed after an earlier revision of the same
//! identity (in either direction: the planner reads the current state), and
//! refuses a revision of another identity (another map, a rebuilt checker, a
//! new set of tracked movers), so a planner that keeps state between calls
//! knows when to start afresh.

use std::sync::atomic::{AtomicU64, Ordering};

/// A grid's identity and the number of cell changes it has recorded.
///
/// ```
/// use indoorsim_planners::collision::ChangeLog;
/// let mut log = ChangeLog::new();
/// let before = log.revision();
/// log.record(3, 4);
/// assert_eq!(log.revision().changes, before.changes + 1);
/// assert_eq!(log.revision().identity, before.identity);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridRevision {
    /// Which grid: equal identities are the same grid (or the same grid with
    /// the same overlay of tracked movers) at different times.
    pub identity: (u64, u64),
    /// Cell changes recorded by that grid so far.
    pub changes: usize,
}

/// Inflated cells as a grid planner sees them (module docs). Object-safe,
/// `Send + Sync` like every checker.
pub trait GridCells: Send + Sync + std::fmt::Debug {
    /// Columns of the grid.
    fn width(&self) -> usize;

    /// Rows of the grid.
    fn height(&self) -> usize;

    /// Whether cell `(col, row)` is blocked: inflated, or its centre too near
    /// the map's edge for the footprint. Cells outside the grid are blocked.
    fn cell_blocked(&self, col: usize, row: usize) -> bool;

    /// The current revision.
    fn revision(&self) -> GridRevision;

    /// The same answers as [`GridCells::cell_blocked`] in a form a search
    /// can read without a call per cell, when the implementation keeps one
    /// (the grid walk's bit plane). Default: none.
    fn blocked_bits(&self) -> Option<BlockedBits<'_>> {
        None
    }

    /// Calls `changed(col, row)` for every cell whose state changed after
    /// revision `since` (a cell may be listed more than once) and returns
    /// `true`; returns `false`, calling nothing, when `since` is of another
    /// identity or from the future.
    fn changes_since(&self, since: GridRevision, changed: &mut dyn FnMut(usize, usize)) -> bool;
}

/// Blocked cells as bits (see [`GridCells::blocked_bits`]): cell
/// `(col, row)` is blocked when bit `col % 64` of
/// `words[row * words_per_row + col / 64]` is set or it lies outside
/// `cols × rows` (the cells whose centre keeps the footprint on the map).
#[derive(Debug, Clone)]
pub struct BlockedBits<'a> {
    /// Row-major words, `words_per_row` per row.
    pub words: &'a [u64],
    /// Words per row.
    pub words_per_row: usize,
    /// The columns whose centres keep the footprint on the map.
    pub cols: std::ops::Range<usize>,
    /// The rows whose centres keep the footprint on the map.
    pub rows: std::ops::Range<usize>,
}

impl BlockedBits<'_> {
    /// Whether cell `(col, row)` is blocked.
    #[inline]
    pub fn is_blocked(&self, col: usize, row: usize) -> bool {
        !(self.cols.contains(&col) && self.rows.contains(&row))
            || self.words[row * self.words_per_row + (col >> 6)] >> (col & 63) & 1 == 1
    }
}

/// A fresh grid identity, different from every other one in the process.
pub(crate) fn fresh_identity() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// The cells a grid has changed, in order, under one identity: the
/// bookkeeping behind [`GridCells::revision`] and [`GridCells::changes_since`]
/// for checkers that implement the trait. A clone is another grid (it may be
/// changed apart from the original), so it gets a fresh identity.
#[derive(Debug)]
pub struct ChangeLog {
    identity: u64,
    cells: Vec<(u32, u32)>,
}

impl ChangeLog {
    /// An empty log with a fresh identity.
    pub fn new() -> Self {
        Self { identity: fresh_identity(), cells: Vec::new() }
    }

    /// Records that cell `(col, row)` changed. Each call grows the log by
    /// one entry, so callers record actual changes only (then the log never
    /// holds more entries than the grid has cells while they only become
    /// blocked).
    pub fn record(&mut self, col: usize, row: usize) {
        self.cells.push((col as u32, row as u32));
    }

    /// The identity and the number of recorded changes.
    pub fn revision(&self) -> GridRevision {
        GridRevision { identity: (self.identity, 0), changes: self.cells.len() }
    }

    /// [`GridCells::changes_since`] over this log; `overlay` is the second
    /// half of the identity the revision must carry (0 without one).
    pub fn changes_since(&self, since: GridRevision, overlay: u64, changed: &mut dyn FnMut(usize, usize)) -> bool {
        if since.identity != (self.identity, overlay) || since.changes > self.cells.len() {
            return false;
        }
        for &(col, row) in &self.cells[since.changes..] {
            changed(col as usize, row as usize);
        }
        true
    }
}

impl Default for ChangeLog {
    /// [`ChangeLog::new`].
    fn default() -> Self {
        Self::new()
    }
}

impl Clone for ChangeLog {
    /// The same entries under a fresh identity (module docs).
    fn clone(&self) -> Self {
        Self { identity: fresh_identity(), cells: self.cells.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_since_lists_later_cells_of_the_same_identity_only() {
        let mut log = ChangeLog::new();
        log.record(1, 2);
        let mark = log.revision();
        log.record(3, 4);
        log.record(5, 6);
        let mut seen = Vec::new();
        assert!(log.changes_since(mark, 0, &mut |c, r| seen.push((c, r))));
        assert_eq!(seen, [(3, 4), (5, 6)]);
        assert!(!log.changes_since(mark, 7, &mut |_, _| panic!("another overlay")));
        let copy = log.clone();
        assert_ne!(copy.revision().identity, log.revision().identity);
        assert!(!copy.changes_since(mark, 0, &mut |_, _| panic!("another identity")));
        let future = GridRevision { changes: 99, ..log.revision() };
        assert!(!log.changes_since(future, 0, &mut |_, _| panic!("from the future")));
    }
}
