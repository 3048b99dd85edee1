//! Informed RRT*: RRT* that, once it has a route, samples only where a
//! shorter one can be (Gammell, Srinivasa & Barfoot 2014, "Informed RRT*:
//! Optimal sampling-based path planning focused via direct sampling of an
//! admissible ellipsoidal heuristic").
//!
//! Everything is RRT*'s (`rrt_star.rs`: goal bias, `near` radius rule,
//! `choose_parent`, `rewire`, `refine_samples` after the first route, the
//! same parameters with 5,000 refinement samples by default:
//! [`InformedRrtStarParams`]) except the sample: with a best route cost `c` so far,
//! a point can lie on a shorter route only inside the ellipse with foci
//! start and goal whose points' distance sum is below `c` (in the plane the
//! prolate hyperspheroid is that ellipse: semi-major axis `c / 2`, semi-minor
//! `√(c² − c_min²) / 2`, `c_min` = |goal − start|). Samples are drawn from
//! it directly — a uniform point of the unit disc (`r = √u`, `φ = 2πv`)
//! stretched and rotated onto the ellipse — and redrawn while they fall
//! outside the bounds (up to [`TRIES`] times, then uniform in the bounds).
//! Before the first route, and for the goal-bias coin, it samples as RRT*.
//! The measure μ of the `near` radius rule is then the smaller of the
//! bounds' area and the ellipse's (OMPL's "pruned measure": the samples
//! crowd into the ellipse, so the bounds' area would keep the radius, and
//! the rewiring work per sample, large). The tree is not pruned.

use std::cell::Cell;

use indoorsim_core::{Point, Real};
use rand::RngExt;

use crate::grow::{finish, route_to, tree_planner};
use crate::params::{InformedRrtStarParams, Params};
use crate::planner::{Bounds, Plan, PlanError, PlanRequest};
use crate::rrt_star::{Lengths, Neighbours, Star, cheapest_goal_parent, refine};
use crate::steer::{Checks, Stopwatch, sample_uniform};
use crate::tree::Tree;

/// Ellipse draws before a sample falls back to uniform in the bounds.
pub(crate) const TRIES: usize = 64;

/// The Informed RRT* planner (`informed-rrt-star`). Buffers are kept
/// between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, InformedRrtStar, PlanRequest, Planner, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// req.range = 3.0;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = InformedRrtStar::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// ```
#[derive(Debug, Default)]
pub struct InformedRrtStar {
    params: InformedRrtStarParams,
    record_tree: bool,
    tree: Tree,
    neighbours: Neighbours,
    goal_parents: Vec<u32>,
}

impl InformedRrtStar {
    /// An Informed RRT* with `params`, validated.
    pub fn new(params: InformedRrtStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self::with_params(params))
    }

    /// An Informed RRT* with `params`, already validated.
    pub(crate) fn with_params(params: InformedRrtStarParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The current parameters.
    pub fn params(&self) -> &InformedRrtStarParams {
        &self.params
    }

    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        self.tree.reset(req.start, &req.bounds, req.range);
        let params = self.params.as_rrt_star();
        let bounds_area = req.bounds.area();
        let measure = Cell::new(bounds_area);
        let mut join = Star::with_measure(Lengths, &params, req, &mut self.neighbours, &measure);
        let ellipse = Focus::new(req.start, req.goal);
        let goal_bias = self.params.goal_bias;
        let (last, iterations) = refine(
            &mut self.tree,
            &mut checks,
            &mut join,
            req,
            rng,
            &params,
            &mut self.goal_parents,
            &watch,
            |_, _, tree, goal_parents| cheapest_goal_parent(tree, goal_parents, req.goal),
            |rng, tree, goal_parents| {
                let coin: Real = rng.random();
                if coin < goal_bias {
                    return req.goal;
                }
                match cheapest_goal_parent(tree, goal_parents, req.goal) {
                    Some(v) => {
                        let best = tree.cost(v) + (req.goal - tree.point(v)).norm();
                        measure.set(bounds_area.min(ellipse.ellipse_area(best)));
                        ellipse.sample(rng, &req.bounds, best)
                    }
                    None => sample_uniform(rng, &req.bounds),
                }
            },
        )?;
        let route = route_to(&self.tree, last, req.goal);
        Ok(finish(route, &[&self.tree], self.record_tree, iterations, &checks, &watch))
    }
}

