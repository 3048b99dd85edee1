//! Turning a parsed [`ScenarioConfig`] into a validated [`Scenario`]:
//! defaults from [`DEFAULTS`], `*_m` keys converted with the map's
//! resolution, every number range-checked with its line.

use std::ops::Range;

use indoorsim_core::local_map::UnknownCells;
use indoorsim_core::people::{Area, DesiredSpeed, FlowSpec, PersonSpec, WalkMode};
use indoorsim_core::{Compact, MoverShape, Point, Real};
use toml::Spanned;

use super::bounds::{Bound, MAX_MOVERS, MAX_WAYPOINTS, bound_of};
use super::raw::{FlowConfig, MoverConfig, PersonConfig, ScenarioConfig, SpeedValue};
use super::{
    DEFAULTS, LimitsSpec, LocalMapKind, LocalMapSpec, MotionSpec, MoverShapeKind, MoverSpec, PlacementLines,
    PlannerSpec, Preset, RobotSpec, Scenario, ScenarioFile, SensorSpec, line_of,
};
use crate::error::ScenarioError;

/// A key name with its optional spanned number.
type KeyedNum<'a> = (&'static str, &'a Option<Spanned<f64>>);

/// The range of `key` from [`super::bounds::BOUNDS`] (any finite value for a
/// key the table lacks; a unit test checks that every key has one).
fn bound(key: &str) -> Bound {
    bound_of(key).unwrap_or(Bound { min: Real::MIN, min_inclusive: true, max: Real::MAX, zero_is_off: false })
}

/// Whether any `*_m` key is set.
pub(super) fn uses_metres(c: &ScenarioConfig) -> bool {
    let top = [
        &c.goal_tolerance_m,
        &c.robot.radius_m,
        &c.robot.speed_m,
        &c.robot.track_width_m,
        &c.sensor.max_range_m,
        &c.sensor.sense_every_m,
        &c.sensor.range_sigma_m,
        &c.planner.range_m,
        &c.robot.lookahead_m,
        &c.robot.waypoint_tolerance_m,
    ];
    top.iter().any(|v| v.is_some())
        || c.movers.iter().map(Spanned::get_ref).any(|m| {
            m.radius_m.is_some() || m.half_width_m.is_some() || m.half_height_m.is_some() || m.speed_m.is_some()
        })
        || c.people.iter().map(Spanned::get_ref).any(|p| p.radius_m.is_some() || p.speed_m.is_some())
        || c.flows.iter().map(Spanned::get_ref).any(|f| f.radius_m.is_some() || f.speed_m.is_some())
}

/// Validation context: where the text came from and the map's resolution.
struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
    resolution: Option<Real>,
}

