//! RRT-Dynamic: RRT* over timed edges, for maps with moving obstacles. Each
//! vertex carries the robot's arrival time and heading under turn-and-travel
//! motion, and every edge is checked against the movers' predicted positions
//! over the interval the robot would spend on it (SPEC §5, §12; the tree is
//! built as in Karaman & Frazzoli 2011, costs being arrival times).
//!
//! 1. Validate the request and the motion limits; the root is the start at
//!    `t_now` with `start_heading`.
//! 2. An edge `p → q` from a vertex reached at `t` with heading `h` takes
//!    `turn = |wrap(dir(p→q) − h)| / ω` then `travel = |q − p| / v`. With a
//!    timed checker it is free when the robot standing at `p` is clear over
//!    `[t, t + turn]` and moving `p → q` is clear over
//!    `[t + turn, t + turn + travel]`; without one, the static check is used.
//! 3. Grow as RRT* does (`sample`, `nearest`, `steer`, `near`), with cost =
//!    arrival time: `choose_parent` takes the earliest free arrival;
//!    `rewire` moves a near vertex under the new one only if it arrives
//!    earlier and none of its children arrives later (the children's turns
//!    change with its heading; deeper vertices shift with their ancestors),
//!    so no arrival ever becomes later.
//! 4. Goal edges are tried as in RRT*. After the first solution plus
//!    `refine_samples` samples (or at the budget), the route with the earliest
//!    goal arrival is extracted and its timed edges are re-checked with the
//!    current times (rewiring shifts them). A route that fails is dropped
//!    and the search goes on while budget remains (`BudgetExhausted`, or
//!    `TimeLimit` when the budget's time cap passes first, otherwise).

use indoorsim_core::{Point, Real, wrap_angle};

use crate::collision::TimedChecker;
use crate::grow::{finish, route_to, tree_planner};
use crate::params::{Params, RrtDynamicParams};
use crate::planner::{Plan, PlanError, PlanRequest};
use crate::rrt_star::{Costs, Neighbours, Star, plain_sample, refine};
use crate::steer::{Checks, Stopwatch};
use crate::tree::Tree;

/// The RRT-Dynamic planner (`rrt-dynamic`). Buffers are kept between calls.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_planners::{Bounds, PlanRequest, Planner, RrtDynamic, collision::BruteForceChecker};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::from_ascii("........\n...##...\n...##...\n........").unwrap();
/// let checker = BruteForceChecker::new(grid, 0.0);
/// let mut req = PlanRequest::new(&checker, Point::new(0.5, 1.5), Point::new(7.5, 2.5), Bounds::of_map(8, 4));
/// req.range = 3.0;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let plan = RrtDynamic::default().plan(&req, &mut rng).unwrap();
/// assert_eq!(plan.route.last(), Some(&req.goal));
/// ```
#[derive(Debug, Default)]
pub struct RrtDynamic {
    params: RrtDynamicParams,
    record_tree: bool,
    tree: Tree,
    /// Arrival heading of each vertex, radians.
    heading: Vec<Real>,
    neighbours: Neighbours,
    scratch: Scratch,
    goal_parents: Vec<u32>,
}

/// Buffers of `rewire` and of the route re-check, kept across calls.
#[derive(Debug, Default)]
struct Scratch {
    children: Vec<u32>,
    deltas: Vec<Real>,
    subtree: Vec<u32>,
    path: Vec<u32>,
}

/// Per-call context of the timed edge checks.
struct Timing<'r, 'a> {
    req: &'r PlanRequest<'a>,
    timed: Option<&'a dyn TimedChecker>,
}

impl Timing<'_, '_> {
    /// `(turn, travel)` durations of the edge `p → q` entered with heading `h`, seconds.
    fn durations(&self, p: Point, h: Real, q: Point) -> (Real, Real) {
        let d = q - p;
        let turn = wrap_angle(d.y.atan2(d.x) - h).abs() / self.req.motion.angular_speed;
        (turn, d.norm() / self.req.motion.speed)
    }

