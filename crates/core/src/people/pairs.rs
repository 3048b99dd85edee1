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

/// Two neighbouring people (cell-list ranks `low < high`) and their pushes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pair {
    low: u32,
    high: u32,
    /// Push of `high` on `low`, cells/s².
    on_low: Vector,
    /// Push of `low` on `high`, cells/s².
    on_high: Vector,
}

/// Where an evaluation's result goes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// Both pushes of pair `p`: the result is `on_low`, its negation `on_high`.
    Both(u32),
    /// Only `on_low` of pair `p` (the other way is out of reach).
    Low(u32),
    /// Only `on_high` of pair `p`.
    High(u32),
    /// The robot's push on person `i` (body index).
    Robot(u32),
}

/// One pending evaluation of [`SocialForce::interaction`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Job {
    /// From the other's centre to mine, cells.
    away: Vector,
    /// `away`'s squared length, cells².
    centres2: Real,
    /// The other's velocity minus mine, cells/s.
    relative: Vector,
    /// Sum of the radii, cells.
    radii: Real,
    target: Target,
}

/// The pushes between people (and from the robot) of one step; buffers are
/// reused from step to step.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct PairForces {
    cells: CellList,
    /// The bodies in rank order.
    sorted: Vec<Body>,
    /// Rank of each body.
    rank: Vec<u32>,
    /// Every pair in neighbouring cells and in reach at least one way,
    /// sorted by `(low, high)`.
    pairs: Vec<Pair>,
    /// Per rank, where its pairs as `low` start in `pairs` (one more entry
    /// than ranks).
    upper: Vec<u32>,
    /// Per rank, where its pairs as `high` start in `lower` (one more entry
    /// than ranks).
    lower_start: Vec<u32>,
    /// Pair indices grouped by `high`, each group in ascending `low`.
    lower: Vec<u32>,
    /// Scratch of [`PairForces::index_lower`]: the next free slot per rank.
    fill: Vec<u32>,
    /// Per rank, whether a neighbour out of reach pushes it by `+0`. Adding
    /// `+0` only turns a `−0` sum into `+0` and commutes with every other
    /// addition, so such pairs are left out and one `+0` is added instead.
    zero_push: Vec<bool>,
    /// Per body, the robot's push, if the body reacts to a robot.
    robot: Vec<Option<Vector>>,
    jobs: Vec<Job>,
    results: Vec<Option<Vector>>,
}

impl Job {
    /// The evaluation of `me` feeling `other` (in reach) for `target`, with
    /// `away = me − other` and `centres2` its squared length.
    fn new(away: Vector, centres2: Real, me: &Body, other: &Body, target: Target) -> Self {
        Job { away, centres2, relative: other.velocity - me.velocity, radii: me.radius + other.radius, target }
    }
}