impl Ctx<'_> {
    fn line(&self, span: Range<usize>) -> Option<usize> {
        line_of(self.text, span.start)
    }

    fn invalid(&self, span: Range<usize>, field: &str, expected: impl Into<String>, value: String) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_string(),
            line: self.line(span),
            field: field.to_string(),
            expected: expected.into(),
            value,
        }
    }

    /// A finite number within the range of `key` (`field` names it in the
    /// message: the key itself or one mover's).
    fn number(&self, field: &str, value: &Spanned<f64>) -> Result<Real, ScenarioError> {
        let v = *value.get_ref();
        if !v.is_finite() {
            return Err(self.invalid(value.span(), field, "a finite number", Compact(v).to_string()));
        }
        let bound = bound(field);
        if !bound.accepts(v) {
            return Err(self.invalid(value.span(), field, bound.words(), Compact(v).to_string()));
        }
        Ok(v)
    }

    /// An optional number within its range, or `default`.
    fn plain(&self, field: &str, value: &Option<Spanned<f64>>, default: Real) -> Result<Real, ScenarioError> {
        value.as_ref().map_or(Ok(default), |v| self.number(field, v))
    }

    /// A length or speed given in cells (`field`) or metres (`field_m`), or
    /// `default` cells; the range is that of `field`, in cells.
    fn cells(
        &self,
        field: &str,
        cells: &Option<Spanned<f64>>,
        metres: &Option<Spanned<f64>>,
        default: Real,
    ) -> Result<Real, ScenarioError> {
        let metric_field = format!("{field}_m");
        match (cells, metres) {
            (Some(_), Some(m)) => Err(ScenarioError::Conflict {
                file: self.file.to_string(),
                line: self.line(m.span()),
                field: field.to_string(),
                other: metric_field,
            }),
            (Some(c), None) => self.number(field, c),
            (None, Some(m)) => {
                let v = *m.get_ref();
                if !v.is_finite() {
                    return Err(self.invalid(m.span(), &metric_field, "a finite number", Compact(v).to_string()));
                }
                let Some(res) = self.resolution else {
                    return Err(ScenarioError::NeedsResolution {
                        file: self.file.to_string(),
                        line: self.line(m.span()),
                        field: metric_field,
                        cells_field: field.to_string(),
                    });
                };
                let converted = v / res;
                let bound = bound(field);
                if !bound.accepts(converted) {
                    return Err(self.invalid(
                        m.span(),
                        &metric_field,
                        format!("{} cells at {} m per cell", bound.words(), Compact(res)),
                        format!("{} m = {} cells", Compact(v), Compact(converted)),
                    ));
                }
                Ok(converted)
            }
            (None, None) => Ok(default),
        }
    }

    /// An optional count within the range of `field`, or `default`.
    fn count(&self, field: &str, value: &Option<Spanned<i64>>, default: u64) -> Result<u64, ScenarioError> {
        let bound = bound(field);
        match value {
            None => Ok(default),
            Some(v) if bound.accepts(*v.get_ref() as Real) => Ok(*v.get_ref() as u64),
            Some(v) => Err(self.invalid(v.span(), field, bound.words(), v.get_ref().to_string())),
        }
    }

    /// A point `[x, y]` with finite, non-negative coordinates.
    fn point(&self, field: &str, span: Range<usize>, xy: &[f64]) -> Result<Point, ScenarioError> {
        let shown = || format!("[{}]", xy.iter().map(|c| Compact(*c).to_string()).collect::<Vec<_>>().join(", "));
        match xy {
            [x, y] if [x, y].iter().all(|c| c.is_finite() && **c >= 0.0) => Ok(Point::new(*x, *y)),
            [_, _] => Err(self.invalid(span, field, "finite coordinates >= 0", shown())),
            _ => Err(self.invalid(span, field, "a point [x, y] of 2 coordinates", shown())),
        }
    }

    /// A required position.
    fn position(&self, field: &str, value: &Option<Spanned<Vec<f64>>>) -> Result<Point, ScenarioError> {
        match value {
            Some(v) => self.point(field, v.span(), v.get_ref()),
            None => Err(ScenarioError::Missing { file: self.file.to_string(), line: None, field: field.to_string() }),
        }
    }

    /// A one-line text; `name`s must also be non-empty.
    fn text(&self, field: &str, value: &Spanned<String>, non_empty: bool) -> Result<String, ScenarioError> {
        let s = value.get_ref();
        match text_problem(s, non_empty) {
            Some(expected) => Err(self.invalid(value.span(), field, expected, format!("{s:?}"))),
            None => Ok(s.clone()),
        }
    }

    /// Waypoints `[[x, y], …]` of `field` (1 to [`MAX_WAYPOINTS`]).
    fn waypoints(&self, field: &str, path: &Spanned<Vec<Vec<f64>>>) -> Result<Vec<Point>, ScenarioError> {
        let count = path.get_ref().len();
        if count == 0 {
            return Err(self.invalid(path.span(), field, "at least one waypoint", "[]".into()));
        }
        if count > MAX_WAYPOINTS {
            let shown = format!("{count} waypoints");
            return Err(self.invalid(path.span(), field, format!("at most {MAX_WAYPOINTS} waypoints"), shown));
        }
        path.get_ref().iter().enumerate().map(|(j, xy)| self.point(&format!("{field}[{j}]"), path.span(), xy)).collect()
    }

    /// One `[[people]]` table: defaults 0.25 m and 1.3 m/s where the map has
    /// a resolution, 3 cells and 15 cells/s otherwise (SPEC §13).
    fn person(&self, index: usize, spanned: &Spanned<PersonConfig>) -> Result<PersonSpec, ScenarioError> {
        let p = spanned.get_ref();
        let key = |k: &str| format!("people[{index}].{k}");
        let (radius_default, speed_default) = match self.resolution {
            Some(res) => (DEFAULTS.person_radius_m / res, DEFAULTS.person_speed_mps / res),
            None => (DEFAULTS.person_radius, DEFAULTS.person_speed),
        };
        let radius = self.cells(&key("radius"), &p.radius, &p.radius_m, radius_default)?;
        let speed = self.desired_speed(&key, &p.speed, &p.speed_m, speed_default)?;
        Ok(PersonSpec {
            radius,
            waypoints: self.waypoints(&key("path"), &p.path)?,
            mode: p.mode.as_ref().map_or(WalkMode::Loop, |m| *m.get_ref()),
            speed,
            ignores_robot: p.ignores_robot.as_ref().is_some_and(|b| *b.get_ref()),
        })
    }

    /// A desired speed: `speed` (a number of cells/s or `"random"`) or
    /// `speed_m`, or `default` cells/s; `key` makes the field names.
    fn desired_speed(
        &self,
        key: &dyn Fn(&str) -> String,
        speed: &Option<Spanned<SpeedValue>>,
        speed_m: &Option<Spanned<f64>>,
        default: Real,
    ) -> Result<DesiredSpeed, ScenarioError> {
        match speed {
            Some(v) if speed_m.is_some() => Err(ScenarioError::Conflict {
                file: self.file.to_string(),
                line: self.line(v.span()),
                field: key("speed"),
                other: key("speed_m"),
            }),
            Some(v) => match v.get_ref() {
                SpeedValue::Number(n) => {
                    Ok(DesiredSpeed::Fixed(self.number(&key("speed"), &Spanned::new(v.span(), *n))?))
                }
                SpeedValue::Word(w) if w == "random" => Ok(DesiredSpeed::Random),
                SpeedValue::Word(w) => {
                    Err(self.invalid(v.span(), &key("speed"), "a number or \"random\"", format!("{w:?}")))
                }
            },
            None => Ok(DesiredSpeed::Fixed(self.cells(&key("speed"), &None, speed_m, default)?)),
        }
    }

    /// A rectangle `[x_min, y_min, x_max, y_max]` of `field`, cells.
    fn area(&self, field: &str, value: &Spanned<Vec<f64>>) -> Result<Area, ScenarioError> {
        let v = value.get_ref();
        let shown = || format!("[{}]", v.iter().map(|c| Compact(*c).to_string()).collect::<Vec<_>>().join(", "));
        match v.as_slice() {
            [x0, y0, x1, y1] if v.iter().all(|c| c.is_finite() && *c >= 0.0) && x0 <= x1 && y0 <= y1 => {
                Ok(Area { min: Point::new(*x0, *y0), max: Point::new(*x1, *y1) })
            }
            [_, _, _, _] => Err(self.invalid(
                value.span(),
                field,
                "finite coordinates >= 0 with x_min <= x_max and y_min <= y_max",
                shown(),
            )),
            _ => Err(self.invalid(value.span(), field, "a rectangle [x_min, y_min, x_max, y_max]", shown())),
        }
    }

    /// One `[[flows]]` table: the person defaults of SPEC §13, phase 0.
    fn flow(&self, index: usize, spanned: &Spanned<FlowConfig>) -> Result<FlowSpec, ScenarioError> {
        let f = spanned.get_ref();
        let key = |k: &str| format!("flows[{index}].{k}");
        let (radius_default, speed_default) = match self.resolution {
            Some(res) => (DEFAULTS.person_radius_m / res, DEFAULTS.person_speed_mps / res),
            None => (DEFAULTS.person_radius, DEFAULTS.person_speed),
        };
        Ok(FlowSpec {
            rate_per_min: self.number(&key("rate_per_min"), &f.rate_per_min)?,
            spawn: self.area(&key("spawn"), &f.spawn)?,
            destination: self.area(&key("destination"), &f.destination)?,
            radius: self.cells(&key("radius"), &f.radius, &f.radius_m, radius_default)?,
            speed: self.desired_speed(&key, &f.speed, &f.speed_m, speed_default)?,
            ignores_robot: f.ignores_robot.as_ref().is_some_and(|b| *b.get_ref()),
            phase_s: self.plain(&key("phase"), &f.phase, 0.0)?,
        })
    }

    fn mover(&self, index: usize, spanned: &Spanned<MoverConfig>) -> Result<MoverSpec, ScenarioError> {
        let m = spanned.get_ref();
        let key = |k: &str| format!("movers[{index}].{k}");
        let kind = m.shape.as_ref().map_or(DEFAULTS.mover_shape, |s| *s.get_ref());
        let (shape_name, not_for_shape): (&str, [KeyedNum<'_>; 4]) = match kind {
            MoverShapeKind::Disc => (
                "disc",
                [
                    ("half_width", &m.half_width),
                    ("half_width_m", &m.half_width_m),
                    ("half_height", &m.half_height),
                    ("half_height_m", &m.half_height_m),
                ],
            ),
            MoverShapeKind::Box => {
                ("box", [("radius", &m.radius), ("radius_m", &m.radius_m), ("", &None), ("", &None)])
            }
        };
        if let Some((name, Some(v))) = not_for_shape.iter().find(|(_, v)| v.is_some()) {
            return Err(ScenarioError::Inapplicable {
                file: self.file.to_string(),
                line: self.line(v.span()),
                field: key(name),
                shape: shape_name.to_string(),
            });
        }
        let shape = match kind {
            MoverShapeKind::Disc => {
                MoverShape::Disc { radius: self.cells(&key("radius"), &m.radius, &m.radius_m, DEFAULTS.mover_radius)? }
            }
            MoverShapeKind::Box => MoverShape::Box {
                half_width: self.cells(
                    &key("half_width"),
                    &m.half_width,
                    &m.half_width_m,
                    DEFAULTS.mover_half_extent,
                )?,
                half_height: self.cells(
                    &key("half_height"),
                    &m.half_height,
                    &m.half_height_m,
                    DEFAULTS.mover_half_extent,
                )?,
            },
        };
        let waypoints = m.path.get_ref().len();
        if waypoints == 0 {
            return Err(self.invalid(m.path.span(), &key("path"), "at least one waypoint", "[]".into()));
        }
        if waypoints > MAX_WAYPOINTS {
            let count = format!("{waypoints} waypoints");
            return Err(self.invalid(m.path.span(), &key("path"), format!("at most {MAX_WAYPOINTS} waypoints"), count));
        }
        let path = m
            .path
            .get_ref()
            .iter()
            .enumerate()
            .map(|(j, xy)| self.point(&format!("movers[{index}].path[{j}]"), m.path.span(), xy))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(MoverSpec {
            shape,
            speed: self.cells(&key("speed"), &m.speed, &m.speed_m, DEFAULTS.mover_speed)?,
            path,
            mode: m.mode.as_ref().map_or(DEFAULTS.mover_mode, |s| *s.get_ref()),
            phase: self.plain(&key("phase"), &m.phase, DEFAULTS.mover_phase)?,
        })
    }
}

