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
//! The evaluations are gathered first, without data-dependent branches
//! (every neighbour is written to the next lane and counted only if in
//! reach), and run eight at a time ([`SocialForce::interactions_all`]:
//! AVX-512 or AVX2 when the CPU has it, else portable lanes, the same
//! bits), so the processor overlaps their long arithmetic chains (square
//! roots, divisions, two exponentials). The pairs come in ascending `(low, high)`
//! rank of the cell list, so adding their pushes in that order gives each
//! person its pushes in ascending rank, the order in which a search of the
//! 3 × 3 cells around the person visits them: the same sums, bit for bit,
//! as evaluating each person's neighbours one by one.

use super::neighbours::CellList;
use super::social_force::{Encounters, Push, pair_path, select};
use super::{Body, SocialForce};
use crate::math::{Real, Vector};

/// Pairs evaluated side by side.
const LANES: usize = 8;

/// No second body: the [`Target`] of a one-way push.
const ALONE: u32 = u32::MAX;

/// Where an evaluation's result goes (body indices).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Target {
    /// The body the result pushes.
    on: u32,
    /// The body pushed the opposite way (the other of the pair), or [`ALONE`]
    /// (the other way is out of reach, or the push is the robot's).
    also: u32,
}

/// The pending evaluations of [`SocialForce::interaction`], [`LANES`] per
/// batch, with where each result goes: the pairs by ascending `(low, high)`
/// rank, then the robot's pushes. Candidates are written whether or not
/// they are in reach and only counted if they are, so the listing has no
/// data-dependent branch; the lanes past `len` hold rejects and are ignored.
#[derive(Debug, Clone, Default, PartialEq)]
struct Queue {
    batches: Vec<Encounters<LANES>>,
    targets: Vec<[Target; LANES]>,
    /// Evaluations queued.
    len: usize,
}

impl Queue {
    /// Empties the queue (keeping one batch to write into).
    fn clear(&mut self) {
        self.batches.clear();
        self.targets.clear();
        self.len = 0;
        self.grow();
    }

    fn grow(&mut self) {
        self.batches.push(Encounters::zeroed());
        self.targets.push([Target { on: 0, also: ALONE }; LANES]);
    }

    /// Writes the evaluation of a body feeling another (`away` from the
    /// other's centre, `centres2` its squared length, `relative` the other's
    /// velocity minus the body's, `radii` summed) for `target` into the next
    /// free lane, and queues it if `keep`.
    #[inline(always)]
    fn offer(&mut self, away: Vector, centres2: Real, relative: Vector, radii: Real, target: Target, keep: bool) {
        let (b, l) = (self.len / LANES, self.len % LANES);
        let batch = &mut self.batches[b];
        batch.away_x[l] = away.x;
        batch.away_y[l] = away.y;
        batch.centres2[l] = centres2;
        batch.relative_x[l] = relative.x;
        batch.relative_y[l] = relative.y;
        batch.radii[l] = radii;
        self.targets[b][l] = target;
        self.len += usize::from(keep);
        if self.len == self.batches.len() * LANES {
            self.grow();
        }
    }

    /// The batches holding queued evaluations.
    fn batches(&self) -> &[Encounters<LANES>] {
        &self.batches[..self.len.div_ceil(LANES)]
    }

    /// The targets of the queued evaluations, in order.
    fn targets(&self) -> impl Iterator<Item = &Target> {
        self.targets.iter().flatten().take(self.len)
    }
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
    queue: Queue,
    /// The results of the queue's batches, lane by lane.
    pushes: Vec<Push>,
}

