//! Chessboard distance to the nearest blocked cell, computed once per static
//! map: the sensor's fast path jumps along a beam by this much before it
//! walks the last cells exactly.

use crate::grid::Occupancy;

/// Bytes of zeros after the last cell (see [`DistanceField::padded`]).
pub(crate) const GATHER_PAD: usize = 3;

/// Per cell, the chessboard (Chebyshev) distance in cells from the cell to the
/// nearest blocked cell, `max(|Δcol|, |Δrow|)`, capped at 255: `0` for a
/// blocked cell, `1` for a free cell with a blocked 8-neighbour. Cells outside
/// the map count as free.
///
/// Why it is safe to jump: if `D(c, r) = k`, no blocked *closed square* comes
/// nearer than `k − 1` (in the L∞ norm) to any point of the closed square of
/// `(c, r)`, so a ray from such a point touches no blocked square before it
/// has moved `k − 1` along its longer axis.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, sensor::DistanceField};
/// let grid = OccupancyGrid::from_ascii("#....\n.....\n.....").unwrap();
/// let df = DistanceField::new(&grid);
/// assert_eq!((df.get(0, 0), df.get(1, 1), df.get(4, 2)), (0, 1, 4));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    dist: Vec<u8>,
}

impl DistanceField {
    /// Computes the field of `grid` with the exact two-pass chessboard
    /// transform (`O(width × height)`).
    pub fn new<O: Occupancy + ?Sized>(grid: &O) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut dist = vec![u8::MAX; w * h + GATHER_PAD];
        for r in 0..h {
            for c in 0..w {
                if grid.is_blocked(c, r) {
                    dist[r * w + c] = 0;
                }
            }
        }
        // Forward pass: neighbours above and to the left.
        for r in 0..h {
            for c in 0..w {
                let mut v = dist[r * w + c];
                if v == 0 {
                    continue;
                }
                if c > 0 {
                    v = v.min(dist[r * w + c - 1].saturating_add(1));
                }
                if r > 0 {
                    let up = (r - 1) * w;
                    v = v.min(dist[up + c].saturating_add(1));
                    if c > 0 {
                        v = v.min(dist[up + c - 1].saturating_add(1));
                    }
                    if c + 1 < w {
                        v = v.min(dist[up + c + 1].saturating_add(1));
                    }
                }
                dist[r * w + c] = v;
            }
        }
        // Backward pass: neighbours below and to the right.
        for r in (0..h).rev() {
            for c in (0..w).rev() {
                let mut v = dist[r * w + c];
                if v == 0 {
                    continue;
                }
                if c + 1 < w {
                    v = v.min(dist[r * w + c + 1].saturating_add(1));
                }
                if r + 1 < h {
                    let down = (r + 1) * w;
                    v = v.min(dist[down + c].saturating_add(1));
                    if c > 0 {
                        v = v.min(dist[down + c - 1].saturating_add(1));
                    }
                    if c + 1 < w {
                        v = v.min(dist[down + c + 1].saturating_add(1));
                    }
                }
                dist[r * w + c] = v;
            }
        }
        dist[w * h..].fill(0);
        Self { width: w, height: h, dist }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The distance of cell `(col, row)`, cells (`0` = blocked). Panics out of
    /// bounds.
    #[inline(always)]
    pub fn get(&self, col: usize, row: usize) -> u8 {
        self.dist[row * self.width + col]
    }

    /// The field, row-major `[row, col]`.
    pub fn as_slice(&self) -> &[u8] {
        &self.dist[..self.width * self.height]
    }

    /// The field followed by [`GATHER_PAD`] zero bytes, so that a 4-byte
    /// read at any cell's offset stays in bounds (the AVX2 gather).
    pub(crate) fn padded(&self) -> &[u8] {
        &self.dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn distance_field_matches_brute_force(w in 1usize..14, h in 1usize..14, seed in any::<u64>(), density in 0u64..40) {
            let mut s = seed;
            let cells: Vec<u8> = (0..w * h)
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    u8::from((s >> 33) % 100 < density)
                })
                .collect();
            let grid = OccupancyGrid::from_cells(w, h, cells).unwrap();
            let df = DistanceField::new(&grid);
            for r in 0..h {
                for c in 0..w {
                    let mut best = 255usize;
                    for r2 in 0..h {
                        for c2 in 0..w {
                            if grid.is_blocked(c2, r2) {
                                best = best.min(c.abs_diff(c2).max(r.abs_diff(r2)));
                            }
                        }
                    }
                    prop_assert_eq!(usize::from(df.get(c, r)), best);
                }
            }
        }
    }

    #[test]
    fn distance_field_caps_at_255() {
        let mut grid = OccupancyGrid::new_free(300, 1);
        grid.cells_mut()[0] = 1;
        let df = DistanceField::new(&grid);
        assert_eq!(df.get(254, 0), 254);
        assert_eq!(df.get(255, 0), 255);
        assert_eq!(df.get(299, 0), 255);
    }
}