/// See [`ScenarioFile::resolve`].
pub(super) fn resolve(file: &ScenarioFile, resolution: Option<Real>) -> Result<Scenario, ScenarioError> {
    if let Some(res) = resolution
        && !(res.is_finite() && res > 0.0)
    {
        return Err(ScenarioError::Invalid {
            file: file.file.clone(),
            line: None,
            field: "map resolution".into(),
            expected: "> 0 and finite (metres per cell)".into(),
            value: Compact(res).to_string(),
        });
    }
    let ctx = Ctx { file: &file.file, text: &file.text, resolution };
    let c = &file.config;
    let d = DEFAULTS;
    let preset = match (file.preset, &c.preset) {
        (Some(imposed), _) => imposed,
        (None, Some(named)) => Preset::from_name(named.get_ref())
            .ok_or_else(|| ctx.invalid(named.span(), "preset", Preset::choices(), format!("{:?}", named.get_ref())))?,
        (None, None) => Preset::Seed,
    };
    let pd = preset.defaults();

    let name = match &c.name {
        Some(n) => ctx.text("name", n, true)?,
        None if file.default_name.trim().is_empty() => "scenario".to_string(),
        None => file.default_name.clone(),
    };
    let description =
        c.description.as_ref().map(|s| ctx.text("description", s, false)).transpose()?.unwrap_or_default();
    let map = ctx.text("map", &c.map, true)?;
    let start = ctx.position("start", &c.start)?;
    let goal = ctx.position("goal", &c.goal)?;
    let goal_tolerance = ctx.cells("goal_tolerance", &c.goal_tolerance, &c.goal_tolerance_m, d.goal_tolerance)?;
    if (goal - start).norm() <= goal_tolerance {
        let span = c.goal.as_ref().map_or(0..0, Spanned::span);
        return Err(ctx.invalid(
            span,
            "goal",
            format!("farther than goal_tolerance ({}) from start", Compact(goal_tolerance)),
            format!("[{}, {}]", Compact(goal.x), Compact(goal.y)),
        ));
    }

    let r = &c.robot;
    let robot = RobotSpec {
        radius: ctx.cells("robot.radius", &r.radius, &r.radius_m, d.robot.radius)?,
        speed: ctx.cells("robot.speed", &r.speed, &r.speed_m, d.robot.speed)?,
        angular_speed: ctx.plain("robot.angular_speed", &r.angular_speed, d.robot.angular_speed)?,
        track_width: ctx.cells("robot.track_width", &r.track_width, &r.track_width_m, d.robot.track_width)?,
    };

    if c.movers.len() > MAX_MOVERS {
        let span = c.movers[MAX_MOVERS].span();
        return Err(ctx.invalid(span, "movers", format!("at most {MAX_MOVERS} movers"), c.movers.len().to_string()));
    }
    let movers = c.movers.iter().enumerate().map(|(i, m)| ctx.mover(i, m)).collect::<Result<Vec<_>, _>>()?;
    if c.people.len() > MAX_MOVERS {
        let span = c.people[MAX_MOVERS].span();
        return Err(ctx.invalid(span, "people", format!("at most {MAX_MOVERS} people"), c.people.len().to_string()));
    }
    let people = c.people.iter().enumerate().map(|(i, p)| ctx.person(i, p)).collect::<Result<Vec<_>, _>>()?;
    if c.flows.len() > MAX_MOVERS {
        let span = c.flows[MAX_MOVERS].span();
        return Err(ctx.invalid(span, "flows", format!("at most {MAX_MOVERS} flows"), c.flows.len().to_string()));
    }
    let flows = c.flows.iter().enumerate().map(|(i, f)| ctx.flow(i, f)).collect::<Result<Vec<_>, _>>()?;

    let s = &c.sensor;
    let sense_default = if movers.is_empty() && people.is_empty() && flows.is_empty() {
        d.sensor.sense_every
    } else {
        d.sense_every_with_movers
    };
    let sensor = SensorSpec {
        model: s.model.as_ref().map_or(d.sensor.model, |m| *m.get_ref()),
        max_range: ctx.cells("sensor.max_range", &s.max_range, &s.max_range_m, d.sensor.max_range)?,
        sense_every: ctx.cells("sensor.sense_every", &s.sense_every, &s.sense_every_m, sense_default)?,
        rate_hz: s.rate_hz.as_ref().map(|r| ctx.number("sensor.rate_hz", r)).transpose()?.or(pd.rate_hz),
        range_sigma: ctx.cells("sensor.range_sigma", &s.range_sigma, &s.range_sigma_m, pd.range_sigma)?,
        dropout: ctx.plain("sensor.dropout", &s.dropout, pd.dropout)?,
        false_hit: ctx.plain("sensor.false_hit", &s.false_hit, d.sensor.false_hit)?,
    };

    let p = &c.planner;
    let planner = PlannerSpec {
        range: ctx.cells("planner.range", &p.range, &p.range_m, d.planner.range)?,
        goal_bias: ctx.plain("planner.goal_bias", &p.goal_bias, d.planner.goal_bias)?,
        max_samples: ctx.count("planner.max_samples", &p.max_samples, d.planner.max_samples)?,
        refine_samples: ctx.count("planner.refine_samples", &p.refine_samples, d.planner.refine_samples)?,
        max_time_s: p.max_time_s.as_ref().map(|t| ctx.number("planner.max_time_s", t)).transpose()?,
        unknown: p.unknown.as_ref().map_or(d.planner.unknown, |u| *u.get_ref()),
    };
    let local_map = LocalMapSpec { model: c.local_map.model.as_ref().map_or(pd.local_map, |m| *m.get_ref()) };
    if let (Some(unknown), Some(expected)) = (&p.unknown, unknown_problem(local_map.model, planner.unknown)) {
        let value = format!("{:?}", planner.unknown.name());
        return Err(ctx.invalid(unknown.span(), "planner.unknown", expected, value));
    }

    let l = &c.limits;
    let limits = LimitsSpec {
        max_steps: ctx.count("limits.max_steps", &l.max_steps, d.limits.max_steps)?,
        max_time_s: ctx.plain("limits.max_time_s", &l.max_time_s, d.limits.max_time_s)?,
    };

    let dm = &d.motion;
    let motion = MotionSpec {
        model: r.motion.as_ref().map_or(dm.model, |m| *m.get_ref()),
        lookahead: match (&r.lookahead, &r.lookahead_m) {
            (None, None) => None,
            _ => Some(ctx.cells("robot.lookahead", &r.lookahead, &r.lookahead_m, 0.0)?),
        },
        control_hz: ctx.plain("robot.control_hz", &r.control_hz, dm.control_hz)?,
        turn_sigma: ctx.plain("robot.turn_sigma", &r.turn_sigma, pd.turn_sigma)?,
        travel_sigma: ctx.plain("robot.travel_sigma", &r.travel_sigma, pd.travel_sigma)?,
        heading_drift: ctx.plain("robot.heading_drift", &r.heading_drift, pd.heading_drift)?,
        waypoint_tolerance: ctx.cells(
            "robot.waypoint_tolerance",
            &r.waypoint_tolerance,
            &r.waypoint_tolerance_m,
            dm.waypoint_tolerance,
        )?,
    };

    let lines = PlacementLines {
        radius: r.radius.as_ref().or(r.radius_m.as_ref()).and_then(|v| ctx.line(v.span())),
        start: c.start.as_ref().and_then(|v| ctx.line(v.span())),
        goal: c.goal.as_ref().and_then(|v| ctx.line(v.span())),
        movers: c.movers.iter().map(|m| ctx.line(m.get_ref().path.span())).collect(),
    };

    Ok(Scenario {
        name,
        description,
        file: file.file.clone(),
        map,
        map_path: file.map_path(),
        start,
        goal,
        goal_tolerance,
        robot,
        sensor,
        planner,
        limits,
        movers,
        people,
        preset,
        flows,
        local_map,
        motion,
        lines,
    })
}