/// `if condition { yes } else { no }` for two vectors already computed,
/// without a branch.
#[inline(always)]
fn pick(condition: bool, yes: Vector, no: Vector) -> Vector {
    Vector::new(select(condition, yes.x, no.x), select(condition, yes.y, no.y))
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
        self.queue.clear();
        self.zero_push.clear();
        self.zero_push.resize(n, false);
        let reach_test = model.reach_test();
        for i in 0..n {
            let (sorted, cells, zero_push, queue) = (&self.sorted, &self.cells, &mut self.zero_push, &mut self.queue);
            let low = &sorted[i];
            let low_body = cells.body(i) as u32;
            let mut low_zero = false;
            for j in cells.later(i) {
                let high = &sorted[j];
                let away = low.position - high.position;
                let centres2 = away.norm_squared();
                let down = reach_test.passes(centres2, low.radius, high.radius);
                let up =
                    if low.radius == high.radius { down } else { reach_test.passes(centres2, high.radius, low.radius) };
                low_zero |= !down;
                zero_push[j] |= !up;
                let high_body = cells.body(j) as u32;
                let radii = low.radius + high.radius;
                let target = Target { on: low_body, also: if up { high_body } else { ALONE } };
                queue.offer(away, centres2, high.velocity - low.velocity, radii, target, down);
                if !down & up {
                    // Only `high` feels `low` (unequal radii; rare): over the
                    // same lane, recomputed rather than negated (equal
                    // coordinates give +0 both ways).
                    let target = Target { on: high_body, also: ALONE };
                    queue.offer(
                        high.position - low.position,
                        centres2,
                        low.velocity - high.velocity,
                        radii,
                        target,
                        true,
                    );
                }
            }
            zero_push[i] |= low_zero;
        }
        if let Some(robot) = robot {
            for (r, me) in self.sorted.iter().enumerate() {
                let i = self.cells.body(r);
                if feels_robot(i) {
                    let away = me.position - robot.position;
                    let centres2 = away.norm_squared();
                    let keep = reach_test.passes(centres2, me.radius, robot.radius);
                    let target = Target { on: i as u32, also: ALONE };
                    let relative = robot.velocity - me.velocity;
                    self.queue.offer(away, centres2, relative, me.radius + robot.radius, target, keep);
                    self.zero_push[r] |= !keep;
                }
            }
        }
        self.pushes.clear();
        model.interactions_all(pair_path(), self.queue.batches(), &mut self.pushes);
        for (target, push) in self.queue.targets().zip(&self.pushes) {
            let (on, f) = (target.on as usize, push.force);
            forces[on] += f;
            if target.also != ALONE {
                let also = target.also as usize;
                // A push with a zero component is evaluated the other way
                // (the sign of a zero may differ); a cut push is +0 both ways.
                let nonzero = (f.x != 0.0) & (f.y != 0.0);
                forces[also] += if push.kept & !nonzero {
                    model.person_repulsion(&bodies[also], &bodies[on])
                } else {
                    pick(nonzero, -f, Vector::zeros())
                };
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

    #[test]
    fn a_pair_in_reach_one_way_only_matches_the_one_by_one_search() {
        let model = SocialForce::new(0.05);
        let (reach, test) = (model.person_cutoff + 12.0, model.reach_test());
        let far = Body { position: Point::new(900.0, 900.0), velocity: Vector::zeros(), radius: 5.0 };
        // Radii whose sums with the cutoff round differently in the two
        // orders, at a distance between the two reaches.
        let mut found = 0;
        for i in 1..400 {
            let (a, b) = (i as Real * 0.0137, 6.0 - i as Real * 0.0091);
            let low = Body { position: Point::new(10.0, 10.0), velocity: Vector::new(15.0, 2.0), radius: a };
            let x = (model.person_cutoff + a + b).max(model.person_cutoff + b + a);
            let high = Body { position: Point::new(10.0 + x, 10.0), velocity: Vector::new(-15.0, 0.0), radius: b };
            let centres2 = (low.position - high.position).norm_squared();
            if test.passes(centres2, a, b) == test.passes(centres2, b, a) {
                continue;
            }
            found += 1;
            for bodies in [[low, high], [high, low]] {
                let mut forces = vec![Vector::zeros(); 2];
                PairForces::default().add_pushes(&model, reach, &bodies, Some(far), |i| i % 3 != 0, &mut forces);
                for (i, fast) in forces.iter().enumerate() {
                    let plain = one_by_one(&model, reach, &bodies, &far, i, Vector::zeros());
                    assert_eq!((fast.x.to_bits(), fast.y.to_bits()), (plain.x.to_bits(), plain.y.to_bits()));
                }
                assert!(forces.iter().any(|f| *f != Vector::zeros()), "one of them is pushed");
            }
        }
        assert!(found > 0, "no pair in reach one way only");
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
