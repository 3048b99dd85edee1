//! The valid range of every scenario value (issue 13): one table, [`BOUNDS`],
//! checked by the resolver (so the CLI, `plan` and Python all refuse the same
//! values), printed beside each key by `scenarios --show` and listed in the
//! scenario module docs (a test keeps the docs in step).
//!
//! The ranges are physical plausibility plus bounded work: every speed, rate
//! and count has an upper bound, every length one cap (map-dependent bounds
//! — the robot's radius at most the map's diagonal — are checked against the
//! loaded map by [`super::Scenario::check_placement`]). With them, one
//! mission's work is bounded by `limits.max_steps` times a constant that does
//! not depend on speeds: each motion command is judged in time independent
//! of the speeds (see `indoorsim_core::collision_judge`), `sense_every`
//! chunks count as motion commands, and each planner call has its sample
//! budget.

use indoorsim_core::{Compact, Real};

use crate::error::ScenarioError;

/// Longest length any scenario key may have, cells (lengths: radii,
/// ranges, tolerances, `sense_every`; positions are checked against the map).
pub const MAX_LENGTH: Real = 1e7;

/// Most `[[movers]]` a scenario may have.
pub const MAX_MOVERS: usize = 256;

/// Most waypoints a mover's `path` may have.
pub const MAX_WAYPOINTS: usize = 1000;

/// A closed or half-open interval of valid values, optionally with 0 as a
/// separate "off" value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Smallest valid value.
    pub min: Real,
    /// Whether `min` itself is valid (`>=`) or only larger values (`>`).
    pub min_inclusive: bool,
    /// Largest valid value (inclusive).
    pub max: Real,
    /// Whether 0 is also valid (meaning "off") although below `min`.
    pub zero_is_off: bool,
}

impl Bound {
    const fn closed(min: Real, max: Real) -> Self {
        Self { min, min_inclusive: true, max, zero_is_off: false }
    }

    const fn above(min: Real, max: Real) -> Self {
        Self { min, min_inclusive: false, max, zero_is_off: false }
    }

    /// Whether `v` is valid (finite and in range).
    ///
    /// ```
    /// use indoorsim_sim::scenario::bounds::bound_of;
    /// let speed = bound_of("robot.speed").unwrap();
    /// assert!(speed.accepts(20.0) && !speed.accepts(1e300) && !speed.accepts(1e-300));
    /// assert!(bound_of("sensor.sense_every").unwrap().accepts(0.0));
    /// ```
    pub fn accepts(&self, v: Real) -> bool {
        if !v.is_finite() {
            return false;
        }
        if self.zero_is_off && v == 0.0 {
            return true;
        }
        let above_min = if self.min_inclusive { v >= self.min } else { v > self.min };
        above_min && v <= self.max
    }

    /// The range in words, as error messages and `scenarios --show` print it.
    ///
    /// ```
    /// use indoorsim_sim::scenario::bounds::bound_of;
    /// assert_eq!(bound_of("planner.goal_bias").unwrap().words(), "in [0, 1]");
    /// assert_eq!(bound_of("robot.speed").unwrap().words(), "in [0.001, 1e6]");
    /// assert_eq!(bound_of("sensor.sense_every").unwrap().words(), "0 (off) or in [0.01, 1e7]");
    /// ```
    pub fn words(&self) -> String {
        let open = if self.min_inclusive { '[' } else { '(' };
        let interval = format!("{open}{}, {}]", Compact(self.min), Compact(self.max));
        if self.zero_is_off { format!("0 (off) or in {interval}") } else { format!("in {interval}") }
    }
}