/// What `planner.unknown` should be when `unknown` is not valid with the
/// local-map `model`: `blocked` needs the tri-state of `log_odds`.
pub(super) fn unknown_problem(model: LocalMapKind, unknown: UnknownCells) -> Option<&'static str> {
    (model == LocalMapKind::Hits && unknown == UnknownCells::Blocked)
        .then_some("\"free\" with local_map.model = \"hits\" (\"blocked\" needs \"log_odds\": hits know no free cells)")
}

/// What a text value (`name`, `description`) should be, when `s` is not
/// that: non-empty (when `non_empty`) and one line without control characters.
pub(super) fn text_problem(s: &str, non_empty: bool) -> Option<&'static str> {
    if non_empty && s.trim().is_empty() {
        Some("a non-empty string")
    } else if s.chars().any(char::is_control) {
        Some("one line without control characters")
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use crate::{Preset, ScenarioFile};

    #[test]
    fn a_preset_fills_only_the_keys_the_file_leaves_unset() {
        let text = |extra: &str| format!("map = \"room.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n{extra}");
        let seed = ScenarioFile::parse(&text(""), "s.toml").unwrap().resolve(None).unwrap();
        assert_eq!((seed.preset, seed.sensor.rate_hz, seed.sensor.range_sigma), (Preset::Seed, None, 0.0));
        let named = ScenarioFile::parse(&text("preset = \"realistic\"\n[sensor]\ndropout = 0.2\n"), "s.toml").unwrap();
        let realistic = named.resolve(None).unwrap();
        assert_eq!(realistic.preset, Preset::Realistic);
        assert_eq!(realistic.sensor.rate_hz, Some(10.0));
        assert_eq!(realistic.sensor.range_sigma, 0.5);
        assert_eq!(realistic.sensor.dropout, 0.2, "an explicit key keeps its value");
        assert_eq!(realistic.local_map.model, crate::LocalMapKind::LogOdds);
        let m = realistic.motion;
        assert_eq!((m.turn_sigma, m.travel_sigma, m.heading_drift), (0.02, 0.02, 0.001));
        // A preset imposed by the caller wins over the file's key.
        let mut imposed = named.clone();
        imposed.set_preset(Preset::Seed);
        let back = imposed.resolve(None).unwrap();
        assert_eq!((back.preset, back.sensor.rate_hz, back.sensor.dropout), (Preset::Seed, None, 0.2));
        // The rendering keeps the name and every value; the seed mode's has no preset key.
        let again = ScenarioFile::parse(&realistic.to_toml(), "s.toml").unwrap().resolve(None).unwrap();
        assert_eq!((again.preset, again.sensor), (realistic.preset, realistic.sensor));
        assert!(!seed.canonical_toml().contains("preset"));
        assert_ne!(realistic.hash(), seed.hash());
        let err = ScenarioFile::parse(&text("preset = \"noisy\"\n"), "s.toml").unwrap().resolve(None).unwrap_err();
        let err = err.to_string();
        assert!(err.contains("line 4") && err.contains("preset") && err.contains("\"realistic\""), "{err}");
    }

    fn with_planner(table: &str) -> String {
        format!("map = \"room.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n[planner]\n{table}")
    }

    #[test]
    fn issue_13_max_time_s_is_optional_positive_and_finite() {
        let off = ScenarioFile::parse(&with_planner(""), "s.toml").unwrap().resolve(None).unwrap();
        assert_eq!(off.planner.max_time_s, None);
        let on = ScenarioFile::parse(&with_planner("max_time_s = 0.25\n"), "s.toml").unwrap().resolve(None).unwrap();
        assert_eq!(on.planner.max_time_s, Some(0.25));
        for bad in ["0.0", "-1.0", "nan", "inf"] {
            let file = ScenarioFile::parse(&with_planner(&format!("max_time_s = {bad}\n")), "s.toml").unwrap();
            let err = file.resolve(None).unwrap_err().to_string();
            assert!(err.contains("planner.max_time_s") && err.contains("line 5"), "{bad}: {err}");
        }
    }

    #[test]
    fn issue_13_max_time_s_renders_only_when_set() {
        // The [planner] table of a rendering ([limits] has a max_time_s of its own).
        let planner_table = |text: String| {
            let from = text.find("[planner]").unwrap();
            let to = text.find("[limits]").unwrap();
            text[from..to].to_string()
        };
        let off = ScenarioFile::parse(&with_planner(""), "s.toml").unwrap().resolve(None).unwrap();
        let canonical = planner_table(off.canonical_toml());
        assert!(
            !canonical.contains("max_time_s"),
            "the seed mode's canonical form (and hash) is unchanged: {canonical}"
        );
        assert!(planner_table(off.to_toml()).contains("# max_time_s = off"));
        let on = ScenarioFile::parse(&with_planner("max_time_s = 0.25\n"), "s.toml").unwrap().resolve(None).unwrap();
        assert!(planner_table(on.canonical_toml()).contains("max_time_s = 0.25"));
        assert_ne!(on.hash(), off.hash());
        let again = ScenarioFile::parse(&on.to_toml(), "s.toml").unwrap().resolve(None).unwrap();
        assert_eq!(again.planner, on.planner);
    }
}
