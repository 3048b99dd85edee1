//! One mission's people: their state, one social-force step, and the exact
//! robot–person contact along a motion command.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::flow::{FlowClock, MAX_CROWD, SPAWN_TRIES};
use super::pairs::PairForces;
use super::social::Relative;
use super::{Body, People, PersonSpec, STEP_S, SocialTally, WalkMode};
use crate::collision_judge::arc::first_body_contact;
use crate::collision_judge::disc_entry;
use crate::kinematics::MotionSegment;
use crate::math::{Point, Real, Vector};
use crate::obstacles::{MoverShape, MoverState};

/// One walking person.
#[derive(Debug, Clone, PartialEq)]
struct Walker {
    id: usize,
    radius: Real,
    desired_speed: Real,
    ignores_robot: bool,
    waypoints: Vec<Point>,
    mode: WalkMode,
    /// Index of the waypoint walked to.
    target: usize,
    /// Ping-pong direction: toward higher waypoint indices.
    forward: bool,
    /// Centre at the crowd's time, cells.
    position: Point,
    /// Velocity over the current step, cells/s.
    velocity: Vector,
}

impl Walker {
    /// Person `id` of `spec` at its first waypoint, walking toward the next
    /// at `desired_speed`.
    fn new(id: usize, spec: &PersonSpec, desired_speed: Real) -> Self {
        let mut walker = Walker {
            id,
            radius: spec.radius,
            desired_speed,
            ignores_robot: spec.ignores_robot,
            waypoints: spec.waypoints.clone(),
            mode: spec.mode,
            target: usize::from(spec.waypoints.len() > 1),
            forward: true,
            position: spec.waypoints[0],
            velocity: Vector::zeros(),
        };
        walker.velocity = walker.heading() * walker.desired_speed;
        walker
    }

    /// This walker as a body others avoid.
    fn body(&self) -> Body {
        Body { position: self.position, velocity: self.velocity, radius: self.radius }
    }

    /// Unit direction toward the target (zero once there).
    fn heading(&self) -> Vector {
        let to = self.waypoints[self.target] - self.position;
        let d = to.norm();
        if d > self.arrival_distance() { to / d } else { Vector::zeros() }
    }

    /// How close to a waypoint counts as there: the radius, or one step's walk if longer.
    fn arrival_distance(&self) -> Real {
        self.radius.max(self.desired_speed * STEP_S)
    }

    /// Moves to the next waypoint once the target is reached; `false` when
    /// the person vanishes.
    fn advance_target(&mut self) -> bool {
        let n = self.waypoints.len();
        if (self.waypoints[self.target] - self.position).norm() > self.arrival_distance() || n == 1 {
            return !(n == 1 && self.mode == WalkMode::Vanish && self.heading() == Vector::zeros());
        }
        match self.mode {
            WalkMode::Loop => self.target = (self.target + 1) % n,
            WalkMode::Vanish => {
                if self.target + 1 == n {
                    return false;
                }
                self.target += 1;
            }
            WalkMode::PingPong => {
                if (self.forward && self.target + 1 == n) || (!self.forward && self.target == 0) {
                    self.forward = !self.forward;
                }
                self.target = if self.forward { self.target + 1 } else { self.target - 1 };
            }
        }
        true
    }
}

