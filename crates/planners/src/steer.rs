//! The steps every RRT variant shares: goal-biased `sample`, `steer` at most
//! λ, start/goal validation (SPEC §12 start handling) and counted collision
//! checks.

use indoorsim_core::{Point, Real};
use rand::RngExt;

use crate::collision::CollisionChecker;
use crate::planner::{Bounds, Budget, PlanError, PlanRequest};

/// A uniform sample in `bounds`.
pub(crate) fn sample_uniform(rng: &mut dyn rand::Rng, bounds: &Bounds) -> Point {
    let u: Real = rng.random();
    let v: Real = rng.random();
    Point::new(bounds.min.x + u * (bounds.max.x - bounds.min.x), bounds.min.y + v * (bounds.max.y - bounds.min.y))
}

/// The goal with probability `goal_bias`, otherwise a uniform sample in
/// `bounds`. Always draws the bias coin first, so the stream is stable.
pub(crate) fn sample(rng: &mut dyn rand::Rng, bounds: &Bounds, goal: Point, goal_bias: Real) -> Point {
    let coin: Real = rng.random();
    if coin < goal_bias { goal } else { sample_uniform(rng, bounds) }
}

/// The point at most `range` from `from` on the way to `to` (`to` itself
/// when it is within range).
pub(crate) fn steer(from: Point, to: Point, range: Real) -> Point {
    let d = to - from;
    let len = d.norm();
    if len <= range { to } else { from + d * (range / len) }
}

/// Ends `route` at the exact goal: appends it unless the route already ends
/// there, so a start equal to the goal gives the one-point route `[start]`
/// and no route repeats a point.
pub(crate) fn push_goal(route: &mut Vec<Point>, goal: Point) {
    if route.last() != Some(&goal) {
        route.push(goal);
    }
}

/// Collision checks of one planning call: counts every checker call and
/// applies the exact footprint to edges out of a start that only the
/// inflated margin covers.
#[derive(Debug)]
pub(crate) struct Checks<'a> {
    checker: &'a dyn CollisionChecker,
    start: Point,
    exact_start: bool,
    /// Checker calls so far.
    pub(crate) count: u64,
}

impl<'a> Checks<'a> {
    /// Validates the request and its endpoints (SPEC §12): bad numbers →
    /// `InvalidParameter`; start blocked for the inflated and the exact
    /// footprint → `StartBlocked`; goal blocked → `GoalBlocked`.
    pub(crate) fn for_request(req: &PlanRequest<'a>) -> Result<Self, PlanError> {
        req.validate()?;
        let mut checks = Self { checker: req.checker, start: req.start, exact_start: false, count: 0 };
        checks.count += 1;
        if !req.checker.is_free(req.start) {
            checks.count += 1;
            if !req.checker.is_free_exact(req.start) {
                return Err(PlanError::StartBlocked);
            }
            checks.exact_start = true;
        }
        checks.count += 1;
        if !req.checker.is_free(req.goal) {
            return Err(PlanError::GoalBlocked);
        }
        Ok(checks)
    }

    /// Whether the start is only free for the exact footprint.
    pub(crate) fn exact_start(&self) -> bool {
        self.exact_start
    }

    /// Whether the point `p` is free (for the inflated footprint).
    pub(crate) fn point(&mut self, p: Point) -> bool {
        self.count += 1;
        self.checker.is_free(p)
    }

    /// Whether the edge `a → b` is free; edges that touch the start use the
    /// exact footprint when [`Checks::exact_start`] holds.
    pub(crate) fn segment(&mut self, a: Point, b: Point) -> bool {
        self.count += 1;
        if self.exact_start && (a == self.start || b == self.start) {
            self.checker.segment_free_exact(a, b)
        } else {
            self.checker.segment_free(a, b)
        }
    }
}

/// Wall-clock stopwatch for [`crate::PlanStats::time_s`] (the one
/// non-deterministic statistic; it never influences the search).
#[derive(Debug)]
pub(crate) struct Stopwatch(std::time::Instant);

impl Stopwatch {
    /// Starts timing.
    #[allow(clippy::disallowed_methods, clippy::disallowed_types)]
    pub(crate) fn start() -> Self {
        Self(std::time::Instant::now())
    }

    /// Seconds since [`Stopwatch::start`].
    pub(crate) fn elapsed_s(&self) -> Real {
        self.0.elapsed().as_secs_f64()
    }

    /// Whether the wall-clock cap of `budget` has passed, read before
    /// iteration `iterations + 1` (every [`CLOCK_EVERY`] iterations, so the
    /// clock costs nothing measurable). Never without a cap (the seed mode).
    pub(crate) fn out_of_time(&self, budget: &Budget, iterations: u64) -> bool {
        match budget.max_time_s {
            Some(limit) if iterations.is_multiple_of(CLOCK_EVERY) => self.elapsed_s() > limit,
            _ => false,
        }
    }

    /// The failure of a call stopped by [`Stopwatch::out_of_time`].
    pub(crate) fn time_limit(budget: &Budget, iterations: u64) -> PlanError {
        PlanError::TimeLimit { max_time_s: budget.max_time_s.unwrap_or(0.0), samples: iterations }
    }
}

/// Iterations between two reads of the clock under a time cap.
const CLOCK_EVERY: u64 = 64;

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn steer_stops_at_range() {
        let p = steer(Point::new(0.0, 0.0), Point::new(30.0, 40.0), 10.0);
        assert!((p - Point::new(6.0, 8.0)).norm() < 1e-12);
        assert_eq!(steer(Point::new(0.0, 0.0), Point::new(3.0, 4.0), 10.0), Point::new(3.0, 4.0));
    }

    #[test]
    fn samples_stay_in_bounds_and_bias_hits_goal() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let b = Bounds::new(Point::new(2.0, 3.0), Point::new(5.0, 4.0));
        let goal = Point::new(4.5, 3.5);
        let mut goals = 0;
        for _ in 0..10_000 {
            let s = sample(&mut rng, &b, goal, 0.1);
            assert!(b.contains(s));
            goals += usize::from(s == goal);
        }
        assert!((800..1200).contains(&goals), "goal drawn {goals} times in 10,000");
    }
}
