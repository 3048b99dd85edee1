//! People: pedestrians of the ground truth that react to each other, to the
//! walls and to the robot (SPEC §13 "People").
//!
//! Unlike the scripted [`crate::MovingObstacle`]s, which are closed-form in
//! time, people are a stateful simulation: a [`Crowd`] advances them in
//! fixed steps of [`STEP_S`] seconds with the social force model
//! (Helbing & Molnár 1995) in the form and with the parameters of Helbing,
//! Farkas & Vicsek (2000) ([`SocialForce`]), integrated semi-implicitly
//! (velocity first, then position with the new velocity), so within one
//! step every person moves in a straight line at constant velocity. The
//! collision judge uses that: robot disc against person disc with linear
//! relative motion is a quadratic ([`Crowd::advance_along`]).
//!
//! [`People`] is what does not change during a mission (the persons and
//! the [`FlowSpec`]s as the scenario gives them, the model, the indexed
//! walls); a [`Crowd`] is one mission's people, seeded by the people's own
//! random stream.
//!
//! The sensor sees people as movers ([`crate::MoverState`] discs whose ids
//! follow the scripted movers'), so they never enter the static local map;
//! what a planner knows of them is their position and velocity when seen.

pub mod crowd;
pub mod flow;
mod neighbours;
mod pairs;
pub mod social;
pub mod social_force;
pub mod walls;

pub use crowd::Crowd;
pub use flow::{Area, FlowSpec};
pub use social::SocialTally;
pub use social_force::{Body, SocialForce};
pub use walls::WallField;

use crate::error::CoreError;
use crate::grid::Occupancy;
use crate::math::{Point, Real};

/// The fixed integration step of the social force model, seconds.
pub const STEP_S: Real = 0.05;

/// Metres per cell assumed by the model on maps without a resolution: the
/// default desired speed of 15 cells/s then is the paper's 1.3 m/s.
pub const NOMINAL_METRES_PER_CELL: Real = 1.3 / 15.0;

/// Personal space (SPEC §13): edge-to-edge distance, metres.
pub const PERSONAL_SPACE_M: Real = 1.2;
/// Personal space on maps without a resolution, cells.
pub const PERSONAL_SPACE_CELLS: Real = 24.0;
/// Intimate space (SPEC §13): edge-to-edge distance, metres.
pub const INTIMATE_SPACE_M: Real = 0.45;
/// Intimate space on maps without a resolution, cells.
pub const INTIMATE_SPACE_CELLS: Real = 9.0;

/// Mean of the `"random"` desired speed, m/s.
pub const RANDOM_SPEED_MEAN_MPS: Real = 1.3;
/// Standard deviation of the `"random"` desired speed, m/s.
pub const RANDOM_SPEED_SIGMA_MPS: Real = 0.26;
/// The `"random"` desired speed is clipped to this range, m/s.
pub const RANDOM_SPEED_RANGE_MPS: (Real, Real) = (0.5, 2.0);

/// What a person does after its last waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WalkMode {
    /// Back to the first waypoint, and again.
    Loop,
    /// Back along the waypoints, and again.
    #[serde(alias = "ping_pong")]
    PingPong,
    /// Leaves the world on arriving at the last waypoint.
    Vanish,
}

impl WalkMode {
    /// The name scenario files use (`loop`, `ping-pong`, `vanish`).
    ///
    /// ```
    /// assert_eq!(indoorsim_core::people::WalkMode::Vanish.as_str(), "vanish");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            WalkMode::Loop => "loop",
            WalkMode::PingPong => "ping-pong",
            WalkMode::Vanish => "vanish",
        }
    }
}

/// A person's desired walking speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesiredSpeed {
    /// This speed, cells/s.
    Fixed(Real),
    /// Drawn per person from N(1.3, 0.26²) m/s clipped to [0.5, 2.0] m/s.
    Random,
}

/// One person as a scenario describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct PersonSpec {
    /// Radius of the person's disc, cells.
    pub radius: Real,
    /// Waypoints, cells; the person starts on the first.
    pub waypoints: Vec<Point>,
    /// What happens after the last waypoint.
    pub mode: WalkMode,
    /// Desired speed.
    pub speed: DesiredSpeed,
    /// Whether the person walks as if the robot were not there.
    pub ignores_robot: bool,
}