/// The people of one mission, stepped every [`STEP_S`] seconds.
///
/// The crowd is at step `k` (time `k · STEP_S`); over `[k, k + 1]` steps
/// each person moves from its position at constant velocity, so its state
/// at any time inside the step is exact ([`Crowd::movers_at`]).
///
/// ```
/// use indoorsim_core::people::{Crowd, DesiredSpeed, People, PersonSpec, WalkMode};
/// use indoorsim_core::{OccupancyGrid, Point};
/// use rand::SeedableRng;
/// let grid = OccupancyGrid::new_free(200, 40);
/// let walk = PersonSpec { radius: 3.0, waypoints: vec![Point::new(10.0, 20.0), Point::new(190.0, 20.0)],
///     mode: WalkMode::Vanish, speed: DesiredSpeed::Fixed(15.0), ignores_robot: true };
/// let people = People::new(&grid, vec![walk], Some(0.1), 0).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let mut crowd = Crowd::new(&people, None, &mut rng);
/// for _ in 0..20 {
///     crowd.step(None);
/// }
/// // One second at 15 cells/s along an empty map.
/// let mut movers = Vec::new();
/// crowd.movers_at(crowd.time_s(), &mut movers);
/// assert!((movers[0].center.x - 25.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Crowd<'p> {
    people: &'p People,
    /// Steps since time 0 (negative while flows warm up).
    steps: i64,
    walkers: Vec<Walker>,
    accelerations: Vec<Vector>,
    social: SocialTally,
    relative: Vec<Relative>,
    /// The people as bodies, refilled every step.
    bodies: Vec<Body>,
    /// The pushes among the people and from the robot, every step.
    pairs: PairForces,
    /// Per flow, when it spawns next.
    clocks: Vec<FlowClock>,
    /// The flows' stream (seeded from the people's stream; `None` without flows).
    flow_rng: Option<ChaCha8Rng>,
    /// Mover id of the next spawned person.
    next_id: usize,
}

impl<'p> Crowd<'p> {
    /// The people of `people` at time 0, on their first waypoints and
    /// walking toward the next at their desired speed (drawn from `rng`
    /// where random); their first step already reacts to `robot`.
    ///
    /// With flows, a stream seeded from `rng` (after the persons' speeds)
    /// draws every spawn, and a flow with a `phase_s` head start has been
    /// running since `−phase_s` (the crowd steps from there with the robot
    /// standing at `robot`); the persons join at time 0.
    pub fn new(people: &'p People, robot: Option<Body>, rng: &mut dyn rand::Rng) -> Self {
        let first_id = people.first_id();
        let walkers: Vec<Walker> = people
            .persons()
            .iter()
            .enumerate()
            .map(|(i, spec)| Walker::new(first_id + i, spec, people.draw_speed(spec.speed, rng)))
            .collect();
        let mut flow_rng = (!people.flows().is_empty()).then(|| ChaCha8Rng::seed_from_u64(rng.next_u64()));
        let clocks = match &mut flow_rng {
            Some(flow_rng) => people.flows().iter().map(|f| FlowClock::new(f, flow_rng)).collect(),
            None => Vec::new(),
        };
        let warmup_s = people.flows().iter().map(|f| f.phase_s).fold(0.0, Real::max);
        let mut crowd = Self {
            people,
            steps: -((warmup_s / STEP_S).ceil() as i64),
            walkers: Vec::new(),
            accelerations: Vec::new(),
            social: SocialTally::new(),
            relative: Vec::new(),
            bodies: Vec::new(),
            pairs: PairForces::default(),
            clocks,
            flow_rng,
            next_id: first_id + walkers.len(),
        };
        crowd.spawn_due(robot);
        while crowd.steps < 0 {
            crowd.update_velocities(robot);
            crowd.advance(robot);
        }
        crowd.walkers.splice(0..0, walkers);
        crowd.update_velocities(robot);
        crowd
    }

    /// The crowd's time: the start of the current step, seconds.
    pub fn time_s(&self) -> Real {
        self.steps as Real * STEP_S
    }

    /// Spawns the people of every flow whose spawn is due at the crowd's
    /// time (each on a free spot, see [`super::flow`]), with the robot at `robot`.
    fn spawn_due(&mut self, robot: Option<Body>) {
        let Some(rng) = &mut self.flow_rng else { return };
        let (people, now) = (self.people, self.steps as Real * STEP_S);
        for (flow, clock) in people.flows().iter().zip(&mut self.clocks) {
            while clock.next_s <= now && self.walkers.len() < MAX_CROWD {
                let free = |p: Point, walkers: &[Walker]| {
                    people.walls().disc_clear(p, flow.radius)
                        && robot.is_none_or(|b| (b.position - p).norm() > b.radius + flow.radius)
                        && walkers.iter().all(|w| (w.position - p).norm() > w.radius + flow.radius)
                };
                let Some(at) = (0..SPAWN_TRIES).map(|_| flow.spawn.sample(rng)).find(|&p| free(p, &self.walkers))
                else {
                    break;
                };
                let spec = PersonSpec {
                    radius: flow.radius,
                    waypoints: vec![at, flow.destination.sample(rng)],
                    mode: WalkMode::Vanish,
                    speed: flow.speed,
                    ignores_robot: flow.ignores_robot,
                };
                self.walkers.push(Walker::new(self.next_id, &spec, people.draw_speed(flow.speed, rng)));
                self.next_id += 1;
                clock.spawned(flow, rng);
            }
        }
    }

