//! Path metrics of a driven trajectory (SPEC §13 "Path metrics"): how close
//! the robot came to the walls and how much it turned per cell.
//!
//! - **Clearance** at a point is the distance from the robot's disc edge to
//!   the nearest ground-truth occupied square (unknown cells count as
//!   occupied, as for all ground truth) or to the map's edge, whichever is
//!   nearer: the centre's distance minus the radius, cells.
//!   `clearance_min` is the exact minimum over the whole driven path (every
//!   straight travel as a segment, not sampled); `clearance_mean` is the mean
//!   over the start pose and, along every straight travel, each whole cell of
//!   travel and its end. Turns in place do not move the centre and add no
//!   sample. A run cut short by a collision ends at the contact, so its
//!   `clearance_min` is 0 up to rounding.
//! - **Path irregularity** is `rotation_rad ÷ distance` (radians per cell),
//!   0 for a run that never travelled.

use indoorsim_core::kinematics::MotionSegment;
use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};
use indoorsim_planners::collision::ParryChecker;

use crate::observer::{MissionEvent, MissionObserver};

/// The occupied squares of a ground-truth map, indexed for distance queries.
#[derive(Debug, Clone)]
pub struct ClearanceField {
    width: Real,
    height: Real,
    occupied: ParryChecker,
}

impl ClearanceField {
    /// Indexes the occupied (and unknown) cells of `grid`.
    pub fn new(grid: &OccupancyGrid) -> Self {
        let occupied = ParryChecker::new(grid, 0.0).expect("radius 0 is valid");
        Self { width: grid.width() as Real, height: grid.height() as Real, occupied }
    }

    /// Distance from the segment `a → b` (inside the map) to the nearest
    /// occupied square or the map's edge, cells. Inside a rectangle the
    /// distance to its edge is smallest at an end of the segment.
    pub fn segment_distance(&self, a: Point, b: Point) -> Real {
        let edge = |p: Point| p.x.min(p.y).min(self.width - p.x).min(self.height - p.y).max(0.0);
        let to_edge = edge(a).min(edge(b));
        self.occupied.occupied_distance(a, b, to_edge).unwrap_or(to_edge)
    }

    /// Distance from `p` (inside the map) to the nearest occupied square or
    /// the map's edge, cells.
    pub fn point_distance(&self, p: Point) -> Real {
        self.segment_distance(p, p)
    }
}

/// The path metrics of one run (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathMetrics {
    /// Smallest clearance over the driven path, cells.
    pub clearance_min: Real,
    /// Mean clearance over the samples, cells.
    pub clearance_mean: Real,
    /// Rotation per cell travelled, radians per cell.
    pub path_irregularity: Real,
}

/// Collects the driven straight travels of a mission, passing every event
/// and transition on to `inner`.
#[derive(Debug)]
pub(crate) struct TravelRecorder<'a, O: ?Sized> {
    inner: &'a mut O,
    travels: Vec<(Point, Point)>,
}

impl<'a, O: MissionObserver + ?Sized> TravelRecorder<'a, O> {
    pub(crate) fn new(inner: &'a mut O) -> Self {
        Self { inner, travels: Vec::new() }
    }

    /// The straight travels driven, start → end, cells.
    pub(crate) fn travels(&self) -> &[(Point, Point)] {
        &self.travels
    }

    /// The wrapped observer, for a run that records nothing.
    pub(crate) fn inner(&mut self) -> &mut O {
        self.inner
    }
}

impl<O: MissionObserver + ?Sized> MissionObserver for TravelRecorder<'_, O> {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        match event {
            MissionEvent::Moved { segment: MotionSegment::Straight { start, end, .. } } => {
                self.travels.push((*start, *end));
            }
            // A turn-while-travel step (or a noisy travel) is measured along
            // its chord: off the arc by its sagitta, 4·10⁻⁴ cells for a
            // 1-cell step at π/2 rad/s and 20 cells/s.
            MissionEvent::Moved { segment: segment @ MotionSegment::Arc { .. } } if segment.distance() > 0.0 => {
                self.travels.push((segment.start_pose().position(), segment.end_pose().position()));
            }
            _ => {}
        }
        self.inner.on_event(event);
    }

    fn on_transition(&mut self, from: &crate::MissionState, to: &crate::MissionState) {
        self.inner.on_transition(from, to);
    }
}

