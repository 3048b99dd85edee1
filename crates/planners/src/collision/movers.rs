//! Tracked moving obstacles and the checker that adds them to a static map
//! checker (SPEC §12).
//!
//! Movers are discs (boxes are given as their bounding disc). For the
//! untimed queries they are static discs at their observed positions; for
//! [`TimedChecker::segment_free_during`] each is predicted at constant
//! velocity from the time it was observed, and the robot's linear motion is
//! tested against it in closed form: the relative position
//! `d(t) = robot(t) − mover(t)` is affine in `t`, so its minimum norm over
//! `[t0, t1]` is at the clamped vertex of a parabola. The pair is blocked
//! when that minimum is `<= robot radius + mover radius + safety margin`
//! (touching is blocked, as everywhere).

use indoorsim_core::{MoverShape, MoverState, Point, Real, Vector};

use crate::collision::error::{CollisionError, non_negative};
use crate::collision::grid_cells::fresh_identity;
use crate::collision::{
    CollisionChecker, GridCells, GridRevision, TimedChecker, point_box_distance, point_segment_distance,
};

/// A moving obstacle as perception reports it: a disc with a constant
/// velocity, observed at the owning checker's `t_observed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedMover {
    /// Centre at the observation time, cells.
    pub center: Point,
    /// Velocity, cells/s.
    pub velocity: Vector,
    /// Radius of the disc (a box's bounding disc), cells.
    pub radius: Real,
}

impl TrackedMover {
    /// The tracked form of a mover's state: discs keep their radius, boxes
    /// become their bounding disc (`hypot(half_width, half_height)`).
    ///
    /// ```
    /// use indoorsim_core::{MoverShape, MoverState, Point, Vector};
    /// use indoorsim_planners::collision::TrackedMover;
    /// let state = MoverState {
    ///     id: 0,
    ///     shape: MoverShape::Box { half_width: 3.0, half_height: 4.0 },
    ///     center: Point::new(10.0, 10.0),
    ///     velocity: Vector::new(1.0, 0.0),
    /// };
    /// assert_eq!(TrackedMover::from_state(&state).radius, 5.0);
    /// ```
    pub fn from_state(state: &MoverState) -> Self {
        let radius = match state.shape {
            MoverShape::Disc { radius } => radius,
            MoverShape::Box { half_width, half_height } => half_width.hypot(half_height),
        };
        Self { center: state.center, velocity: state.velocity, radius }
    }

    /// Predicted centre `dt` seconds after the observation, cells.
    pub fn position_after(&self, dt: Real) -> Point {
        self.center + self.velocity * dt
    }
}

/// Minimum distance over `s ∈ [0, duration]` of `|d0 + w·s|` (closed form).
fn min_distance_linear(d0: Vector, w: Vector, duration: Real) -> Real {
    let ww = w.norm_squared();
    let s = if ww > 0.0 { (-d0.dot(&w) / ww).clamp(0.0, duration) } else { 0.0 };
    (d0 + w * s).norm()
}

/// A static map checker plus tracked movers (module docs). Untimed queries
/// see the movers as discs at their observed centres, grown by the robot
/// radius and the safety margin; timed queries predict them.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point, Vector};
/// use indoorsim_planners::collision::{CollisionChecker, MoverChecker, ParryChecker, TimedChecker, TrackedMover};
/// let map = ParryChecker::new(&OccupancyGrid::new_free(40, 20), 1.0).unwrap();
/// // A person at (20, 2) walking down at 2 cells/s, seen at t = 0.
/// let person = TrackedMover { center: Point::new(20.0, 2.0), velocity: Vector::new(0.0, 2.0), radius: 1.0 };
/// let checker = MoverChecker::new(map, 1.0, 0.0, vec![person], 0.0).unwrap();
/// let (a, b) = (Point::new(5.0, 10.0), Point::new(35.0, 10.0));
/// assert!(checker.segment_free(a, b)); // the person is not on the corridor yet
/// assert!(!checker.segment_free_during(a, b, 0.0, 7.5)); // but crosses it when we do
/// assert!(checker.segment_free_during(a, b, 0.0, 1.0)); // unless we are fast
/// ```
#[derive(Debug, Clone)]
pub struct MoverChecker<C> {
    map: C,
    robot_radius: Real,
    safety_margin: Real,
    movers: Vec<TrackedMover>,
    t_observed: Real,
    /// The identity of the current movers in the [`GridCells`] view: 0
    /// without movers, a fresh one at each [`MoverChecker::set_movers`] with
    /// movers (grid planners keeping state then start afresh).
    movers_identity: u64,
}

