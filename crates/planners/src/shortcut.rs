//! Route shortcutting: a planner variant that runs an inner planner and then
//! straightens its route (SPEC §5 *beyond*; SPEC §12 keeps it a separately
//! named planner, `<inner>+shortcut`, so default results stay vanilla).
//!
//! 1. Plan with the inner planner (its RNG draws are the only random ones;
//!    shortcutting draws none).
//! 2. Shortcut greedily: from the current route point, jump to the farthest
//!    later route point whose straight segment is free, and repeat from
//!    there until the goal. A jump is free when each of its equal pieces of
//!    at most λ is free on the request's checker; the next point is the
//!    fallback, its edge having been checked by the inner planner.
//! 3. The route is the pieces of the jumps, so every edge of it was checked
//!    free and is at most λ long; it still starts at the start and ends at
//!    the exact goal, and it is never longer than the inner route (each jump
//!    replaces a sub-path by its chord).
//!
//! When only the exact footprint is free at the start (a newly inflated
//! margin covers it, SPEC §12), the inner planner's first edge, which it
//! checked with the exact footprint, is kept as it is and shortcutting starts
//! at its end, so every other edge is checked against the inflated map.
//!
//! Planners that time their edges against predicted movers (RRT-Dynamic)
//! cannot be wrapped: a shortcut changes arrival times, so the timed checks
//! would no longer hold without re-timing the route.
//!
//! Reference: greedy line-of-sight shortcutting, as surveyed by R. Geraerts
//! and M. H. Overmars, "Creating high-quality paths for motion planning",
//! IJRR 2007 (here deterministic: the farthest visible point, not a random
//! pair).

use indoorsim_core::{Point, Real};

use crate::collision::CollisionChecker;
use crate::planner::{Plan, PlanError, PlanRequest, Planner, PlannerInfo};
use crate::registry::shortcut_name;
use crate::steer::Stopwatch;

/// The shortcutting variant of an inner planner (`rrt+shortcut`, …).
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, Rrt, Shortcut, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("..........\n....##....\n....##....\n..........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(9.5, 2.5), Bounds::of_map(10, 4));
/// req.range = 2.0;
/// let mut planner = Shortcut::new(Box::new(Rrt::default())).unwrap();
/// assert_eq!(planner.name(), "rrt+shortcut");
/// let plan = planner.plan(&req, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1)).unwrap();
/// assert_eq!((plan.route.first(), plan.route.last()), (Some(&req.start), Some(&req.goal)));
/// assert!(plan.route.windows(2).all(|w| (w[1] - w[0]).norm() <= 2.0 + 1e-9));
/// ```
#[derive(Debug)]
pub struct Shortcut {
    inner: Box<dyn Planner>,
    name: &'static str,
}

impl Shortcut {
    /// Wraps `inner`; the variant's name is the registry's
    /// `<inner>+shortcut`. A planner the registry has no shortcut variant
    /// of — one that predicts movers over time (its timed edges cannot be
    /// shortcut without re-timing them), or one it does not know — is
    /// refused with [`PlanError::InvalidParameter`].
    pub fn new(inner: Box<dyn Planner>) -> Result<Self, PlanError> {
        let name = if inner.predicts_movers() { None } else { shortcut_name(inner.name()) };
        let Some(name) = name else {
            return Err(PlanError::InvalidParameter {
                name: "inner".into(),
                value: inner.name().into(),
                expected: "a registered planner with untimed edges (timed edges cannot be shortcut without re-timing)"
                    .into(),
            });
        };
        Ok(Self::named(inner, name))
    }

    /// Wraps `inner` as the registered variant `name`.
    pub(crate) fn named(inner: Box<dyn Planner>, name: &'static str) -> Self {
        Self { inner, name }
    }

    /// The wrapped planner.
    pub fn inner(&self) -> &dyn Planner {
        self.inner.as_ref()
    }
}

impl Planner for Shortcut {
    fn name(&self) -> &'static str {
        self.name
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: self.name,
            summary: "the route of the planner named before `+`, shortcut greedily to the farthest free route point",
            reference: "R. Geraerts, M. H. Overmars, Creating high-quality paths for motion planning, 2007",
            params: self.inner.info().params,
        }
    }

    fn set_record_tree(&mut self, on: bool) {
        self.inner.set_record_tree(on);
    }

    fn plan(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut plan = self.inner.plan(req, rng)?;
        // The inner planner validated the request and the endpoints; this one
        // check tells whether its first edge used the exact footprint.
        let keep_first = !req.checker.is_free(req.start);
        let mut checks = 1;
        plan.route = shortcut(&plan.route, keep_first, req.range, req.checker, &mut checks);
        plan.stats.collision_checks += checks;
        plan.stats.time_s = watch.elapsed_s();
        Ok(plan)
    }
}

