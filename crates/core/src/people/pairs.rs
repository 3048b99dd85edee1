//! The pedestrian interactions of one step, each pair of people evaluated
//! once, in one batch.
//!
//! The interaction of Moussaïd et al. ([`SocialForce::person_repulsion`])
//! is antisymmetric: swapping the two people negates `u` and `w` and keeps
//! `|w|`, `d` and `θ`, so the push of `i` on `j` is minus the push of `j` on
//! `i`. It is so in floating point too, since IEEE rounding commutes with
//! negation; only the sign of an exact zero can differ, so a push with a
//! zero component is evaluated both ways. The reach test adds the radii in
//! the order of the two people, so a pair of unequal radii that passes it
//! only one way is evaluated only that way.
//!
//! The evaluations are gathered first and run eight at a time, lane by lane
//! without branches ([`SocialForce::interactions`]), so the processor
//! overlaps their long arithmetic chains (square roots, divisions, two
//! exponentials); eight measured faster than four and sixteen. Each person's pushes are then
//! summed in ascending rank of the cell list, the order in which a search of
//! the 3 × 3 cells around the person visits them: the same sums, bit for bit,
//! as evaluating each person's neighbours one by one.

use super::neighbours::CellList;
use super::social_force::{Encounters, pair_path};
use super::{Body, SocialForce};
use crate::math::{Real, Vector};

/// Pairs evaluated side by side.
const LANES: usize = 8;

/// Where an evaluation's result goes (body indices).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// The push of `high` on `low` (the result) and of `low` on `high` (its
    /// negation), bodies of cell-list ranks `low < high`.
    Both { low: u32, high: u32 },
    /// Only the push on body `on` (the other way is out of reach).
    One { on: u32 },
    /// The robot's push on body `on`.
    Robot { on: u32 },
}

/// The pushes between people (and from the robot) of one step; buffers are
/// reused from step to step.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct PairForces {
    cells: CellList,
    /// The bodies in rank order.
    sorted: Vec<Body>,
    /// Per rank, whether a neighbour (or the robot) out of reach pushes it
    /// by `+0`. Adding `+0` only turns a `−0` sum into `+0` and commutes
    /// with every other addition, so such pushes are left out and one `+0`
    /// is added at the end instead.
    zero_push: Vec<bool>,
    /// The pending evaluations of [`SocialForce::interaction`], [`LANES`]
    /// per batch (the last batch's unused lanes are zeros, a cut push).
    batches: Vec<Encounters<LANES>>,
    /// Where each pending evaluation's result goes, in batch order: the
    /// pairs by ascending `(low, high)` rank, then the robot's pushes.
    targets: Vec<Target>,
    /// The results of `batches`, lane by lane.
    pushes: Vec<Option<Vector>>,
}

/// Queues the evaluation of `me` feeling `other` (in reach) for `target`,
/// with `away = me − other` and `centres2` its squared length, in the next
/// free lane.
#[inline]
fn push_job(
    batches: &mut Vec<Encounters<LANES>>,
    targets: &mut Vec<Target>,
    away: Vector,
    centres2: Real,
    me: &Body,
    other: &Body,
    target: Target,
) {
    let lane = targets.len() % LANES;
    if lane == 0 {
        batches.push(Encounters::zeroed());
    }
    let Some(batch) = batches.last_mut() else { unreachable!("a batch was pushed for lane 0") };
    let relative = other.velocity - me.velocity;
    batch.away_x[lane] = away.x;
    batch.away_y[lane] = away.y;
    batch.centres2[lane] = centres2;
    batch.relative_x[lane] = relative.x;
    batch.relative_y[lane] = relative.y;
    batch.radii[lane] = me.radius + other.radius;
    targets.push(target);
}