    /// Whether the edge `p → q`, left at relative time `t` with heading `h`,
    /// is free (step 2 of the module doc).
    fn edge_free(&self, checks: &mut Checks<'_>, p: Point, h: Real, t: Real, q: Point) -> bool {
        let Some(timed) = self.timed else { return checks.segment(p, q) };
        if checks.exact_start() && p == self.req.start {
            // The timed checker sees the inflated margin around the start;
            // the exact static check is all that is available there.
            return checks.segment(p, q);
        }
        let (turn, travel) = self.durations(p, h, q);
        let t0 = self.req.t_now + t;
        if turn > 0.0 {
            checks.count += 1;
            if !timed.segment_free_during(p, p, t0, t0 + turn) {
                return false;
            }
        }
        checks.count += 1;
        timed.segment_free_during(p, q, t0 + turn, t0 + turn + travel)
    }
}

/// Heading of the edge `p → q`, radians.
fn direction(p: Point, q: Point) -> Real {
    (q.y - p.y).atan2(q.x - p.x)
}

/// RRT-Dynamic's costs for RRT*'s steps: arrival times over timed edges
/// (step 3 of the module doc).
struct Arrivals<'s, 'r, 'a> {
    timing: Timing<'r, 'a>,
    heading: &'s mut Vec<Real>,
    scratch: &'s mut Scratch,
}

impl Arrivals<'_, '_, '_> {
    /// Re-checks the timed edges root → … → `last` → goal with the current
    /// times; true when all are free.
    fn route_still_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, last: usize) -> bool {
        if self.timing.timed.is_none() {
            return true; // static edges do not change with time
        }
        let path = &mut self.scratch.path;
        path.clear();
        let mut i = Some(last);
        while let Some(k) = i {
            path.push(k as u32);
            i = tree.parent(k);
        }
        for w in path.windows(2).rev() {
            let (child, parent) = (w[0] as usize, w[1] as usize);
            let (pp, hp, tp) = (tree.point(parent), self.heading[parent], tree.cost(parent));
            if !self.timing.edge_free(checks, pp, hp, tp, tree.point(child)) {
                return false;
            }
        }
        self.edge_free(checks, tree, last, self.timing.req.goal)
    }

    /// Picks the goal vertex with the earliest goal arrival whose route still
    /// checks free; drops the ones that fail (step 4 of the module doc).
    fn extract(&mut self, checks: &mut Checks<'_>, tree: &Tree, goal_parents: &mut Vec<u32>) -> Option<usize> {
        let goal = self.timing.req.goal;
        while !goal_parents.is_empty() {
            let (k, _) = goal_parents
                .iter()
                .map(|&v| self.via(tree, v as usize, goal))
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            let v = goal_parents[k] as usize;
            if self.route_still_free(checks, tree, v) {
                return Some(v);
            }
            goal_parents.swap_remove(k);
        }
        None
    }
}

impl Costs for Arrivals<'_, '_, '_> {
    const NEAREST_CHECKED_FIRST: bool = false;

    /// Arrival time at `q` through vertex `i`.
    fn via(&self, tree: &Tree, i: usize, q: Point) -> Real {
        let (turn, travel) = self.timing.durations(tree.point(i), self.heading[i], q);
        tree.cost(i) + turn + travel
    }

    fn edge_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, i: usize, q: Point) -> bool {
        self.timing.edge_free(checks, tree.point(i), self.heading[i], tree.cost(i), q)
    }

    fn add(&mut self, tree: &mut Tree, p: Point, parent: usize, time: Real) -> usize {
        self.heading.push(direction(tree.point(parent), p));
        tree.add(p, parent, time)
    }

    /// Moves `x` under `v` if that makes `x` arrive earlier and no child of
    /// `x` later; shifts the subtree's arrival times.
    fn rewire_one(&mut self, checks: &mut Checks<'_>, tree: &mut Tree, v: usize, x: usize) {
        let (pv, px) = (tree.point(v), tree.point(x));
        let t_x = self.via(tree, v, px);
        if t_x >= tree.cost(x) {
            return;
        }
        let h_x = direction(pv, px);
        let Scratch { children, deltas, subtree, .. } = &mut *self.scratch;
        tree.children(x, children);
        deltas.clear();
        for &c in children.iter() {
            let c = c as usize;
            let (turn, travel) = self.timing.durations(px, h_x, tree.point(c));
            let delta = t_x + turn + travel - tree.cost(c);
            if delta > 0.0 {
                return;
            }
            deltas.push(delta);
        }
        if !self.timing.edge_free(checks, pv, self.heading[v], tree.cost(v), px) {
            return;
        }
        tree.reparent(x, v, t_x);
        self.heading[x] = h_x;
        for (&c, &delta) in children.iter().zip(deltas.iter()) {
            let c = c as usize;
            tree.descendants(c, subtree);
            subtree.push(c as u32);
            for &d in subtree.iter() {
                let d = d as usize;
                tree.set_cost(d, tree.cost(d) + delta);
            }
        }
    }
}

