//! The parry2d checker: occupied cells of the *raw* map merged into
//! axis-aligned rectangles, indexed by parry's [`Bvh`], tested exactly
//! against the segment (radius 0) or the capsule of radius `r` (the robot's
//! exact swept disc).
//!
//! Two query paths, selectable with [`ParryQuery`]:
//! - [`ParryQuery::BvhWalk`] (default): walk the BVH, prune every node whose
//!   box grown by `r` the segment misses (Liang–Barsky slab test), and test
//!   each candidate rectangle with [`segment_box_distance`] `<= r`. Exact up to
//!   floating-point rounding, with **touching counted as blocked**: a capsule
//!   at distance exactly `r` from a rectangle (or a segment touching it at
//!   `r = 0`) is blocked, the same closed rule as
//!   [`crate::collision::BruteForceChecker`]. Pruning uses boxes grown by a
//!   small extra margin, so rounding in the prune never hides a tie; only the
//!   leaf test decides.
//! - [`ParryQuery::Generic`]: parry's own composite-shape queries on a
//!   [`Compound`] of cuboids (`intersection_test` with a segment at `r = 0`,
//!   `distance <= r` otherwise). Kept as the measured comparison; parry's
//!   GJK-based tests have their own tolerance, so exact ties may go either way.
//!
//! Points and segments whose disc leaves `[0, width] × [0, height]` are blocked.

use indoorsim_core::{Occupancy, Point, Real};
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Isometry, Vector};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use parry2d_f64::query;
use parry2d_f64::shape::{Compound, Cuboid, Segment, SharedShape};

use crate::collision::CollisionChecker;
use crate::collision::brute_force::{segment_box_distance, segment_meets_box};
use crate::collision::error::{CollisionError, non_negative};

/// Which query path a [`ParryChecker`] uses (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ParryQuery {
    /// Walk the BVH and test each candidate rectangle directly (exact).
    #[default]
    BvhWalk,
    /// parry's generic composite-shape query on a `Compound` of cuboids.
    Generic,
}

/// One merged rectangle of occupied cells: closed box `[min, max]`, cells.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    min: Point,
    max: Point,
}

/// Greedy decomposition of the blocked cells of `grid` into maximal-width
/// row runs grown downward while the whole run stays blocked and uncovered.
/// Every blocked cell ends up in exactly one rectangle.
fn decompose(grid: &impl Occupancy) -> Vec<Rect> {
    let (w, h) = (grid.width(), grid.height());
    let mut covered = vec![false; w * h];
    let mut rects = Vec::new();
    for row in 0..h {
        let mut col = 0;
        while col < w {
            if covered[row * w + col] || !grid.is_blocked(col, row) {
                col += 1;
                continue;
            }
            let mut end = col + 1;
            while end < w && !covered[row * w + end] && grid.is_blocked(end, row) {
                end += 1;
            }
            let mut bottom = row + 1;
            while bottom < h && (col..end).all(|c| !covered[bottom * w + c] && grid.is_blocked(c, bottom)) {
                bottom += 1;
            }
            for r in row..bottom {
                covered[r * w + col..r * w + end].fill(true);
            }
            rects
                .push(Rect { min: Point::new(col as Real, row as Real), max: Point::new(end as Real, bottom as Real) });
            col = end;
        }
    }
    rects
}

/// Exact checker for a disc robot of `radius` cells against the raw occupied
/// cells of a map, through parry's BVH (module docs).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::collision::{CollisionChecker, ParryChecker};
/// let raw = OccupancyGrid::from_ascii("........\n..##....\n........\n........\n........").unwrap();
/// let checker = ParryChecker::new(&raw, 1.0).unwrap();
/// // The capsule at distance exactly 1 from the wall touches it: blocked.
/// assert!(!checker.segment_free(Point::new(1.5, 3.0), Point::new(4.5, 3.0)));
/// assert!(checker.segment_free(Point::new(1.5, 3.01), Point::new(4.5, 3.01)));
/// ```
#[derive(Debug, Clone)]
pub struct ParryChecker {
    width: usize,
    height: usize,
    radius: Real,
    query: ParryQuery,
    /// One bit per raw cell: already covered by some rectangle.
    occupied: Vec<bool>,
    rects: Vec<Rect>,
    bvh: Bvh,
    /// Rectangles at the last full rebuild (for the re-merge policy).
    rects_at_rebuild: usize,
    /// The generic path's shape (built only for [`ParryQuery::Generic`]).
    compound: Option<Compound>,
}