    /// The social metrics accumulated by [`Crowd::advance_along`] so far.
    pub fn social(&self) -> &SocialTally {
        &self.social
    }

    /// How many people are in the world.
    pub fn len(&self) -> usize {
        self.walkers.len()
    }

    /// Whether everyone has vanished.
    pub fn is_empty(&self) -> bool {
        self.walkers.is_empty()
    }

    /// Appends every person's state at time `t` (inside the current step)
    /// to `out` as a disc mover.
    pub fn movers_at(&self, t: Real, out: &mut Vec<MoverState>) {
        let dt = t - self.time_s();
        out.extend(self.walkers.iter().map(|w| MoverState {
            id: w.id,
            shape: MoverShape::Disc { radius: w.radius },
            center: w.position + w.velocity * dt,
            velocity: w.velocity,
        }));
    }

    /// Sets the velocities of the current step from the forces at its start
    /// (semi-implicit Euler: `v ← v + a·Δt`, capped).
    fn update_velocities(&mut self, robot: Option<Body>) {
        let model = self.people.model();
        let walls = self.people.walls();
        self.bodies.clear();
        self.bodies.extend(self.walkers.iter().map(Walker::body));
        self.accelerations.clear();
        self.accelerations
            .extend(self.walkers.iter().map(|w| model.driving(w.heading() * w.desired_speed, w.velocity)));
        let walkers = &self.walkers;
        let feels_robot = |i: usize| !walkers[i].ignores_robot;
        self.pairs.add_pushes(model, self.people.reach(), &self.bodies, robot, feels_robot, &mut self.accelerations);
        for (force, walker) in self.accelerations.iter_mut().zip(&self.walkers) {
            if let Some(nearest) = walls.nearest(walker.position) {
                *force += model.wall_repulsion(walker.position, walker.radius, nearest);
            }
        }
        for (walker, force) in self.walkers.iter_mut().zip(&self.accelerations) {
            walker.velocity = model.cap_speed(walker.velocity + force * STEP_S, walker.desired_speed);
        }
    }

    /// One step: everyone moves at the current step's velocity, people at
    /// the end of a `vanish` walk leave, targets advance, and the next
    /// step's velocities follow from the forces (the robot at `robot`).
    pub fn step(&mut self, robot: Option<Body>) {
        self.advance(robot);
        self.update_velocities(robot);
    }

    /// The first half of a step: moves everyone, removes who vanished and
    /// spawns who is due (the robot at `robot`).
    fn advance(&mut self, robot: Option<Body>) {
        for walker in &mut self.walkers {
            walker.position += walker.velocity * STEP_S;
        }
        self.walkers.retain_mut(Walker::advance_target);
        self.steps += 1;
        self.spawn_due(robot);
    }