impl PairForces {
    /// Evaluates every push among `bodies` (people culled by cells of side
    /// `reach`, see [`super::People::reach`]) and of `robot` on every body
    /// `i` for which `feels_robot(i)`.
    pub(crate) fn evaluate(
        &mut self,
        model: &SocialForce,
        reach: Real,
        bodies: &[Body],
        robot: Option<Body>,
        feels_robot: impl Fn(usize) -> bool,
    ) {
        let n = bodies.len();
        self.cells.rebuild(reach, bodies.iter().map(|b| b.position));
        self.sorted.clear();
        self.rank.clear();
        self.rank.resize(n, 0);
        for i in 0..n {
            self.sorted.push(bodies[self.cells.body(i)]);
            self.rank[self.cells.body(i)] = i as u32;
        }
        self.pairs.clear();
        self.upper.clear();
        self.jobs.clear();
        self.zero_push.clear();
        self.zero_push.resize(n, false);
        for i in 0..n {
            self.upper.push(self.pairs.len() as u32);
            let (sorted, pairs, jobs, zero_push) = (&self.sorted, &mut self.pairs, &mut self.jobs, &mut self.zero_push);
            let low = &sorted[i];
            let mut low_zero = false;
            self.cells.later(i, |j| {
                let high = &sorted[j];
                let away = low.position - high.position;
                let centres2 = away.norm_squared();
                let down = model.in_reach(centres2, low.radius, high.radius);
                let up =
                    if low.radius == high.radius { down } else { model.in_reach(centres2, high.radius, low.radius) };
                low_zero |= !down;
                zero_push[j] |= !up;
                if !(down || up) {
                    return;
                }
                let p = pairs.len() as u32;
                let job = match (down, up) {
                    (true, true) => Job::new(away, centres2, low, high, Target::Both(p)),
                    (true, false) => Job::new(away, centres2, low, high, Target::Low(p)),
                    // Recomputed rather than negated: equal coordinates give +0 both ways.
                    _ => Job::new(high.position - low.position, centres2, high, low, Target::High(p)),
                };
                pairs.push(Pair { low: i as u32, high: j as u32, on_low: Vector::zeros(), on_high: Vector::zeros() });
                jobs.push(job);
            });
            zero_push[i] |= low_zero;
        }
        self.upper.push(self.pairs.len() as u32);
        self.robot.clear();
        self.robot.resize(n, None);
        if let Some(robot) = robot {
            for (i, me) in bodies.iter().enumerate() {
                if feels_robot(i) {
                    self.robot[i] = Some(Vector::zeros());
                    let away = me.position - robot.position;
                    let centres2 = away.norm_squared();
                    if model.in_reach(centres2, me.radius, robot.radius) {
                        self.jobs.push(Job::new(away, centres2, me, &robot, Target::Robot(i as u32)));
                    }
                }
            }
        }
        self.results.clear();
        let path = pair_path();
        for chunk in self.jobs.chunks(LANES) {
            // A short last chunk repeats its last job; the copies are dropped.
            let job = |l: usize| &chunk[l.min(chunk.len() - 1)];
            let batch = Encounters {
                away_x: std::array::from_fn(|l| job(l).away.x),
                away_y: std::array::from_fn(|l| job(l).away.y),
                centres2: std::array::from_fn(|l| job(l).centres2),
                relative_x: std::array::from_fn(|l| job(l).relative.x),
                relative_y: std::array::from_fn(|l| job(l).relative.y),
                radii: std::array::from_fn(|l| job(l).radii),
            };
            self.results.extend_from_slice(&model.interactions8(path, &batch)[..chunk.len()]);
        }
        for (job, &f) in self.jobs.iter().zip(&self.results) {
            match job.target {
                Target::Both(p) => {
                    let pair = &mut self.pairs[p as usize];
                    if let Some(f) = f {
                        pair.on_low = f;
                        pair.on_high = if f.x != 0.0 && f.y != 0.0 {
                            -f
                        } else {
                            model.person_repulsion(&self.sorted[pair.high as usize], &self.sorted[pair.low as usize])
                        };
                    }
                }
                Target::Low(p) => self.pairs[p as usize].on_low = f.unwrap_or_else(Vector::zeros),
                Target::High(p) => self.pairs[p as usize].on_high = f.unwrap_or_else(Vector::zeros),
                Target::Robot(i) => self.robot[i as usize] = Some(f.unwrap_or_else(Vector::zeros)),
            }
        }
        self.index_lower(n);
    }
    /// Groups the pairs by their `high` rank (a counting sort, so each group
    /// keeps the pairs' ascending `low`).
    fn index_lower(&mut self, n: usize) {
        self.lower_start.clear();
        self.lower_start.resize(n + 1, 0);
        for pair in &self.pairs {
            self.lower_start[pair.high as usize + 1] += 1;
        }
        for r in 0..n {
            self.lower_start[r + 1] += self.lower_start[r];
        }
        self.lower.clear();
        self.lower.resize(self.pairs.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.lower_start[..n]);
        for (p, pair) in self.pairs.iter().enumerate() {
            let slot = &mut self.fill[pair.high as usize];
            self.lower[*slot as usize] = p as u32;
            *slot += 1;
        }
    }

    /// `force` plus the pushes on body `i` of the other people, in the order
    /// of the cell list, then of the robot: the sum a one-by-one search
    /// gives.
    pub(crate) fn add_to(&self, i: usize, mut force: Vector) -> Vector {
        let r = self.rank[i] as usize;
        for &p in &self.lower[self.lower_start[r] as usize..self.lower_start[r + 1] as usize] {
            force += self.pairs[p as usize].on_high;
        }
        for pair in &self.pairs[self.upper[r] as usize..self.upper[r + 1] as usize] {
            force += pair.on_low;
        }
        if self.zero_push[r] {
            force += Vector::zeros();
        }
        if let Some(push) = self.robot[i] {
            force += push;
        }
        force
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
            pairs.evaluate(&model, reach, &bodies, Some(robot), |i| !i.is_multiple_of(3));
            // Start from ±0 as well as other values: the sign of a zero sum must match too.
            let start = Vector::new(start[0] as Real * 0.5, -(start[1] as Real) * 0.0);
            for i in 0..bodies.len() {
                let (fast, plain) = (pairs.add_to(i, start), one_by_one(&model, reach, &bodies, &robot, i, start));
                prop_assert_eq!((fast.x.to_bits(), fast.y.to_bits()), (plain.x.to_bits(), plain.y.to_bits()), "person {}", i);
            }
        }
    }
}