impl ParryChecker {
    /// A checker over the blocked cells of `raw` for a disc of `radius`
    /// cells, walking the BVH ([`ParryQuery::BvhWalk`]).
    ///
    /// Fails when `radius` is negative or not finite.
    pub fn new(raw: &impl Occupancy, radius: Real) -> Result<Self, CollisionError> {
        Self::with_query(raw, radius, ParryQuery::BvhWalk)
    }

    /// Like [`ParryChecker::new`] with an explicit query path.
    pub fn with_query(raw: &impl Occupancy, radius: Real, query: ParryQuery) -> Result<Self, CollisionError> {
        let radius = non_negative("robot_radius", radius)?;
        let (width, height) = (raw.width(), raw.height());
        let mut occupied = vec![false; width * height];
        for row in 0..height {
            for col in 0..width {
                occupied[row * width + col] = raw.is_blocked(col, row);
            }
        }
        let mut checker = Self {
            width,
            height,
            radius,
            query,
            occupied,
            rects: Vec::new(),
            bvh: Bvh::new(),
            rects_at_rebuild: 0,
            compound: None,
        };
        checker.rebuild();
        Ok(checker)
    }

    /// The robot radius, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// The query path in use.
    pub fn query(&self) -> ParryQuery {
        self.query
    }

    /// Number of rectangles in the BVH.
    pub fn rect_count(&self) -> usize {
        self.rects.len()
    }