    /// Advances the crowd along the robot's `segment` (turn in place or
    /// straight travel, `radius` cells) and returns the first robot–person
    /// contact `(time, mover id)`, exact: within each step both discs move
    /// linearly, so contact is the smaller root of a quadratic. The crowd
    /// is left at the step holding the segment's end (or the contact).
    ///
    /// Steps that end before the segment starts are taken with the robot
    /// standing at the segment's start.
    ///
    /// An arc (turn-while-travel) is judged by conservative advancement
    /// ([`crate::collision_judge::arc`]); its social metrics take the robot
    /// along each step's chord (off the arc by its sagitta, about `v²Δt²ω/8`
    /// cells: 4·10⁻⁴ cells at 20 cells/s and π/2 rad/s).
    pub fn advance_along(&mut self, segment: &MotionSegment, radius: Real) -> Option<(Real, usize)> {
        let (start, velocity) = match *segment {
            MotionSegment::Turn { position, .. } => (position, Vector::zeros()),
            MotionSegment::Straight { start, end, duration_s, .. } => {
                (start, if duration_s > 0.0 { (end - start) / duration_s } else { Vector::zeros() })
            }
            _ => return self.advance_along_arc(segment, radius),
        };
        let (t0, t1) = (segment.start_s(), segment.end_s());
        let robot_at = |t: Real| start + velocity * (t - t0).max(0.0);
        while self.time_s() + STEP_S <= t0 {
            self.step(Some(Body { position: start, velocity: Vector::zeros(), radius }));
        }
        let mut from = t0;
        loop {
            let to = (self.time_s() + STEP_S).min(t1);
            let contact = self.first_contact(robot_at(from), velocity, radius, from, to);
            self.measure(robot_at(from), velocity, radius, from, contact.map_or(to, |(t, _)| t));
            if contact.is_some() {
                return contact;
            }
            let next = self.time_s() + STEP_S;
            if next > t1 {
                return None;
            }
            from = next;
            self.step(Some(Body { position: robot_at(next), velocity, radius }));
        }
    }

    /// [`Crowd::advance_along`] for a curved segment.
    fn advance_along_arc(&mut self, segment: &MotionSegment, radius: Real) -> Option<(Real, usize)> {
        let (t0, t1) = (segment.start_s(), segment.end_s());
        let start = segment.start_pose().position();
        while self.time_s() + STEP_S <= t0 {
            self.step(Some(Body { position: start, velocity: Vector::zeros(), radius }));
        }
        let mut from = t0;
        loop {
            let to = (self.time_s() + STEP_S).min(t1);
            let bodies = self.walkers.iter().map(|w| (w.id, w.position, w.velocity, w.radius));
            let contact = first_body_contact(segment, radius, bodies, self.time_s(), from, to);
            let until = contact.map_or(to, |(t, _)| t);
            let at = segment.pose_at(from).position();
            let chord_velocity =
                if until > from { (segment.pose_at(until).position() - at) / (until - from) } else { Vector::zeros() };
            self.measure(at, chord_velocity, radius, from, until);
            if contact.is_some() {
                return contact;
            }
            let next = self.time_s() + STEP_S;
            if next > t1 {
                return None;
            }
            from = next;
            let robot =
                Body { position: segment.pose_at(next).position(), velocity: segment.velocity_at(next), radius };
            self.step(Some(robot));
        }
    }

    /// Adds the piece `[from, to]` (inside the current step) of a robot disc
    /// at `robot` at `from` moving at `velocity` to the social metrics.
    fn measure(&mut self, robot: Point, velocity: Vector, radius: Real, from: Real, to: Real) {
        let since = from - self.time_s();
        self.relative.clear();
        self.relative.extend(self.walkers.iter().map(|w| Relative {
            position: robot - (w.position + w.velocity * since),
            velocity: velocity - w.velocity,
            radii: radius + w.radius,
        }));
        let (personal, intimate) = (self.people.personal_space(), self.people.intimate_space());
        self.social.add(&self.relative, to - from, personal, intimate);
    }