/// Checks every mover's fields (finite, radius `>= 0`).
fn validate_movers(movers: &[TrackedMover]) -> Result<(), CollisionError> {
    for (index, m) in movers.iter().enumerate() {
        let bad = |field, value: Real, expected| Err(CollisionError::InvalidMover { index, field, value, expected });
        if let Some(&v) = m.center.coords.iter().find(|v| !v.is_finite()) {
            return bad("center", v, "finite");
        }
        if let Some(&v) = m.velocity.iter().find(|v| !v.is_finite()) {
            return bad("velocity", v, "finite");
        }
        if !(m.radius.is_finite() && m.radius >= 0.0) {
            return bad("radius", m.radius, ">= 0 and finite");
        }
    }
    Ok(())
}

impl<C: CollisionChecker> MoverChecker<C> {
    /// Combines the static checker `map` (already built for the robot's
    /// footprint) with `movers` observed at simulated time `t_observed`
    /// (seconds). `robot_radius` and `safety_margin` (cells, `>= 0`) set the
    /// clearance kept from every mover.
    pub fn new(
        map: C,
        robot_radius: Real,
        safety_margin: Real,
        movers: Vec<TrackedMover>,
        t_observed: Real,
    ) -> Result<Self, CollisionError> {
        let robot_radius = non_negative("robot_radius", robot_radius)?;
        let safety_margin = non_negative("safety_margin", safety_margin)?;
        let mut checker =
            Self { map, robot_radius, safety_margin, movers: Vec::new(), t_observed: 0.0, movers_identity: 0 };
        checker.set_movers(movers, t_observed)?;
        Ok(checker)
    }

    /// Replaces the tracked movers (the latest scan's) observed at
    /// `t_observed` seconds. Fails on non-finite fields or time; the old
    /// movers are kept then.
    pub fn set_movers(&mut self, movers: Vec<TrackedMover>, t_observed: Real) -> Result<(), CollisionError> {
        validate_movers(&movers)?;
        if !t_observed.is_finite() {
            return Err(CollisionError::InvalidParameter { name: "t_observed", value: t_observed, expected: "finite" });
        }
        self.movers_identity = if movers.is_empty() { 0 } else { fresh_identity() };
        self.movers = movers;
        self.t_observed = t_observed;
        Ok(())
    }

    /// The tracked movers.
    pub fn movers(&self) -> &[TrackedMover] {
        &self.movers
    }

    /// When the movers were observed, simulated seconds.
    pub fn t_observed(&self) -> Real {
        self.t_observed
    }

    /// The static map checker.
    pub fn map(&self) -> &C {
        &self.map
    }

    /// Mutable access to the static map checker (for incremental updates).
    pub fn map_mut(&mut self) -> &mut C {
        &mut self.map
    }

    /// Whether `a → b` keeps clear of every mover held at its observed centre.
    fn clear_of_static_movers(&self, a: Point, b: Point) -> bool {
        self.movers
            .iter()
            .all(|m| point_segment_distance(m.center, a, b) > self.robot_radius + m.radius + self.safety_margin)
    }
}

impl<C: CollisionChecker> CollisionChecker for MoverChecker<C> {
    fn is_free(&self, p: Point) -> bool {
        self.map.is_free(p) && self.clear_of_static_movers(p, p)
    }

    fn resolution(&self) -> Real {
        self.map.resolution()
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.map.segment_free(a, b) && self.clear_of_static_movers(a, b)
    }

    fn segment_free_exact(&self, a: Point, b: Point) -> bool {
        self.map.segment_free_exact(a, b) && self.clear_of_static_movers(a, b)
    }

    fn is_free_exact(&self, p: Point) -> bool {
        self.map.is_free_exact(p) && self.clear_of_static_movers(p, p)
    }

    /// The static map's cells, with the cells near a tracked mover blocked
    /// too when there are movers (see the [`GridCells`] impl).
    fn grid_cells(&self) -> Option<&dyn GridCells> {
        let map = self.map.grid_cells()?;
        if self.movers.is_empty() { Some(map) } else { Some(self) }
    }
}