/// Every bounded scenario key (dotted, as written; `movers[i].` keys apply
/// to each mover; the `_m` variants share their key's range, after
/// conversion to cells) with its unit and range.
pub const BOUNDS: &[(&str, &str, Bound)] = &[
    ("goal_tolerance", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("robot.radius", "cells", Bound::closed(0.0, MAX_LENGTH)),
    ("robot.speed", "cells/s", Bound::closed(1e-3, 1e6)),
    ("robot.angular_speed", "rad/s", Bound::closed(1e-3, 1e3)),
    ("robot.track_width", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("robot.lookahead", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("robot.control_hz", "Hz", Bound::above(0.0, 1e3)),
    ("robot.turn_sigma", "rad per rad", Bound::closed(0.0, 1.0)),
    ("robot.travel_sigma", "fraction", Bound::closed(0.0, 1.0)),
    ("robot.heading_drift", "rad per cell", Bound::closed(0.0, 1.0)),
    ("robot.waypoint_tolerance", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("sensor.max_range", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("sensor.sense_every", "cells", Bound { min: 0.01, min_inclusive: true, max: MAX_LENGTH, zero_is_off: true }),
    ("sensor.rate_hz", "Hz", Bound::above(0.0, 1e3)),
    ("sensor.range_sigma", "cells", Bound::closed(0.0, MAX_LENGTH)),
    ("sensor.dropout", "probability", Bound::closed(0.0, 1.0)),
    ("sensor.false_hit", "probability", Bound::closed(0.0, 1.0)),
    ("planner.range", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("planner.goal_bias", "probability", Bound::closed(0.0, 1.0)),
    ("planner.max_samples", "samples", Bound::closed(1.0, 1e7)),
    ("planner.refine_samples", "samples", Bound::closed(0.0, 1e7)),
    ("planner.max_time_s", "s", Bound::above(0.0, 1e7)),
    ("limits.max_steps", "motion commands", Bound::closed(1.0, 1e6)),
    ("limits.max_time_s", "s", Bound::above(0.0, 1e7)),
    ("movers[i].radius", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("movers[i].half_width", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("movers[i].half_height", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("movers[i].speed", "cells/s", Bound::closed(0.0, 1e6)),
    ("movers[i].phase", "s", Bound::closed(0.0, 1e7)),
    ("people[i].radius", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("people[i].speed", "cells/s", Bound::above(0.0, 1e6)),
    ("flows[i].rate_per_min", "spawns per minute", Bound::above(0.0, 120.0)),
    ("flows[i].radius", "cells", Bound::above(0.0, MAX_LENGTH)),
    ("flows[i].speed", "cells/s", Bound::above(0.0, 1e6)),
    ("flows[i].phase", "s", Bound::closed(0.0, 600.0)),
];

/// The range of `key` (`robot.speed`; mover keys as `movers[i].speed` or
/// with any index, `movers[3].speed`), or `None` for keys without one.
pub fn bound_of(key: &str) -> Option<Bound> {
    let indexed = |table: &str| key.strip_prefix(table).and_then(|rest| rest.split_once("].")).map(|(_, f)| f);
    let generic = match (indexed("movers["), indexed("people["), indexed("flows[")) {
        (Some(field), _, _) => format!("movers[i].{field}"),
        (None, Some(field), _) => format!("people[i].{field}"),
        (None, None, Some(field)) => format!("flows[i].{field}"),
        (None, None, None) => key.to_string(),
    };
    BOUNDS.iter().find(|(k, _, _)| *k == generic).map(|(_, _, b)| *b)
}

impl super::Scenario {
    /// Checks the resolved values against [`BOUNDS`]: the resolver checks
    /// what a file says, this checks a scenario edited after resolving (from
    /// Python, say), so every face refuses the same values with the same
    /// message. Movers are checked when they are resolved.
    ///
    /// ```
    /// use indoorsim_sim::ScenarioFile;
    /// let text = "map = \"m.png\"\nstart = [1.5, 1.5]\ngoal = [8.5, 1.5]\n";
    /// let mut scenario = ScenarioFile::parse(text, "m.toml").unwrap().resolve(None).unwrap();
    /// assert!(scenario.check_bounds().is_ok());
    /// scenario.name = "two\nlines".into();
    /// assert!(scenario.check_bounds().unwrap_err().to_string().contains("name must be one line"));
    /// scenario.name = "m".into();
    /// scenario.robot.speed = -1.0;
    /// assert_eq!(
    ///     scenario.check_bounds().unwrap_err().to_string(),
    ///     "scenario m.toml: robot.speed must be in [0.001, 1e6], got -1"
    /// );
    /// ```
    pub fn check_bounds(&self) -> Result<(), ScenarioError> {
        let (robot, sensor, planner, limits) = (&self.robot, &self.sensor, &self.planner, &self.limits);
        let values = [
            ("goal_tolerance", Some(self.goal_tolerance)),
            ("robot.radius", Some(robot.radius)),
            ("robot.speed", Some(robot.speed)),
            ("robot.angular_speed", Some(robot.angular_speed)),
            ("robot.track_width", Some(robot.track_width)),
            ("robot.lookahead", self.motion.lookahead),
            ("robot.control_hz", Some(self.motion.control_hz)),
            ("robot.turn_sigma", Some(self.motion.turn_sigma)),
            ("robot.travel_sigma", Some(self.motion.travel_sigma)),
            ("robot.heading_drift", Some(self.motion.heading_drift)),
            ("robot.waypoint_tolerance", Some(self.motion.waypoint_tolerance)),
            ("sensor.max_range", Some(sensor.max_range)),
            ("sensor.sense_every", Some(sensor.sense_every)),
            ("sensor.rate_hz", sensor.rate_hz),
            ("sensor.range_sigma", Some(sensor.range_sigma)),
            ("sensor.dropout", Some(sensor.dropout)),
            ("sensor.false_hit", Some(sensor.false_hit)),
            ("planner.range", Some(planner.range)),
            ("planner.goal_bias", Some(planner.goal_bias)),
            ("planner.max_samples", Some(planner.max_samples as Real)),
            ("planner.refine_samples", Some(planner.refine_samples as Real)),
            ("planner.max_time_s", planner.max_time_s),
            ("limits.max_steps", Some(limits.max_steps as Real)),
            ("limits.max_time_s", Some(limits.max_time_s)),
        ];
        for (field, text, non_empty) in [("name", &self.name, true), ("description", &self.description, false)] {
            if let Some(expected) = super::resolve::text_problem(text, non_empty) {
                return Err(ScenarioError::Invalid {
                    file: self.file.clone(),
                    line: None,
                    field: field.to_string(),
                    expected: expected.to_string(),
                    value: format!("{text:?}"),
                });
            }
        }
        if let Some(expected) = super::resolve::unknown_problem(self.local_map.model, planner.unknown) {
            return Err(ScenarioError::Invalid {
                file: self.file.clone(),
                line: None,
                field: "planner.unknown".to_string(),
                expected: expected.to_string(),
                value: format!("{:?}", planner.unknown.name()),
            });
        }
        for (key, value) in values {
            let (Some(value), Some(bound)) = (value, bound_of(key)) else { continue };
            if !bound.accepts(value) {
                return Err(ScenarioError::Invalid {
                    file: self.file.clone(),
                    line: None,
                    field: key.to_string(),
                    expected: bound.words(),
                    value: Compact(value).to_string(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bounded_scalar_key_is_checked_on_resolved_scenarios() {
        let text = "map = \"m.png\"\nstart = [1.5, 1.5]\ngoal = [8.5, 1.5]\n";
        let resolved = super::super::ScenarioFile::parse(text, "m.toml").unwrap().resolve(None).unwrap();
        type Edit = fn(&mut super::super::Scenario);
        let edits: [(&str, Edit); 7] = [
            ("robot.radius", |s| s.robot.radius = -1.0),
            ("sensor.sense_every", |s| s.sensor.sense_every = 1e-300),
            ("sensor.rate_hz", |s| s.sensor.rate_hz = Some(0.0)),
            ("planner.goal_bias", |s| s.planner.goal_bias = 2.0),
            ("planner.max_samples", |s| s.planner.max_samples = 0),
            ("planner.max_time_s", |s| s.planner.max_time_s = Some(Real::NAN)),
            ("limits.max_steps", |s| s.limits.max_steps = u64::MAX),
        ];
        for (key, edit) in edits {
            let mut scenario = resolved.clone();
            edit(&mut scenario);
            let err = scenario.check_bounds().unwrap_err().to_string();
            assert!(err.contains(&format!("{key} must be")), "{key}: {err}");
        }
    }

    #[test]
    fn issue_13_the_module_docs_list_every_range_of_the_table() {
        let docs = include_str!("../scenario.rs");
        for (key, _, bound) in BOUNDS {
            let name = key.rsplit('.').next().unwrap();
            let first_cell = |l: &str| l.strip_prefix("//! | ").and_then(|r| r.split(" |").next()).map(str::to_owned);
            let line = docs
                .lines()
                .find(|l| {
                    first_cell(l).is_some_and(|cell| {
                        cell.contains(&format!("`{key}`")) || key.contains("[i]") && cell.contains(&format!("`{name}`"))
                    })
                })
                .unwrap_or_else(|| panic!("no docs row for {key}"));
            assert!(line.contains(&bound.words()), "docs row of {key} lacks {:?}: {line}", bound.words());
        }
    }

    #[test]
    fn mover_keys_of_any_index_share_one_range() {
        assert_eq!(bound_of("movers[7].speed"), bound_of("movers[i].speed"));
        assert!(bound_of("movers[0].speed").is_some());
        assert_eq!(bound_of("robot.nothing"), None);
    }

    /// A scenario setting `key` to the TOML value `value` (mover keys on one box mover).
    fn scenario_with(key: &str, value: &str) -> String {
        let head = "map = \"m.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n";
        match key.split_once('.') {
            None => format!("{head}{key} = {value}\n"),
            Some(("movers[i]", field)) => {
                let shape = if field.starts_with("half_") { "box" } else { "disc" };
                format!("{head}[[movers]]\nshape = \"{shape}\"\npath = [[1, 1]]\n{field} = {value}\n")
            }
            Some(("people[i]", field)) => format!("{head}[[people]]\npath = [[1, 1]]\n{field} = {value}\n"),
            Some(("flows[i]", field)) => {
                let rate = if field == "rate_per_min" { String::new() } else { "rate_per_min = 6\n".into() };
                format!("{head}[[flows]]\n{rate}spawn = [1, 1, 2, 2]\ndestination = [5, 5, 6, 6]\n{field} = {value}\n")
            }
            Some((table, field)) => format!("{head}[{table}]\n{field} = {value}\n"),
        }
    }

    #[test]
    fn issue_13_every_bounded_key_refuses_values_outside_its_range() {
        let counts = ["planner.max_samples", "planner.refine_samples", "limits.max_steps"];
        for (key, _, bound) in BOUNDS {
            let (below, above) = if counts.contains(key) {
                (format!("{}", bound.min as i64 - 1), format!("{}", bound.max as i64 + 1))
            } else {
                let below = if bound.min_inclusive && bound.min > 0.0 { bound.min / 2.0 } else { bound.min - 1e-300 };
                let below = if bound.min_inclusive { below } else { bound.min };
                (format!("{below:e}"), format!("{:e}", bound.max * 10.0))
            };
            for value in [below, above, "1e300".to_string(), "nan".to_string()] {
                let text = scenario_with(key, &value);
                let resolved = super::super::ScenarioFile::parse(&text, "x.toml").and_then(|f| f.resolve(None));
                let message = match resolved {
                    Ok(_) => panic!("{key} = {value} was accepted"),
                    Err(err) => err.to_string(),
                };
                let shown = key.replace("[i]", "[0]");
                let field = key.rsplit('.').next().unwrap();
                assert!(
                    message.contains(&shown) || message.contains(&format!("{field}: ")),
                    "{key} = {value}: {message}"
                );
                assert_eq!(message.lines().count(), 1, "{message}");
                assert!(message.len() < 200, "compact: {message}");
                if value != "nan" && !counts.contains(key) {
                    assert!(message.contains(&bound.words()), "{key} = {value}: {message}");
                }
            }
            // The default itself is inside the range (the defaults resolve).
            let defaults = super::super::ScenarioFile::parse(&scenario_with("name", "\"n\""), "x.toml").unwrap();
            assert!(defaults.resolve(None).is_ok());
        }
    }

    #[test]
    fn issue_13_a_mover_waypoint_of_three_coordinates_is_refused() {
        let text = "map = \"m.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n[[movers]]\npath = [[1, 1], [5, 5, 9]]\n";
        let err = super::super::ScenarioFile::parse(text, "x.toml").unwrap().resolve(None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "scenario x.toml line 5: movers[0].path[1] must be a point [x, y] of 2 coordinates, got [5, 5, 9]"
        );
    }
}