/// The greedy shortcut of `route` (steps 2–3 of the module doc), pieces at
/// most `range` apart; `keep_first` keeps the first edge unchanged. Adds the
/// segment checks made to `checks`.
fn shortcut(
    route: &[Point],
    keep_first: bool,
    range: Real,
    checker: &dyn CollisionChecker,
    checks: &mut u64,
) -> Vec<Point> {
    let Some(&start) = route.first() else {
        return Vec::new();
    };
    let last = route.len() - 1;
    let mut out = vec![start];
    let mut i = 0;
    if keep_first && last >= 1 {
        out.push(route[1]);
        i = 1;
    }
    while i < last {
        let jump = (i + 2..=last)
            .rev()
            .find(|&j| {
                pieces(route[i], route[j], range).all(|(a, b)| {
                    *checks += 1;
                    checker.segment_free(a, b)
                })
            })
            .unwrap_or(i + 1);
        out.extend(pieces(route[i], route[jump], range).map(|(_, b)| b));
        i = jump;
    }
    out
}

/// The equal pieces `(from, to)` of the segment `a → b`, as few as keep each
/// at most `range` long; the last one ends exactly at `b`.
pub(crate) fn pieces(a: Point, b: Point, range: Real) -> impl Iterator<Item = (Point, Point)> {
    let n = ((b - a).norm() / range).ceil().max(1.0) as usize;
    let at = move |k: usize| if k == n { b } else { a + (b - a) * (k as Real / n as Real) };
    (1..=n).map(move |k| (at(k - 1), at(k)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use crate::planner::Bounds;
    use crate::{Rrt, RrtDynamic, RrtStar, by_name};
    use indoorsim_core::OccupancyGrid;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn shortcut_straightens_a_detour_in_one_room() {
        let grid = OccupancyGrid::new_free(40, 40);
        let checker = BruteForceChecker::new(grid, 0.5);
        let route = [Point::new(2.0, 2.0), Point::new(30.0, 5.0), Point::new(5.0, 30.0), Point::new(35.0, 35.0)];
        let mut checks = 0;
        let out = shortcut(&route, false, 10.0, &checker, &mut checks);
        assert_eq!(out.len(), 6, "{out:?}");
        assert_eq!((out[0], out[5]), (route[0], route[3]));
        let d = (route[3] - route[0]) / 5.0;
        for (k, p) in out.iter().enumerate() {
            assert!((route[0] + d * k as Real - p).norm() < 1e-9, "point {k} off the chord: {p:?}");
        }
        assert_eq!(checks, 5, "the first jump tried is the whole chord, in five pieces");
    }

    #[test]
    fn shortcut_keeps_the_first_edge_out_of_an_inflated_margin() {
        let grid = OccupancyGrid::new_free(40, 40);
        let checker = BruteForceChecker::new(grid, 0.5);
        let route = [Point::new(2.0, 2.0), Point::new(2.0, 9.0), Point::new(9.0, 9.0), Point::new(16.0, 16.0)];
        let mut checks = 0;
        let out = shortcut(&route, true, 50.0, &checker, &mut checks);
        assert_eq!(out, [route[0], route[1], route[3]]);
        assert_eq!(checks, 1);
    }

    #[test]
    fn shortcut_one_point_route_stays_one_point() {
        let checker = BruteForceChecker::new(OccupancyGrid::new_free(10, 10), 0.0);
        let p = Point::new(3.0, 3.0);
        let mut checks = 0;
        assert_eq!(shortcut(&[p], false, 5.0, &checker, &mut checks), [p]);
        assert_eq!(shortcut(&[p], true, 5.0, &checker, &mut checks), [p]);
        assert_eq!(checks, 0);
    }

    #[test]
    fn variants_name_themselves_from_the_registry() {
        let variant = Shortcut::new(Box::new(RrtStar::default())).unwrap();
        assert_eq!(variant.name(), "rrt-star+shortcut");
        assert_eq!(variant.info().name, "rrt-star+shortcut");
        assert_eq!(variant.info().params, RrtStar::default().info().params);
        assert!(std::ptr::eq(variant.name(), by_name("rrt-star+shortcut").unwrap().name()));
    }

    #[test]
    fn planners_with_timed_edges_are_refused() {
        let err = Shortcut::new(Box::new(RrtDynamic::default())).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { ref value, .. } if value == "rrt-dynamic"), "{err:?}");
        let twice = Shortcut::new(by_name("rrt+shortcut").unwrap()).unwrap_err();
        assert!(matches!(twice, PlanError::InvalidParameter { ref value, .. } if value == "rrt+shortcut"));
    }

    #[test]
    fn inner_failures_pass_through() {
        let checker = BruteForceChecker::new(OccupancyGrid::new_free(10, 10), 0.0);
        let mut req = PlanRequest::new(&checker, Point::new(1.0, 1.0), Point::new(11.0, 5.0), Bounds::of_map(10, 10));
        let mut variant = Shortcut::new(Box::new(Rrt::default())).unwrap();
        assert_eq!(variant.plan(&req, &mut ChaCha8Rng::seed_from_u64(0)), Err(PlanError::GoalBlocked));
        req.goal = Point::new(5.0, 5.0);
        req.range = 0.0;
        assert!(matches!(
            variant.plan(&req, &mut ChaCha8Rng::seed_from_u64(0)),
            Err(PlanError::InvalidParameter { .. })
        ));
    }
}