/// The path metrics of a run that started at `start` and drove `travels`
/// (straight, in order), for a disc of `radius` cells that turned
/// `rotation_rad` in total over `distance` cells.
pub fn path_metrics(
    field: &ClearanceField,
    start: Point,
    travels: &[(Point, Point)],
    radius: Real,
    rotation_rad: Real,
    distance: Real,
) -> PathMetrics {
    let mut nearest = field.point_distance(start);
    let (mut sum, mut samples) = (nearest, 1usize);
    for &(a, b) in travels {
        nearest = nearest.min(field.segment_distance(a, b));
        let length = (b - a).norm();
        let whole = length.ceil() as usize;
        for k in 1..=whole {
            let at = if k == whole { b } else { a + (b - a) * (k as Real / length) };
            sum += field.point_distance(at);
            samples += 1;
        }
    }
    PathMetrics {
        clearance_min: nearest - radius,
        clearance_mean: sum / samples as Real - radius,
        path_irregularity: if distance > 0.0 { rotation_rad / distance } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use indoorsim_planners::collision::segment_box_distance;
    use proptest::prelude::*;

    /// Brute force: every occupied square and the four edges.
    fn reference_distance(grid: &OccupancyGrid, a: Point, b: Point) -> Real {
        let (w, h) = (grid.width() as Real, grid.height() as Real);
        let edge = |p: Point| p.x.min(p.y).min(w - p.x).min(h - p.y);
        let mut best = edge(a).min(edge(b));
        for row in 0..grid.height() {
            for col in 0..grid.width() {
                if grid.is_blocked(col, row) {
                    let (min, max) =
                        (Point::new(col as Real, row as Real), Point::new(col as Real + 1.0, row as Real + 1.0));
                    best = best.min(segment_box_distance(a, b, min, max));
                }
            }
        }
        best
    }

    fn grid_and_path() -> impl Strategy<Value = (OccupancyGrid, Vec<Point>)> {
        (
            prop::collection::vec(prop::bool::weighted(0.06), 30 * 20),
            prop::collection::vec((0.0..30.0f64, 0.0..20.0f64), 1..6),
        )
            .prop_map(|(cells, points)| {
                let grid = OccupancyGrid::from_cells(30, 20, cells.into_iter().map(u8::from).collect()).unwrap();
                (grid, points.into_iter().map(|(x, y)| Point::new(x, y)).collect())
            })
    }

    proptest! {
        #[test]
        fn path_metrics_match_a_brute_force_reference((grid, points) in grid_and_path(), radius in 0.0..2.0f64) {
            let field = ClearanceField::new(&grid);
            let travels: Vec<(Point, Point)> = points.windows(2).map(|w| (w[0], w[1])).collect();
            let distance: Real = travels.iter().map(|(a, b)| (b - a).norm()).sum();
            let metrics = path_metrics(&field, points[0], &travels, radius, 1.5, distance);
            // Minimum: exact over each segment.
            let exact_min = travels.iter().map(|&(a, b)| reference_distance(&grid, a, b))
                .fold(reference_distance(&grid, points[0], points[0]), Real::min);
            prop_assert!((metrics.clearance_min - (exact_min - radius)).abs() < 1e-9);
            // Mean: the documented samples, each by brute force.
            let mut samples = vec![points[0]];
            for &(a, b) in &travels {
                let length = (b - a).norm();
                let whole = length.ceil() as usize;
                samples.extend((1..whole).map(|k| a + (b - a) * (k as Real / length)));
                if whole > 0 {
                    samples.push(b);
                }
            }
            let mean = samples.iter().map(|&p| reference_distance(&grid, p, p)).sum::<Real>() / samples.len() as Real;
            prop_assert!((metrics.clearance_mean - (mean - radius)).abs() < 1e-9);
            prop_assert!(metrics.clearance_min <= metrics.clearance_mean + 1e-12);
            let irregularity = if distance > 0.0 { 1.5 / distance } else { 0.0 };
            prop_assert_eq!(metrics.path_irregularity, irregularity);
        }
    }

    #[test]
    fn clearance_counts_the_map_edge_and_a_standing_robot() {
        let grid = OccupancyGrid::from_ascii(".....\n.....\n.....").unwrap();
        let field = ClearanceField::new(&grid);
        let m = path_metrics(&field, Point::new(2.5, 1.5), &[], 0.5, 0.3, 0.0);
        assert_eq!((m.clearance_min, m.clearance_mean, m.path_irregularity), (1.0, 1.0, 0.0));
    }
}