/// The fixed part of a world's people: persons, model and walls.
#[derive(Debug, Clone, PartialEq)]
pub struct People {
    persons: Vec<PersonSpec>,
    flows: Vec<FlowSpec>,
    model: SocialForce,
    walls: WallField,
    /// Radius of the widest person or flow, cells.
    widest: Real,
    metres_per_cell: Real,
    first_id: usize,
    personal_space: Real,
    intimate_space: Real,
}

fn invalid(name: String, value: Real, expected: &str) -> CoreError {
    CoreError::InvalidParameter { name, value, expected: expected.to_owned() }
}

impl People {
    /// The people `persons` on `grid` (whose blocked cells are the walls),
    /// on a map of `resolution` metres per cell (`None`: the model runs at
    /// [`NOMINAL_METRES_PER_CELL`] and the social distances are the cell
    /// values of SPEC §13). Person `i` is reported as mover id
    /// `first_id + i` (after the scripted movers).
    ///
    /// Errors name the field as `people[i].…`: no waypoints, non-finite
    /// waypoints, a radius or fixed speed that is not positive and finite.
    ///
    /// ```
    /// use indoorsim_core::people::{DesiredSpeed, People, PersonSpec, WalkMode};
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// let grid = OccupancyGrid::new_free(10, 10);
    /// let person = PersonSpec { radius: 0.0, waypoints: vec![Point::new(1.0, 1.0)], mode: WalkMode::Loop,
    ///     speed: DesiredSpeed::Random, ignores_robot: false };
    /// let err = People::new(&grid, vec![person], Some(0.1), 0).unwrap_err();
    /// assert_eq!(err.to_string(), "people[0].radius must be > 0 and finite, got 0");
    /// ```
    pub fn new<O: Occupancy + ?Sized>(
        grid: &O,
        persons: Vec<PersonSpec>,
        resolution: Option<Real>,
        first_id: usize,
    ) -> Result<Self, CoreError> {
        let metres_per_cell = resolution.unwrap_or(NOMINAL_METRES_PER_CELL);
        let (personal_space, intimate_space) = match resolution {
            Some(res) => (PERSONAL_SPACE_M / res, INTIMATE_SPACE_M / res),
            None => (PERSONAL_SPACE_CELLS, INTIMATE_SPACE_CELLS),
        };
        if !(metres_per_cell.is_finite() && metres_per_cell > 0.0) {
            return Err(invalid("map resolution".into(), metres_per_cell, "> 0 and finite"));
        }
        for (i, p) in persons.iter().enumerate() {
            if !(p.radius.is_finite() && p.radius > 0.0) {
                return Err(invalid(format!("people[{i}].radius"), p.radius, "> 0 and finite"));
            }
            if let DesiredSpeed::Fixed(v) = p.speed
                && !(v.is_finite() && v > 0.0)
            {
                return Err(invalid(format!("people[{i}].speed"), v, "> 0 and finite"));
            }
            if p.waypoints.is_empty() {
                return Err(invalid(format!("people[{i}].path"), 0.0, "a list of at least 1 waypoint"));
            }
            for (j, w) in p.waypoints.iter().enumerate() {
                for (axis, value) in [("x", w.x), ("y", w.y)] {
                    if !value.is_finite() {
                        return Err(invalid(format!("people[{i}].path[{j}].{axis}"), value, "finite"));
                    }
                }
            }
        }
        let model = SocialForce::new(metres_per_cell);
        let widest = persons.iter().map(|p| p.radius).fold(0.0, Real::max);
        let walls = WallField::new(grid, model.wall_cutoff + widest);
        Ok(Self {
            persons,
            flows: Vec::new(),
            model,
            walls,
            widest,
            metres_per_cell,
            first_id,
            personal_space,
            intimate_space,
        })
    }