tree_planner!(
    InformedRrtStar,
    "informed-rrt-star",
    "RRT* that samples only the ellipse of shorter routes once it has one",
    "J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, Informed RRT*: optimal sampling-based path planning focused via \
     direct sampling of an admissible ellipsoidal heuristic, IROS 2014"
);

/// The foci of the informed set: start and goal, their distance and the
/// rotation of the line between them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Focus {
    centre: Point,
    c_min: Real,
    cos: Real,
    sin: Real,
}

impl Focus {
    pub(crate) fn new(start: Point, goal: Point) -> Self {
        let d = goal - start;
        let c_min = d.norm();
        let (cos, sin) = if c_min > 0.0 { (d.x / c_min, d.y / c_min) } else { (1.0, 0.0) };
        Self { centre: Point::new((start.x + goal.x) / 2.0, (start.y + goal.y) / 2.0), c_min, cos, sin }
    }

    /// Area of the ellipse of distance sum `best`, cells² (∞ for an
    /// infinite `best`: no route yet).
    pub(crate) fn ellipse_area(&self, best: Real) -> Real {
        if !best.is_finite() {
            return Real::INFINITY;
        }
        let (a, b) = (best / 2.0, (best * best - self.c_min * self.c_min).max(0.0).sqrt() / 2.0);
        std::f64::consts::PI * a * b
    }

    /// A point uniform in the ellipse of distance sum `best` inside `bounds`
    /// (module docs); uniform in `bounds` after [`TRIES`] misses.
    pub(crate) fn sample(&self, rng: &mut dyn rand::Rng, bounds: &Bounds, best: Real) -> Point {
        let a = best / 2.0;
        let b = (best * best - self.c_min * self.c_min).max(0.0).sqrt() / 2.0;
        for _ in 0..TRIES {
            let u: Real = rng.random();
            let v: Real = rng.random();
            let (r, phi) = (u.sqrt(), std::f64::consts::TAU * v);
            let (x, y) = (a * r * phi.cos(), b * r * phi.sin());
            let p =
                Point::new(self.centre.x + self.cos * x - self.sin * y, self.centre.y + self.sin * x + self.cos * y);
            if bounds.contains(p) {
                return p;
            }
        }
        sample_uniform(rng, bounds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BruteForceChecker;
    use crate::planner::{Planner, route_length};
    use crate::test_support::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn informed_samples_lie_in_the_ellipse_and_the_bounds() {
        let (start, goal) = (Point::new(10.0, 10.0), Point::new(40.0, 30.0));
        let focus = Focus::new(start, goal);
        let bounds = Bounds::of_map(50, 40);
        let best = 1.2 * (goal - start).norm();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut spread = (Real::INFINITY, Real::NEG_INFINITY);
        for _ in 0..2000 {
            let p = focus.sample(&mut rng, &bounds, best);
            assert!(bounds.contains(p));
            assert!((p - start).norm() + (p - goal).norm() <= best + 1e-9, "{p:?} outside the ellipse");
            spread = (spread.0.min(p.x), spread.1.max(p.x));
        }
        assert!(spread.1 - spread.0 > 30.0, "the samples cover the ellipse: {spread:?}");
    }

    /// Route validity here; the comparison with RRT* at the same samples is
    /// on A's far pair (`tests/informed.rs`): on this small map both come
    /// within 0.5 % of each other, where the smaller radius of the informed
    /// measure leaves Informed RRT* a little behind.
    #[test]
    fn informed_rrt_star_routes_are_valid_and_reproducible() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let mut informed = InformedRrtStar::default();
        for seed in 0..6 {
            let a = informed.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_valid(&a, &req, &checker);
            let b = InformedRrtStar::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_eq!(a.route, b.route);
            assert!(route_length(&a.route) < 1.05 * (req.goal - req.start).norm() + 2.0);
        }
    }
}