    /// The first contact on `[from, to]` (inside the current step) of a
    /// robot disc at `robot` at `from` moving at `velocity`.
    fn first_contact(
        &self,
        robot: Point,
        velocity: Vector,
        radius: Real,
        from: Real,
        to: Real,
    ) -> Option<(Real, usize)> {
        let since = from - self.time_s();
        let mut best: Option<(Real, usize)> = None;
        for w in &self.walkers {
            let relative = robot - (w.position + w.velocity * since);
            if let Some(dt) = disc_entry(relative, velocity - w.velocity, to - from, radius + w.radius)
                && best.is_none_or(|(t, _)| from + dt < t)
            {
                best = Some((from + dt, w.id));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::grid::OccupancyGrid;
    use crate::people::{DesiredSpeed, PersonSpec};

    const M: Real = 0.05;

    fn person(from: Point, to: Point, speed_mps: Real) -> PersonSpec {
        PersonSpec {
            radius: 0.25 / M,
            waypoints: vec![from, to],
            mode: WalkMode::Vanish,
            speed: DesiredSpeed::Fixed(speed_mps / M),
            ignores_robot: false,
        }
    }

    fn states(crowd: &Crowd<'_>) -> Vec<MoverState> {
        let mut out = Vec::new();
        crowd.movers_at(crowd.time_s(), &mut out);
        out
    }

    #[test]
    fn a_single_person_reaches_desired_speed_within_the_relaxation_time() {
        // Open floor, no walls within the cutoff: only the driving term acts,
        // dv/dt = (v⁰ − v)/τ from rest, so v(t) = v⁰(1 − (1 − Δt/τ)^(t/Δt)) for
        // semi-implicit Euler (→ v⁰(1 − e^(−t/τ)) as Δt → 0).
        let grid = OccupancyGrid::new_free(400, 100);
        let people =
            People::new(&grid, vec![person(Point::new(20.0, 50.0), Point::new(390.0, 50.0), 1.3)], Some(M), 0).unwrap();
        let mut crowd = Crowd::new(&people, None, &mut ChaCha8Rng::seed_from_u64(0));
        crowd.walkers[0].velocity = Vector::zeros();
        crowd.update_velocities(None);
        let v0 = 1.3 / M;
        let tau = people.model().relaxation_s;
        let steps = (tau / STEP_S).round() as i32;
        for k in 1..=steps {
            let v = crowd.walkers[0].velocity.x;
            let discrete = v0 * (1.0 - (1.0 - STEP_S / tau).powi(k));
            assert!((v - discrete).abs() < 1e-9 * v0, "step {k}: {v} vs {discrete}");
            crowd.step(None);
        }
        // After one relaxation time: within e^(−1) (continuous) of the desired speed, and closer (discrete).
        let v = crowd.walkers[0].velocity.x;
        assert!(v0 - v <= v0 * (-1.0_f64).exp(), "{v} vs {v0}");
        for _ in 0..80 {
            crowd.step(None);
        }
        assert!((crowd.walkers[0].velocity.x - v0).abs() < 1e-3 * v0);
        assert!(crowd.walkers[0].velocity.y.abs() < 1e-12);
        let arrived = (0..2000).find(|_| {
            crowd.step(None);
            crowd.is_empty()
        });
        assert!(arrived.is_some(), "never reached the waypoint");
    }

    #[test]
    fn two_people_head_on_in_a_2_m_corridor_pass_each_other() {
        // A 2 m wide, 14 m long corridor (walls above and below), one person
        // from each end, lateral offsets and speeds drawn per encounter.
        let (len, width) = ((14.0 / M) as usize, (2.0 / M) as usize);
        let mut grid = OccupancyGrid::new_free(len, width + 2);
        for c in 0..len {
            grid.cells_mut()[c] = 1;
            grid.cells_mut()[(width + 1) * len + c] = 1;
        }
        let centre = 1.0 + width as Real / 2.0;
        let mut rng = ChaCha8Rng::seed_from_u64(2026);
        let (mut clean, mut reached) = (0, 0);
        for _ in 0..100 {
            let (ya, yb) = (centre + rng.random_range(-0.3..0.3) / M, centre + rng.random_range(-0.3..0.3) / M);
            let (va, vb) = (rng.random_range(1.0..1.6), rng.random_range(1.0..1.6));
            let a = person(Point::new(20.0, ya), Point::new(len as Real - 20.0, ya), va);
            let b = person(Point::new(len as Real - 20.0, yb), Point::new(20.0, yb), vb);
            let people = People::new(&grid, vec![a, b], Some(M), 0).unwrap();
            let mut crowd = Crowd::new(&people, None, &mut rng);
            let mut min_gap = Real::INFINITY;
            for _ in 0..(60.0 / STEP_S) as usize {
                let s = states(&crowd);
                if s.len() == 2 {
                    min_gap = min_gap.min((s[0].center - s[1].center).norm() - 2.0 * 0.25 / M);
                }
                if crowd.is_empty() {
                    break;
                }
                crowd.step(None);
            }
            reached += usize::from(crowd.is_empty());
            clean += usize::from(crowd.is_empty() && min_gap > 0.0);
        }
        assert_eq!(reached, 100, "someone never arrived");
        assert!(clean >= 95, "only {clean} of 100 encounters without contact");
    }

    #[test]
    fn flows_spawn_on_free_spots_replay_and_vanish_at_their_destination() {
        use crate::people::{Area, FlowSpec};
        // A 20 m × 10 m floor with a wall across the spawn rectangle and the robot standing in it.
        let mut grid = OccupancyGrid::new_free(400, 200);
        for r in 0..200 {
            for c in 38..42 {
                grid.cells_mut()[r * 400 + c] = 1;
            }
        }
        let area = |x0, y0, x1, y1| Area { min: Point::new(x0, y0), max: Point::new(x1, y1) };
        let flow = FlowSpec {
            rate_per_min: 120.0,
            spawn: area(20.0, 20.0, 60.0, 180.0),
            destination: area(360.0, 20.0, 380.0, 180.0),
            radius: 5.0,
            speed: DesiredSpeed::Random,
            ignores_robot: false,
            phase_s: 0.0,
        };
        let people = People::new(&grid, Vec::new(), Some(M), 0).unwrap().with_flows(&grid, vec![flow]).unwrap();
        let robot = Body { position: Point::new(30.0, 100.0), velocity: Vector::zeros(), radius: 10.0 };
        let run = |seed: u64| {
            let mut crowd = Crowd::new(&people, Some(robot), &mut ChaCha8Rng::seed_from_u64(seed));
            let mut spawned = std::collections::BTreeSet::new();
            for _ in 0..(120.0 / STEP_S) as usize {
                crowd.step(Some(robot));
                for (i, w) in crowd.walkers.iter().enumerate() {
                    if !spawned.insert(w.id) {
                        continue;
                    }
                    // New this step, still on its spawn point: clear of walls, robot and everyone.
                    assert_eq!(w.position, w.waypoints[0]);
                    let (x, y) = (w.position.x, w.position.y);
                    assert!((20.0..60.0).contains(&x) && (20.0..180.0).contains(&y));
                    assert!(x + 5.0 < 38.0 || x - 5.0 > 42.0, "on the wall at {x}");
                    assert!((w.position - robot.position).norm() > 15.0, "on the robot");
                    for (j, other) in crowd.walkers.iter().enumerate() {
                        assert!(i == j || (other.position - w.position).norm() > 10.0, "on another person");
                    }
                }
            }
            (spawned.len(), crowd.len(), states(&crowd))
        };
        let (spawned, alive, last) = run(9);
        // 120 per minute for two minutes: Poisson, mean 240.
        assert!((190..=290).contains(&spawned), "{spawned} spawned");
        assert!(spawned - alive > 120, "only {} of {spawned} arrived and vanished", spawned - alive);
        assert_eq!(run(9).2, last, "the same seed spawns the same people");
        assert_ne!(run(10).2, last);
    }

    #[test]
    fn a_person_is_pushed_away_from_a_wall_as_computed_by_hand() {
        // A wall of cells in column 0; a standing person (single waypoint,
        // at its waypoint: no drive) 0.3 m from the wall face x = 1.
        let grid = OccupancyGrid::from_ascii(&"#.........................\n".repeat(21)).unwrap();
        let x = 1.0 + 0.3 / M;
        let mut spec = person(Point::new(x, 10.5), Point::new(x, 10.5), 1.3);
        spec.waypoints.truncate(1);
        spec.mode = WalkMode::Loop;
        let people = People::new(&grid, vec![spec], Some(M), 0).unwrap();
        let crowd = Crowd::new(&people, None, &mut ChaCha8Rng::seed_from_u64(0));
        // A_w·e^((r − d)/B_w) = 25·e^((0.25 − 0.3)/0.08) m/s² along +x; over one step from rest.
        let by_hand = 25.0 * (-0.05_f64 / 0.08).exp();
        let v = crowd.walkers[0].velocity * M;
        assert!((v.x - by_hand * STEP_S).abs() < 1e-9, "{} vs {}", v.x, by_hand * STEP_S);
        assert!(v.y.abs() < 1e-12);
    }

    #[test]
    fn people_avoid_a_robot_unless_they_ignore_it() {
        let grid = OccupancyGrid::new_free(300, 100);
        let mut spec = person(Point::new(20.0, 50.0), Point::new(280.0, 50.0), 1.3);
        let robot = Body { position: Point::new(60.0, 51.0), velocity: Vector::zeros(), radius: 5.0 };
        let mut lateral = Vec::new();
        for ignores in [false, true] {
            spec.ignores_robot = ignores;
            let people = People::new(&grid, vec![spec.clone()], Some(M), 0).unwrap();
            let mut crowd = Crowd::new(&people, Some(robot), &mut ChaCha8Rng::seed_from_u64(0));
            for _ in 0..10 {
                crowd.step(Some(robot));
            }
            lateral.push(crowd.walkers[0].position.y);
        }
        assert!(lateral[0] < 50.0 - 0.5, "did not step aside: {}", lateral[0]);
        assert_eq!(lateral[1], 50.0);
    }

    /// Brute-force reference: re-runs `crowd` along `segment` stepping it
    /// the same way, and measures the smallest gap (centre distance minus
    /// both radii) between the robot and any person at each time of `times`.
    fn reference_gaps(mut crowd: Crowd<'_>, segment: &MotionSegment, radius: Real, times: &[Real]) -> Vec<Real> {
        let t0 = segment.start_s();
        let velocity = match *segment {
            MotionSegment::Straight { start, end, duration_s, .. } if duration_s > 0.0 => (end - start) / duration_s,
            _ => Vector::zeros(),
        };
        let mut out = Vec::new();
        times
            .iter()
            .map(|&t| {
                while crowd.time_s() + STEP_S <= t.max(t0) {
                    let at = crowd.time_s() + STEP_S;
                    let v = if at <= t0 { Vector::zeros() } else { velocity };
                    crowd.step(Some(Body { position: segment.pose_at(at).position(), velocity: v, radius }));
                }
                out.clear();
                crowd.movers_at(t, &mut out);
                let robot = segment.pose_at(t).position();
                out.iter()
                    .map(|m| (m.center - robot).norm() - radius - m.shape.half_extents().0)
                    .fold(Real::INFINITY, Real::min)
            })
            .collect()
    }

    #[test]
    fn advance_along_agrees_with_a_time_sampled_reference_on_10000_random_cases() {
        let grid = OccupancyGrid::new_free(120, 120);
        let mut rng = ChaCha8Rng::seed_from_u64(15);
        let samples = 2000;
        let (mut contacts, mut clear) = (0, 0);
        for case in 0..10_000 {
            let mut specs = Vec::new();
            for _ in 0..rng.random_range(1..4) {
                let from = Point::new(rng.random_range(20.0..100.0), rng.random_range(20.0..100.0));
                let to = Point::new(rng.random_range(20.0..100.0), rng.random_range(20.0..100.0));
                specs.push(person(from, to, rng.random_range(0.5..2.0)));
            }
            let people = People::new(&grid, specs, Some(M), 0).unwrap();
            let crowd = Crowd::new(&people, None, &mut rng);
            let t0 = rng.random_range(0.0..0.2);
            let start = Point::new(rng.random_range(20.0..100.0), rng.random_range(20.0..100.0));
            let segment = if rng.random_bool(0.3) {
                let duration_s = rng.random_range(0.0..1.5);
                MotionSegment::Turn { position: start, start_heading: 0.0, angle: 1.0, start_s: t0, duration_s }
            } else {
                let end = Point::new(rng.random_range(20.0..100.0), rng.random_range(20.0..100.0));
                let duration_s = (end - start).norm() / rng.random_range(5.0..60.0);
                MotionSegment::Straight { start, end, heading: 0.0, start_s: t0, duration_s }
            };
            let radius = rng.random_range(0.0..8.0);
            let found = crowd.clone().advance_along(&segment, radius).map(|(t, _)| t);
            let span = segment.duration_s();
            let times: Vec<Real> = (0..=samples).map(|i| t0 + span * i as Real / samples as Real).collect();
            let gaps = reference_gaps(crowd.clone(), &segment, radius, &times);
            let sampled = (0..=samples).find(|&i| gaps[i] <= 0.0).map(|i| times[i]);
            match found {
                Some(t) => {
                    // The reported time is a contact, and no sample before it touches.
                    let at = reference_gaps(crowd, &segment, radius, &[t])[0];
                    assert!(at <= 1e-6, "case {case}: gap {at} at the reported contact {t}");
                    assert!(
                        sampled.is_none_or(|b| b >= t - 1e-9),
                        "case {case}: sampled contact {sampled:?} before {t}"
                    );
                    contacts += 1;
                }
                None => {
                    assert_eq!(sampled, None, "case {case}: missed a contact");
                    clear += 1;
                }
            }
        }
        assert_eq!(contacts + clear, 10_000);
        assert!(contacts > 1000 && clear > 1000, "{contacts} contacts, {clear} clear");
    }

    #[test]
    fn social_metrics_agree_with_a_time_sampled_reference() {
        let grid = OccupancyGrid::new_free(120, 120);
        let mut rng = ChaCha8Rng::seed_from_u64(16);
        let samples = 4000;
        for case in 0..300 {
            let specs: Vec<PersonSpec> = (0..rng.random_range(1..4))
                .map(|_| {
                    let from = Point::new(rng.random_range(30.0..90.0), rng.random_range(30.0..90.0));
                    let to = Point::new(rng.random_range(30.0..90.0), rng.random_range(30.0..90.0));
                    person(from, to, rng.random_range(0.5..2.0))
                })
                .collect();
            let people = People::new(&grid, specs, Some(M), 0).unwrap();
            let crowd = Crowd::new(&people, None, &mut rng);
            let start = Point::new(rng.random_range(30.0..90.0), rng.random_range(30.0..90.0));
            let end = Point::new(rng.random_range(30.0..90.0), rng.random_range(30.0..90.0));
            let duration_s = (end - start).norm() / rng.random_range(5.0..40.0);
            let segment = MotionSegment::Straight { start, end, heading: 0.0, start_s: 0.0, duration_s };
            let radius = 5.0;
            let mut exact = crowd.clone();
            let contact = exact.advance_along(&segment, radius).map(|(t, _)| t);
            let tally = *exact.social();
            // The reference samples up to the contact (where the mission stops).
            let stop = contact.unwrap_or(duration_s);
            let times: Vec<Real> = (0..=samples).map(|i| stop * i as Real / samples as Real).collect();
            let gaps = reference_gaps(crowd, &segment, radius, &times);
            let sampled_min = gaps.iter().copied().fold(Real::INFINITY, Real::min).max(0.0);
            let exact_min = tally.min_person_distance.unwrap();
            // The sampled minimum is never below the exact one, and close to it.
            assert!(exact_min <= sampled_min + 1e-9, "case {case}: {exact_min} > {sampled_min}");
            // Between two samples the gap moves by at most the relative speed (robot ≤ 40, person ≤ 52 cells/s) × Δt.
            assert!(sampled_min - exact_min <= 100.0 * stop / samples as Real + 1e-9, "case {case}");
            let dt = stop / samples as Real;
            for (threshold, measured) in [
                (people.personal_space(), tally.personal_space_time_s),
                (people.intimate_space(), tally.intimate_space_time_s),
            ] {
                let inside = gaps[..samples].iter().filter(|g| **g < threshold).count() as Real * dt;
                assert!((inside - measured).abs() <= 8.0 * dt + 1e-9, "case {case}: {inside} vs {measured}");
            }
        }
    }
}