impl RrtDynamic {
    /// An RRT-Dynamic with `params`, validated.
    pub fn new(params: RrtDynamicParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self::with_params(params))
    }

    /// An RRT-Dynamic with `params`, already validated.
    pub(crate) fn with_params(params: RrtDynamicParams) -> Self {
        Self { params, ..Self::default() }
    }

    /// The current parameters.
    pub fn params(&self) -> &RrtDynamicParams {
        &self.params
    }

    /// Steps 1–4 of the module doc.
    fn search(&mut self, req: &PlanRequest<'_>, rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        let watch = Stopwatch::start();
        let mut checks = Checks::for_request(req)?;
        req.validate_motion()?;
        self.tree.reset(req.start, &req.bounds, req.range);
        self.heading.clear();
        self.heading.push(req.start_heading);
        let arrivals = Arrivals {
            timing: Timing { req, timed: req.timed },
            heading: &mut self.heading,
            scratch: &mut self.scratch,
        };
        let mut join = Star::new(arrivals, &self.params, req, &mut self.neighbours);
        let (last, iterations) = refine(
            &mut self.tree,
            &mut checks,
            &mut join,
            req,
            rng,
            &self.params,
            &mut self.goal_parents,
            &watch,
            |join, checks, tree, goal_parents| join.costs.extract(checks, tree, goal_parents),
            plain_sample(req, &self.params),
        )?;
        let route = route_to(&self.tree, last, req.goal);
        Ok(finish(route, &[&self.tree], self.record_tree, iterations, &checks, &watch))
    }
}