    /// These people with `flows` spawning more on `grid` (the grid of
    /// [`People::new`]). Errors name the field as `flows[i].…`.
    ///
    /// ```
    /// use indoorsim_core::people::{Area, DesiredSpeed, FlowSpec, People};
    /// use indoorsim_core::{OccupancyGrid, Point};
    /// let grid = OccupancyGrid::new_free(10, 10);
    /// let area = Area { min: Point::new(1.0, 1.0), max: Point::new(3.0, 3.0) };
    /// let flow = FlowSpec { rate_per_min: 6.0, spawn: area, destination: area, radius: 0.5,
    ///     speed: DesiredSpeed::Random, ignores_robot: false, phase_s: 0.0 };
    /// let people = People::new(&grid, Vec::new(), None, 0).unwrap().with_flows(&grid, vec![flow]).unwrap();
    /// assert!(!people.is_empty());
    /// ```
    pub fn with_flows<O: Occupancy + ?Sized>(mut self, grid: &O, flows: Vec<FlowSpec>) -> Result<Self, CoreError> {
        for (i, flow) in flows.iter().enumerate() {
            flow.validate(i)?;
        }
        let widest = flows.iter().map(|f| f.radius).fold(self.widest, Real::max);
        if widest > self.widest {
            self.walls = WallField::new(grid, self.model.wall_cutoff + widest);
            self.widest = widest;
        }
        self.flows = flows;
        Ok(self)
    }

    /// The flows, in scenario order.
    pub fn flows(&self) -> &[FlowSpec] {
        &self.flows
    }

    /// How far apart (cells, centre to centre) two people can act on each
    /// other: the interaction radius plus two of the widest radii.
    pub fn reach(&self) -> Real {
        self.model.person_cutoff + 2.0 * self.widest
    }

    /// The persons, in scenario order.
    pub fn persons(&self) -> &[PersonSpec] {
        &self.persons
    }

    /// The social force model in cells.
    pub fn model(&self) -> &SocialForce {
        &self.model
    }

    /// The indexed walls.
    pub fn walls(&self) -> &WallField {
        &self.walls
    }

    /// Metres per cell the model runs at.
    pub fn metres_per_cell(&self) -> Real {
        self.metres_per_cell
    }

    /// Personal-space distance (edge to edge), cells.
    pub fn personal_space(&self) -> Real {
        self.personal_space
    }

    /// Intimate-space distance (edge to edge), cells.
    pub fn intimate_space(&self) -> Real {
        self.intimate_space
    }

    /// Mover id of the first person.
    pub fn first_id(&self) -> usize {
        self.first_id
    }

    /// Whether there is no person and no flow at all.
    pub fn is_empty(&self) -> bool {
        self.persons.is_empty() && self.flows.is_empty()
    }

    /// A desired speed in cells/s: `speed` itself, or a draw from `rng` for
    /// [`DesiredSpeed::Random`] (two uniforms, Box–Muller).
    pub fn draw_speed(&self, speed: DesiredSpeed, rng: &mut dyn rand::Rng) -> Real {
        match speed {
            DesiredSpeed::Fixed(v) => v,
            DesiredSpeed::Random => {
                let (lo, hi) = RANDOM_SPEED_RANGE_MPS;
                let normal = standard_normal(rng);
                (RANDOM_SPEED_MEAN_MPS + RANDOM_SPEED_SIGMA_MPS * normal).clamp(lo, hi) / self.metres_per_cell
            }
        }
    }
}

/// One standard normal draw (Box–Muller on two uniforms in (0, 1]).
fn standard_normal(rng: &mut dyn rand::Rng) -> Real {
    let unit = |rng: &mut dyn rand::Rng| ((rng.next_u64() >> 11) as Real + 1.0) / (1u64 << 53) as Real;
    let (u1, u2) = (unit(rng), unit(rng));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;
    use crate::grid::OccupancyGrid;

    #[test]
    fn random_speeds_have_the_stated_mean_and_range() {
        let people = People::new(&OccupancyGrid::new_free(4, 4), Vec::new(), Some(0.1), 0).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let draws: Vec<Real> = (0..20_000).map(|_| people.draw_speed(DesiredSpeed::Random, &mut rng) * 0.1).collect();
        let mean = draws.iter().sum::<Real>() / draws.len() as Real;
        assert!((mean - 1.3).abs() < 0.01, "mean {mean}");
        assert!(draws.iter().all(|v| (0.5..=2.0).contains(v)));
        let sd = (draws.iter().map(|v| (v - mean).powi(2)).sum::<Real>() / (draws.len() - 1) as Real).sqrt();
        assert!((sd - 0.26).abs() < 0.01, "sd {sd}");
    }

    #[test]
    fn walk_mode_accepts_both_spellings_of_ping_pong() {
        let a: WalkMode = serde_saphyr::from_str("ping-pong").unwrap();
        let b: WalkMode = serde_saphyr::from_str("ping_pong").unwrap();
        assert_eq!((a, b), (WalkMode::PingPong, WalkMode::PingPong));
    }
}