impl PairForces {
    /// Adds to `forces[i]` the pushes on body `i` of the other `bodies`
    /// (people culled by cells of side `reach`, see [`super::People::reach`])
    /// and then of `robot` if `feels_robot(i)`: the sums, bit for bit, of a
    /// one-by-one search of the 3 × 3 cells around each body in cell order.
    ///
    /// The pairs are listed in ascending `(low, high)` rank, so streaming
    /// their pushes in that order gives each body first its pushes as
    /// `high` (ascending `low`), then as `low` (ascending `high`): ascending
    /// rank, the order of the search.
    pub(crate) fn add_pushes(
        &mut self,
        model: &SocialForce,
        reach: Real,
        bodies: &[Body],
        robot: Option<Body>,
        feels_robot: impl Fn(usize) -> bool,
        forces: &mut [Vector],
    ) {
        let n = bodies.len();
        self.cells.rebuild(reach, n, |i| bodies[i].position);
        self.sorted.clear();
        self.sorted.extend((0..n).map(|r| bodies[self.cells.body(r)]));
        self.batches.clear();
        self.targets.clear();
        self.zero_push.clear();
        self.zero_push.resize(n, false);
        let reach_test = model.reach_test();
        for i in 0..n {
            let (sorted, cells, zero_push) = (&self.sorted, &self.cells, &mut self.zero_push);
            let (batches, targets) = (&mut self.batches, &mut self.targets);
            let low = &sorted[i];
            let low_body = cells.body(i) as u32;
            let mut low_zero = false;
            cells.later(i, |j| {
                let high = &sorted[j];
                let away = low.position - high.position;
                let centres2 = away.norm_squared();
                let down = reach_test.passes(centres2, low.radius, high.radius);
                let up =
                    if low.radius == high.radius { down } else { reach_test.passes(centres2, high.radius, low.radius) };
                low_zero |= !down;
                zero_push[j] |= !up;
                let high_body = cells.body(j) as u32;
                match (down, up) {
                    (true, true) => {
                        let target = Target::Both { low: low_body, high: high_body };
                        push_job(batches, targets, away, centres2, low, high, target);
                    }
                    (true, false) => {
                        push_job(batches, targets, away, centres2, low, high, Target::One { on: low_body })
                    }
                    // Recomputed rather than negated: equal coordinates give +0 both ways.
                    (false, true) => {
                        let target = Target::One { on: high_body };
                        push_job(batches, targets, high.position - low.position, centres2, high, low, target);
                    }
                    (false, false) => {}
                }
            });
            zero_push[i] |= low_zero;
        }
        if let Some(robot) = robot {
            for r in 0..n {
                let i = self.cells.body(r);
                if feels_robot(i) {
                    let me = &self.sorted[r];
                    let away = me.position - robot.position;
                    let centres2 = away.norm_squared();
                    if reach_test.passes(centres2, me.radius, robot.radius) {
                        let target = Target::Robot { on: i as u32 };
                        push_job(&mut self.batches, &mut self.targets, away, centres2, me, &robot, target);
                    } else {
                        self.zero_push[r] = true;
                    }
                }
            }
        }
        self.pushes.clear();
        model.interactions_all(pair_path(), &self.batches, &mut self.pushes);
        for (&target, &f) in self.targets.iter().zip(&self.pushes) {
            match target {
                Target::Both { low, high } => {
                    let (low, high) = (low as usize, high as usize);
                    let (on_low, on_high) = match f {
                        Some(f) if f.x != 0.0 && f.y != 0.0 => (f, -f),
                        Some(f) => (f, model.person_repulsion(&bodies[high], &bodies[low])),
                        None => (Vector::zeros(), Vector::zeros()),
                    };
                    forces[low] += on_low;
                    forces[high] += on_high;
                }
                Target::One { on } | Target::Robot { on } => forces[on as usize] += f.unwrap_or_else(Vector::zeros),
            }
        }
        for (r, &zero) in self.zero_push.iter().enumerate() {
            if zero {
                forces[self.cells.body(r)] += Vector::zeros();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::math::Point;

    /// The per-person search the batch replaces: each person visits every
    /// other in the 3 × 3 cells around it in cell order (by cell key, then
    /// index) and adds its push, then the robot's.
    fn one_by_one(model: &SocialForce, reach: Real, bodies: &[Body], robot: &Body, i: usize, start: Vector) -> Vector {
        let cell = |p: Point| ((p.x / reach).floor() as u32, (p.y / reach).floor() as u32);
        let mut order: Vec<(u64, usize)> = bodies
            .iter()
            .enumerate()
            .map(|(j, b)| (u64::from(cell(b.position).1) << 32 | u64::from(cell(b.position).0), j))
            .collect();
        order.sort_unstable();
        let (c, r) = cell(bodies[i].position);
        let mut force = start;
        for (_, j) in order {
            let (cj, rj) = cell(bodies[j].position);
            if j != i && c.abs_diff(cj) <= 1 && r.abs_diff(rj) <= 1 {
                force += model.person_repulsion(&bodies[i], &bodies[j]);
            }
        }
        if !i.is_multiple_of(3) {
            force += model.person_repulsion(&bodies[i], robot);
        }
        force
    }

    /// A body on a coarse lattice (coinciding coordinates and velocities
    /// happen often), of one of two radii.
    fn body() -> impl Strategy<Value = Body> {
        (0i32..60, 0i32..60, -6i32..6, -6i32..6, proptest::bool::ANY).prop_map(|(x, y, vx, vy, wide)| Body {
            position: Point::new(x as Real * 4.0, y as Real * 4.0),
            velocity: Vector::new(vx as Real * 3.0, vy as Real * 3.0),
            radius: if wide { 6.0 } else { 5.0 },
        })
    }

    proptest! {
        #[test]
        fn sums_match_the_one_by_one_search_bit_for_bit(
            bodies in proptest::collection::vec(body(), 1..30),
            robot in body(),
            start in proptest::collection::vec(-3i32..3, 2),
        ) {
            let model = SocialForce::new(0.05);
            let reach = model.person_cutoff + 12.0;
            let mut pairs = PairForces::default();
            // Start from ±0 as well as other values: the sign of a zero sum must match too.
            let start = Vector::new(start[0] as Real * 0.5, -(start[1] as Real) * 0.0);
            let mut forces = vec![start; bodies.len()];
            pairs.add_pushes(&model, reach, &bodies, Some(robot), |i| !i.is_multiple_of(3), &mut forces);
            for (i, &fast) in forces.iter().enumerate() {
                let plain = one_by_one(&model, reach, &bodies, &robot, i, start);
                prop_assert_eq!((fast.x.to_bits(), fast.y.to_bits()), (plain.x.to_bits(), plain.y.to_bits()), "person {}", i);
            }
        }
    }
}