/// The static map's cells plus the movers as static discs: a cell is also
/// blocked when its closed square comes within the sum of the robot radius,
/// the mover's radius and the safety margin of a mover's centre (so segments inside free squares keep
/// clear of every mover, as [`CollisionChecker::segment_free`] requires).
/// The revision's identity pairs the map's with the movers' (a new one per
/// [`MoverChecker::set_movers`]), so keeping search state across a change
/// of movers is refused. Only used while [`CollisionChecker::grid_cells`]
/// of the map offers cells.
impl<C: CollisionChecker> GridCells for MoverChecker<C> {
    fn width(&self) -> usize {
        self.map.grid_cells().map_or(0, |g| g.width())
    }

    fn height(&self) -> usize {
        self.map.grid_cells().map_or(0, |g| g.height())
    }

    fn cell_blocked(&self, col: usize, row: usize) -> bool {
        let Some(map) = self.map.grid_cells() else {
            return true;
        };
        map.cell_blocked(col, row) || {
            let (min, max) = (Point::new(col as Real, row as Real), Point::new(col as Real + 1.0, row as Real + 1.0));
            self.movers
                .iter()
                .any(|m| point_box_distance(m.center, min, max) <= self.robot_radius + m.radius + self.safety_margin)
        }
    }

    fn revision(&self) -> GridRevision {
        let mut revision =
            self.map.grid_cells().map_or(GridRevision { identity: (0, 0), changes: 0 }, |g| g.revision());
        revision.identity.1 = self.movers_identity;
        revision
    }

    fn changes_since(&self, since: GridRevision, changed: &mut dyn FnMut(usize, usize)) -> bool {
        if since.identity.1 != self.movers_identity {
            return false;
        }
        let Some(map) = self.map.grid_cells() else {
            return false;
        };
        map.changes_since(GridRevision { identity: (since.identity.0, map.revision().identity.1), ..since }, changed)
    }
}