    /// Re-merges all occupied cells into rectangles and rebuilds the BVH
    /// (and the compound shape on the generic path).
    pub fn rebuild(&mut self) {
        struct Cells<'a>(&'a ParryChecker);
        impl Occupancy for Cells<'_> {
            fn width(&self) -> usize {
                self.0.width
            }
            fn height(&self) -> usize {
                self.0.height
            }
            fn is_blocked(&self, col: usize, row: usize) -> bool {
                self.0.occupied[row * self.0.width + col]
            }
        }
        self.rects = decompose(&Cells(self));
        self.rects_at_rebuild = self.rects.len();
        let leaves: Vec<Aabb> = self.rects.iter().map(|r| Aabb::new(r.min, r.max)).collect();
        self.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        self.rebuild_compound();
    }

    fn rebuild_compound(&mut self) {
        self.compound = (self.query == ParryQuery::Generic && !self.rects.is_empty()).then(|| {
            let shapes = self
                .rects
                .iter()
                .map(|r| {
                    let half = (r.max - r.min) * 0.5;
                    let centre = r.min + half;
                    (
                        Isometry::translation(centre.x, centre.y),
                        SharedShape::new(Cuboid::new(Vector::new(half.x, half.y))),
                    )
                })
                .collect();
            Compound::new(shapes)
        });
    }

    /// Incremental update: raw cells `(col, row)` became occupied. New cells
    /// are merged into horizontal runs (row by row) and inserted into the BVH
    /// as new leaves; once the leaves added since the last full merge exceed
    /// that merge's count (at least 1024), everything is re-merged with
    /// [`ParryChecker::rebuild`]. Already occupied or outside cells are ignored.
    pub fn mark_occupied(&mut self, raw_cells: &[(usize, usize)]) {
        let mut fresh: Vec<(usize, usize)> = raw_cells
            .iter()
            .copied()
            .filter(|&(c, r)| c < self.width && r < self.height && !self.occupied[r * self.width + c])
            .map(|(c, r)| (r, c))
            .collect();
        if fresh.is_empty() {
            return;
        }
        fresh.sort_unstable();
        fresh.dedup();
        for &(r, c) in &fresh {
            self.occupied[r * self.width + c] = true;
        }
        let mut i = 0;
        while i < fresh.len() {
            let (row, col) = fresh[i];
            let mut end = col + 1;
            i += 1;
            while i < fresh.len() && fresh[i] == (row, end) {
                end += 1;
                i += 1;
            }
            let rect =
                Rect { min: Point::new(col as Real, row as Real), max: Point::new(end as Real, row as Real + 1.0) };
            self.bvh.insert(Aabb::new(rect.min, rect.max), self.rects.len() as u32);
            self.rects.push(rect);
        }
        if self.rects.len() - self.rects_at_rebuild > self.rects_at_rebuild.max(1024) {
            self.rebuild();
        } else {
            self.rebuild_compound();
        }
    }

    /// Incremental update in both directions: each cell `(col, row)` of
    /// `cells` takes its state in `raw`. Only new occupied cells: as
    /// [`ParryChecker::mark_occupied`]; when some cell became free, its
    /// rectangle cannot be split in place, so everything is re-merged
    /// ([`ParryChecker::rebuild`]). Cells outside the grid are ignored.
    pub fn sync_cells(&mut self, cells: &[(usize, usize)], raw: &impl Occupancy) {
        let inside = |&&(c, r): &&(usize, usize)| c < self.width && r < self.height;
        let freed: Vec<usize> = cells
            .iter()
            .filter(inside)
            .filter(|&&(c, r)| !raw.is_blocked(c, r) && self.occupied[r * self.width + c])
            .map(|&(c, r)| r * self.width + c)
            .collect();
        let added: Vec<(usize, usize)> =
            cells.iter().filter(inside).filter(|&&(c, r)| raw.is_blocked(c, r)).copied().collect();
        if freed.is_empty() {
            self.mark_occupied(&added);
            return;
        }
        for index in freed {
            self.occupied[index] = false;
        }
        for (c, r) in added {
            self.occupied[r * self.width + c] = true;
        }
        self.rebuild();
    }

    /// The smallest distance from the segment `a → b` (a point when `a == b`)
    /// to an occupied cell's closed square, cells, when some square is
    /// nearer than `within`; `None` otherwise. Exact up to rounding (the
    /// leaf test is [`segment_box_distance`]); the robot radius plays no
    /// part. `within` bounds the search: subtrees farther away are skipped.
    ///
    /// ```
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// use indoorsim_planners::collision::ParryChecker;
    /// let raw = OccupancyGrid::from_ascii("......\n....#.\n......").unwrap();
    /// let rects = ParryChecker::new(&raw, 0.0).unwrap();
    /// let d = rects.occupied_distance(Point::new(0.5, 1.5), Point::new(2.0, 1.5), f64::INFINITY);
    /// assert_eq!(d, Some(2.0));
    /// assert_eq!(rects.occupied_distance(Point::new(0.5, 1.5), Point::new(0.5, 1.5), 3.0), None);
    /// ```
    pub fn occupied_distance(&self, a: Point, b: Point, within: Real) -> Option<Real> {
        let mut best = within;
        let mut found = false;
        self.bvh.traverse(|node| {
            if segment_box_distance(a, b, node.mins(), node.maxs()) >= best {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data() {
                let rect = self.rects[leaf as usize];
                let d = segment_box_distance(a, b, rect.min, rect.max);
                if d < best {
                    (best, found) = (d, true);
                }
            }
            TraversalAction::Continue
        });
        found.then_some(best)
    }

    /// Whether the disc stays inside the map's extent at `p` (NaN is outside).
    #[inline]
    fn inside(&self, p: Point) -> bool {
        let r = self.radius;
        p.x - r >= 0.0 && p.y - r >= 0.0 && p.x + r <= self.width as Real && p.y + r <= self.height as Real
    }

    fn walk_free(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        // Prune with boxes grown a little more than r: rounding never hides a tie.
        let grow = r + 1e-9 * (1.0 + r);
        let (lo, hi) = (a.inf(&b), a.sup(&b));
        let mut free = true;
        self.bvh.traverse(|node| {
            let (min, max) = (node.mins(), node.maxs());
            if min.x - grow > hi.x || min.y - grow > hi.y || max.x + grow < lo.x || max.y + grow < lo.y {
                return TraversalAction::Prune;
            }
            let g = nalgebra::Vector2::new(grow, grow);
            if !segment_meets_box(a, b, min - g, max + g) {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data() {
                let rect = self.rects[leaf as usize];
                if segment_box_distance(a, b, rect.min, rect.max) <= r {
                    free = false;
                    return TraversalAction::EarlyExit;
                }
            }
            TraversalAction::Continue
        });
        free
    }

    fn generic_free(&self, a: Point, b: Point) -> bool {
        let Some(compound) = &self.compound else {
            return true;
        };
        let id = Isometry::identity();
        let segment = Segment::new(a, b);
        if self.radius == 0.0 {
            !query::intersection_test(&id, &segment, &id, compound).unwrap_or(true)
        } else {
            query::distance(&id, &segment, &id, compound).is_ok_and(|d| d > self.radius)
        }
    }
}

impl CollisionChecker for ParryChecker {
    fn is_free(&self, p: Point) -> bool {
        self.segment_free(p, p)
    }

    fn resolution(&self) -> Real {
        1.0
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        if !self.inside(a) || !self.inside(b) {
            return false;
        }
        match self.query {
            ParryQuery::BvhWalk => self.walk_free(a, b),
            ParryQuery::Generic => self.generic_free(a, b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use indoorsim_core::OccupancyGrid;
    use proptest::prelude::*;

    fn grid() -> OccupancyGrid {
        OccupancyGrid::from_ascii(
            "..........
             ..........
             ...###....
             ...###....
             .......#..
             ..........
             ..........",
        )
        .unwrap()
    }

    #[test]
    fn decomposition_covers_each_blocked_cell_once() {
        let g = grid();
        let rects = decompose(&g);
        assert_eq!(rects.len(), 2);
        let mut count = vec![0; g.width() * g.height()];
        for r in &rects {
            for row in r.min.y as usize..r.max.y as usize {
                for col in r.min.x as usize..r.max.x as usize {
                    count[row * g.width() + col] += 1;
                }
            }
        }
        for row in 0..g.height() {
            for col in 0..g.width() {
                assert_eq!(count[row * g.width() + col], usize::from(g.is_blocked(col, row)));
            }
        }
    }

    proptest! {
        #[test]
        fn occupied_distance_equals_the_nearest_square(
            cells in prop::collection::vec(prop::bool::weighted(0.08), 24 * 18),
            (ax, ay, bx, by) in (0.0..24.0f64, 0.0..18.0f64, 0.0..24.0f64, 0.0..18.0f64),
            within in prop::sample::select(vec![2.0, 6.0, f64::INFINITY]),
        ) {
            let g = OccupancyGrid::from_cells(24, 18, cells.into_iter().map(u8::from).collect()).unwrap();
            let rects = ParryChecker::new(&g, 0.0).unwrap();
            let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
            let mut nearest = f64::INFINITY;
            for row in 0..18 {
                for col in 0..24 {
                    if g.is_blocked(col, row) {
                        let (min, max) = (Point::new(col as f64, row as f64), Point::new(col as f64 + 1.0, row as f64 + 1.0));
                        nearest = nearest.min(segment_box_distance(a, b, min, max));
                    }
                }
            }
            let expected = (nearest < within).then_some(nearest);
            prop_assert_eq!(rects.occupied_distance(a, b, within), expected);
        }
    }

    #[test]
    fn touching_counts_as_blocked() {
        let g = grid();
        for query in [ParryQuery::BvhWalk, ParryQuery::Generic] {
            let point = ParryChecker::with_query(&g, 0.0, query).unwrap();
            // Corner (6, 2) of the 3x2 block, along its top edge, and an end on its left side.
            assert!(!point.segment_free(Point::new(5.0, 1.0), Point::new(7.0, 3.0)), "{query:?}");
            assert!(!point.segment_free(Point::new(0.5, 2.0), Point::new(9.5, 2.0)), "{query:?}");
            assert!(!point.segment_free(Point::new(0.5, 3.0), Point::new(3.0, 3.0)), "{query:?}");
            assert!(point.segment_free(Point::new(0.5, 0.5), Point::new(9.5, 0.5)), "{query:?}");
        }
        let disc = ParryChecker::new(&g, 1.0).unwrap();
        // Distance exactly 1 below the block (y = 4 + 1) and exactly 1 above the single cell (7, 4).
        assert!(!disc.segment_free(Point::new(1.0, 5.0), Point::new(4.0, 5.0)));
        assert!(disc.segment_free(Point::new(1.0, 5.0 + 1e-9), Point::new(3.0, 5.0 + 1e-9)));
        assert!(!disc.is_free(Point::new(7.5, 3.0)));
        assert!(disc.is_free(Point::new(7.5, 3.0 - 1e-9)));
    }

    #[test]
    fn incremental_update_matches_full_build() {
        let g = grid();
        let mut checker = ParryChecker::new(&OccupancyGrid::new_free(10, 7), 0.5).unwrap();
        let cells: Vec<(usize, usize)> = (0..10)
            .flat_map(|c| (0..7).map(move |r| (c, r)))
            .filter(|&(c, r)| g.is_blocked(c, r))
            .chain([(100, 100), (3, 2)])
            .collect();
        checker.mark_occupied(&cells);
        assert_eq!(checker.rect_count(), 3); // the block's two row runs + the single cell
        let full = ParryChecker::new(&g, 0.5).unwrap();
        for (a, b) in
            [((0.5, 0.5), (9.5, 6.5)), ((0.5, 6.4), (9.5, 6.4)), ((1.0, 4.2), (4.0, 4.2)), ((1.0, 4.6), (9.0, 4.6))]
        {
            let (a, b) = (Point::new(a.0, a.1), Point::new(b.0, b.1));
            assert_eq!(checker.segment_free(a, b), full.segment_free(a, b));
        }
        checker.rebuild();
        assert_eq!(checker.rect_count(), 2);
    }

    #[test]
    fn empty_map_is_free_inside() {
        let checker = ParryChecker::new(&OccupancyGrid::new_free(4, 4), 0.0).unwrap();
        assert!(checker.segment_free(Point::new(0.0, 0.0), Point::new(4.0, 4.0)));
        assert!(!checker.segment_free(Point::new(0.0, 0.0), Point::new(4.1, 4.0)));
        assert!(ParryChecker::new(&OccupancyGrid::new_free(4, 4), -0.1).is_err());
    }

    fn case() -> impl Strategy<Value = (OccupancyGrid, Point, Point)> {
        (3usize..14, 3usize..14, 0.05f64..0.4).prop_flat_map(|(w, h, density)| {
            let grid = proptest::collection::vec(proptest::bool::weighted(density), w * h).prop_map(move |cells| {
                OccupancyGrid::from_cells(w, h, cells.into_iter().map(u8::from).collect()).unwrap()
            });
            let (wf, hf) = (w as Real, h as Real);
            let int = move || (0..=w as i64, 0..=h as i64).prop_map(|(x, y)| Point::new(x as Real, y as Real));
            let seg = prop_oneof![
                (int(), int()),
                (int(), 0..=w as i64).prop_map(|(a, x)| (a, Point::new(x as Real, a.y))),
                (int(), -8i64..=8, -8i64..=8).prop_map(|(k, dx, dy)| {
                    let d = nalgebra::Vector2::new(dx as Real * 0.25, dy as Real * 0.25);
                    (k - d, k + d)
                }),
                (-0.5..wf + 0.5, -0.5..hf + 0.5, -0.5..wf + 0.5, -0.5..hf + 0.5)
                    .prop_map(|(ax, ay, bx, by)| (Point::new(ax, ay), Point::new(bx, by))),
            ];
            (grid, seg).prop_map(|(g, (a, b))| (g, a, b))
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        #[test]
        fn bvh_walk_agrees_with_brute_force((grid, a, b) in case(), radius in prop_oneof![Just(0.0), Just(1.0), Just(3.0), 0.1f64..3.5]) {
            let fast = ParryChecker::new(&grid, radius).unwrap();
            let reference = BruteForceChecker::new(grid, radius);
            prop_assert_eq!(fast.segment_free(a, b), reference.segment_free(a, b), "{:?} -> {:?} r {}", a, b, radius);
        }

        #[test]
        fn generic_agrees_away_from_ties((grid, a, b) in case(), radius in prop_oneof![Just(0.0), 0.1f64..3.5]) {
            // Only where a footprint 1e-6 larger (smaller) gives the same answer: no tie to argue about.
            let robust_free = BruteForceChecker::new(grid.clone(), radius + 1e-6).segment_free(a, b);
            let robust_blocked = radius >= 1e-6 && !BruteForceChecker::new(grid.clone(), radius - 1e-6).segment_free(a, b);
            let generic = ParryChecker::with_query(&grid, radius, ParryQuery::Generic).unwrap();
            if robust_free {
                prop_assert!(generic.segment_free(a, b), "{:?} -> {:?} r {}", a, b, radius);
            }
            if robust_blocked {
                prop_assert!(!generic.segment_free(a, b), "{:?} -> {:?} r {}", a, b, radius);
            }
        }
    }
}