tree_planner!(
    RrtDynamic,
    "rrt-dynamic",
    "RRT* over timed turn-and-travel edges, checked against predicted movers",
    "S. Karaman, E. Frazzoli, IJRR 2011 (RRT*), with time-parameterised edge checks",
    predicts_movers: true
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BruteForceChecker, CollisionChecker, point_segment_distance};
    use crate::planner::Planner;
    use crate::test_support::*;
    use indoorsim_core::OccupancyGrid;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// A disc moving at constant velocity over a static brute-force map.
    #[derive(Debug)]
    struct MovingDisc {
        statics: BruteForceChecker,
        center: Point,
        velocity: indoorsim_core::Vector,
        radius: Real,
    }

    impl MovingDisc {
        fn at(&self, t: Real) -> Point {
            self.center + self.velocity * t
        }

        /// Exact: the relative motion of robot and disc over `[t0, t1]` is a
        /// straight segment in the disc's frame.
        fn clear(&self, a: Point, b: Point, t0: Real, t1: Real) -> bool {
            let c0 = self.at(t0);
            let c1 = self.at(t1);
            // Robot relative to the disc: from a − c0 to b − c1.
            let rel_a = Point::from(a - c0);
            let rel_b = Point::from(b - c1);
            point_segment_distance(Point::origin(), rel_a, rel_b) > self.radius
        }
    }

    impl CollisionChecker for MovingDisc {
        fn is_free(&self, p: Point) -> bool {
            self.statics.is_free(p)
        }
        fn resolution(&self) -> Real {
            1.0
        }
        fn segment_free(&self, a: Point, b: Point) -> bool {
            self.statics.segment_free(a, b)
        }
    }

    impl TimedChecker for MovingDisc {
        fn segment_free_during(&self, a: Point, b: Point, t0: Real, t1: Real) -> bool {
            self.statics.segment_free(a, b) && self.clear(a, b, t0, t1)
        }
    }

    /// A 60×21 corridor (walls on rows 0 and 20) crossed at x = 30 by a disc
    /// of radius 4 moving down at 3 cells/s: it blocks the whole width while
    /// its centre is within 4 of y = 10, i.e. for t in [3.7, 6.3] s, which is
    /// when a robot at 5 cells/s driving straight along y = 10 passes x = 30.
    fn corridor() -> MovingDisc {
        let mut g = OccupancyGrid::new_free(60, 21);
        for x in 0..60 {
            g.cells_mut()[x] = 1;
            g.cells_mut()[20 * 60 + x] = 1;
        }
        MovingDisc {
            statics: BruteForceChecker::new(g, 0.0),
            center: Point::new(30.0, -5.0),
            velocity: indoorsim_core::Vector::new(0.0, 3.0),
            radius: 4.0,
        }
    }

    fn corridor_request(checker: &MovingDisc) -> PlanRequest<'_> {
        let mut req = PlanRequest::new(checker, Point::new(5.0, 10.0), Point::new(55.0, 10.0), Bounds::of_map(60, 21));
        req.timed = Some(checker);
        req.range = 10.0;
        req.goal_tolerance = 10.0;
        req.motion = crate::MotionLimits { speed: 5.0, angular_speed: 1.0 };
        req
    }

    use crate::planner::Bounds;

    /// Every edge of `route`, timed as the robot would drive it, is clear.
    fn assert_timed_valid(route: &[Point], req: &PlanRequest<'_>, disc: &MovingDisc) {
        let (mut t, mut h) = (req.t_now, req.start_heading);
        for w in route.windows(2) {
            let d = w[1] - w[0];
            let dir = d.y.atan2(d.x);
            let turn = wrap_angle(dir - h).abs() / req.motion.angular_speed;
            let travel = d.norm() / req.motion.speed;
            assert!(disc.clear(w[0], w[0], t, t + turn), "hit while turning at {:?}", w[0]);
            assert!(disc.clear(w[0], w[1], t + turn, t + turn + travel), "hit on {:?} -> {:?}", w[0], w[1]);
            assert!(disc.statics.segment_free(w[0], w[1]));
            assert!(d.norm() <= req.range + 1e-9);
            t += turn + travel;
            h = dir;
        }
    }

    #[test]
    fn rrt_dynamic_routes_avoid_the_moving_disc() {
        let disc = corridor();
        let req = corridor_request(&disc);
        let mut planner = RrtDynamic::default();
        let mut static_hits = 0;
        for seed in 0..10 {
            let plan = planner.plan(&req, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            assert_eq!(plan.route.first(), Some(&req.start));
            assert_eq!(plan.route.last(), Some(&req.goal));
            assert_timed_valid(&plan.route, &req, &disc);
            // Without predictions, the straight corridor route meets the disc.
            let mut blind = req;
            blind.timed = None;
            let plan = planner.plan(&blind, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap();
            let (mut t, mut h) = (req.t_now, req.start_heading);
            for w in plan.route.windows(2) {
                let d = w[1] - w[0];
                let (turn, travel) = (wrap_angle(d.y.atan2(d.x) - h).abs(), d.norm() / 5.0);
                if !disc.clear(w[0], w[0], t, t + turn) || !disc.clear(w[0], w[1], t + turn, t + turn + travel) {
                    static_hits += 1;
                    break;
                }
                t += turn + travel;
                h = d.y.atan2(d.x);
            }
        }
        assert!(static_hits >= 5, "the test disc should block most blind routes, blocked {static_hits}");
    }

    #[test]
    fn rrt_dynamic_arrivals_are_consistent_after_rewiring() {
        let disc = corridor();
        let req = corridor_request(&disc);
        let mut planner = RrtDynamic::default();
        planner.plan(&req, &mut ChaCha8Rng::seed_from_u64(4)).unwrap();
        let mut scratch = Scratch::default();
        let arrivals = Arrivals {
            timing: Timing { req: &req, timed: req.timed },
            heading: &mut planner.heading,
            scratch: &mut scratch,
        };
        let t = &planner.tree;
        for i in 1..t.len() {
            let p = t.parent(i).unwrap();
            let expected = arrivals.via(t, p, t.point(i));
            assert!((t.cost(i) - expected).abs() < 1e-9, "arrival of {i} is not parent's + edge time");
            assert!((arrivals.heading[i] - direction(t.point(p), t.point(i))).abs() < 1e-12);
        }
    }

    #[test]
    fn rrt_dynamic_without_timed_checker_plans_statically() {
        let checker = BruteForceChecker::new(two_rooms(), 0.5);
        let req = request(&checker);
        let plan = RrtDynamic::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(2)).unwrap();
        assert_valid(&plan, &req, &checker);
    }

    #[test]
    fn rrt_dynamic_rejects_bad_motion_limits() {
        let checker = BruteForceChecker::new(two_rooms(), 0.0);
        let mut req = request(&checker);
        req.motion.speed = 0.0;
        let err = RrtDynamic::default().plan(&req, &mut ChaCha8Rng::seed_from_u64(2)).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { ref name, .. } if name == "speed"));
    }
}