impl<C: CollisionChecker> TimedChecker for MoverChecker<C> {
    /// The static map along `a → b`, then each mover predicted from
    /// `t_observed`: the robot at `a + (b − a)(t − t0)/(t1 − t0)`. With
    /// `t1 == t0` the sweep is instantaneous (movers frozen at `t0`); NaN
    /// times or `t1 < t0` are never free.
    fn segment_free_during(&self, a: Point, b: Point, t0: Real, t1: Real) -> bool {
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0 && self.map.segment_free(a, b)) {
            return false;
        }
        let duration = t1 - t0;
        let robot_velocity = if duration > 0.0 { (b - a) / duration } else { Vector::zeros() };
        self.movers.iter().all(|m| {
            let clearance = self.robot_radius + m.radius + self.safety_margin;
            let m0 = m.position_after(t0 - self.t_observed);
            let min = if duration > 0.0 {
                min_distance_linear(a - m0, robot_velocity - m.velocity, duration)
            } else {
                point_segment_distance(m0, a, b)
            };
            min > clearance
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use indoorsim_core::OccupancyGrid;
    use proptest::prelude::*;

    fn open(movers: Vec<TrackedMover>, margin: Real) -> MoverChecker<BruteForceChecker> {
        let map = BruteForceChecker::new(OccupancyGrid::new_free(100, 100), 1.0);
        MoverChecker::new(map, 1.0, margin, movers, 10.0).unwrap()
    }

    fn mover(x: Real, y: Real, vx: Real, vy: Real, r: Real) -> TrackedMover {
        TrackedMover { center: Point::new(x, y), velocity: Vector::new(vx, vy), radius: r }
    }

    #[test]
    fn untimed_queries_see_movers_where_they_were_observed() {
        let c = open(vec![mover(50.0, 50.0, 5.0, 0.0, 2.0)], 0.0);
        assert!(!c.is_free(Point::new(53.0, 50.0))); // distance 3 = 1 + 2: touching
        assert!(c.is_free(Point::new(53.01, 50.0)));
        assert!(!c.segment_free(Point::new(40.0, 47.0), Point::new(60.0, 47.0)));
        assert!(c.segment_free(Point::new(40.0, 46.9), Point::new(60.0, 46.9)));
        assert!(!c.segment_free_exact(Point::new(40.0, 47.0), Point::new(60.0, 47.0)));
    }

    #[test]
    fn safety_margin_grows_the_clearance() {
        let c = open(vec![mover(50.0, 50.0, 0.0, 0.0, 2.0)], 0.5);
        assert!(!c.is_free(Point::new(53.4, 50.0)));
        assert!(c.is_free(Point::new(53.6, 50.0)));
    }

    #[test]
    fn timed_query_predicts_from_the_observation_time() {
        // Observed at t = 10 at x = 50, moving +x at 5 cells/s: at t = 12 it is at x = 60.
        let c = open(vec![mover(50.0, 50.0, 5.0, 0.0, 2.0)], 0.0);
        let p = Point::new(60.0, 50.0);
        assert!(!c.segment_free_during(p, p, 11.9, 12.1)); // standing where it will pass
        assert!(c.segment_free_during(p, p, 13.0, 20.0)); // it has gone by (x >= 65 from t = 13)
        // Robot following right behind it at the same speed never closes in.
        assert!(c.segment_free_during(Point::new(40.0, 50.0), Point::new(50.0, 50.0), 10.0, 12.0));
        // Head-on: meets it.
        assert!(!c.segment_free_during(Point::new(80.0, 50.0), Point::new(60.0, 50.0), 10.0, 14.0));
    }

    #[test]
    fn timed_query_checks_the_static_map_and_bad_times() {
        let c = open(vec![], 0.0);
        assert!(!c.segment_free_during(Point::new(0.5, 5.0), Point::new(5.0, 5.0), 0.0, 1.0));
        assert!(c.segment_free_during(Point::new(5.0, 5.0), Point::new(9.0, 5.0), 0.0, 1.0));
        assert!(!c.segment_free_during(Point::new(5.0, 5.0), Point::new(9.0, 5.0), 1.0, 0.0));
        assert!(!c.segment_free_during(Point::new(5.0, 5.0), Point::new(9.0, 5.0), Real::NAN, 1.0));
    }

    #[test]
    fn bad_movers_are_rejected_with_their_index() {
        let map = BruteForceChecker::new(OccupancyGrid::new_free(10, 10), 0.0);
        let err = MoverChecker::new(
            map,
            0.0,
            0.0,
            vec![mover(1.0, 1.0, 0.0, 0.0, 1.0), mover(1.0, Real::NAN, 0.0, 0.0, 1.0)],
            0.0,
        )
        .unwrap_err();
        assert!(matches!(err, CollisionError::InvalidMover { index: 1, field: "center", .. }));
        assert_eq!(err.to_string(), "tracked mover 1: center must be finite, got NaN");
        let map = BruteForceChecker::new(OccupancyGrid::new_free(10, 10), 0.0);
        assert!(MoverChecker::new(map, 0.0, -1.0, vec![], 0.0).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Closed form against dense sampling: the sampled minimum is never
        /// below the closed form, and never above it by more than the
        /// distance travelled (relative) in half a sampling step.
        #[test]
        fn closed_form_matches_dense_sampling(
            ax in 10.0..90.0f64, ay in 10.0..90.0f64, bx in 10.0..90.0f64, by in 10.0..90.0f64,
            mx in 0.0..100.0f64, my in 0.0..100.0f64, vx in -10.0..10.0f64, vy in -10.0..10.0f64,
            r in 0.0..5.0f64, t0 in 10.0..20.0f64, dt in 0.0..10.0f64, standing in proptest::bool::weighted(0.2),
        ) {
            let a = Point::new(ax, ay);
            let b = if standing { a } else { Point::new(bx, by) };
            let m = mover(mx, my, vx, vy, r);
            let t1 = t0 + dt;
            let steps = 20_000;
            let (mut sampled, mut step_motion) = (Real::INFINITY, 0.0);
            for i in 0..=steps {
                let s = i as Real / steps as Real;
                let robot = a + (b - a) * s;
                let other = m.position_after(t0 + dt * s - 10.0);
                sampled = sampled.min((robot - other).norm());
                step_motion = ((b - a) - m.velocity * dt).norm() / steps as Real;
            }
            let d0 = a - m.position_after(t0 - 10.0);
            let w = if dt > 0.0 { (b - a) / dt - m.velocity } else { Vector::zeros() };
            let closed = if dt > 0.0 { min_distance_linear(d0, w, dt) } else { point_segment_distance(m.position_after(t0 - 10.0), a, b) };
            prop_assert!(closed <= sampled + 1e-9);
            prop_assert!(sampled <= closed + step_motion + 1e-9);
            // And the checker's verdict follows the closed form with clearance 1 + r.
            let c = open(vec![m], 0.0);
            let free = c.segment_free_during(a, b, t0, t1);
            prop_assert_eq!(free, closed > 1.0 + r);
        }
    }
}
