//! Rendering a resolved [`Scenario`] back to TOML (every default filled in)
//! and hashing the canonical rendering.

use std::fmt::Write as _;

use indoorsim_core::people::DesiredSpeed;
use indoorsim_core::{MoverShape, Point, Real};

use indoorsim_core::local_map::UnknownCells;

use super::bounds::bound_of;
use super::{LocalMapKind, Scenario};

/// FNV-1a, 64-bit: offset basis `0xcbf29ce484222325`, prime `0x100000001b3`,
/// one byte at a time (Fowler, Noll & Vo). Stable across platforms and
/// releases; used for [`Scenario::hash`].
///
/// ```
/// use indoorsim_sim::fnv1a64;
/// assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
/// assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
/// assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
/// ```
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// A TOML float: Rust's shortest round-trip form, which is valid TOML for
/// every finite value (`20.0`, `0.05`, `1e-7`, `1e300`).
fn float(v: Real) -> String {
    format!("{v:?}")
}

/// A TOML basic string with the required escapes.
pub(super) fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

pub(super) fn point(p: Point) -> String {
    format!("[{}, {}]", float(p.x), float(p.y))
}

/// Accumulates `key = value  # comment` lines; each comment ends with the
/// key's range from [`super::bounds::BOUNDS`] when it has one.
struct Out {
    text: String,
    comments: bool,
    /// Dotted prefix of the current table (`robot.`, `movers[i].`).
    table: String,
}

impl Out {
    fn line(&mut self, key: &str, value: String, comment: &str) {
        let entry = format!("{key} = {value}");
        if self.comments && !comment.is_empty() {
            let range = bound_of(&format!("{}{key}", self.table)).map(|b| format!("; {}", b.words()));
            // At least two spaces before the comment, also after a long value.
            let _ = writeln!(self.text, "{:<36}# {comment}{}", format!("{entry}  "), range.unwrap_or_default());
        } else {
            let _ = writeln!(self.text, "{entry}");
        }
    }

    fn comment(&mut self, text: &str) {
        let _ = writeln!(self.text, "# {text}");
    }

    fn header(&mut self, header: &str) {
        let name = header.trim_matches(|c| c == '[' || c == ']');
        self.table = if header.starts_with("[[") { format!("{name}[i].") } else { format!("{name}.") };
        let _ = writeln!(self.text, "\n{header}");
    }
}

/// The `[robot]` motion keys (SPEC §13): written only when not the seed
/// mode's (which keeps its canonical rendering and hash); `--show` names
/// the defaults in comments and prints the effective lookahead.
fn render_motion(o: &mut Out, s: &Scenario, comments: bool) {
    let (m, d) = (&s.motion, &super::DEFAULTS.motion);
    let pursuit = m.model == super::MotionKind::TurnWhileTravel;
    if m.model != d.model {
        o.line("motion", string(m.model.as_str()), "\"turn_and_travel\" | \"turn_while_travel\"");
    } else if comments {
        o.comment("motion = \"turn_and_travel\" (or \"turn_while_travel\": pure pursuit, exact arcs)");
    }
    match m.lookahead {
        Some(l) => o.line("lookahead", float(l), "pure-pursuit lookahead L, cells"),
        None if comments => {
            let effective = float(m.lookahead_for(s.planner.range));
            o.comment(&format!("lookahead = {effective} (pure-pursuit lookahead L, cells; default λ/2)"));
        }
        None => {}
    }
    if pursuit || m.control_hz != d.control_hz {
        o.line("control_hz", float(m.control_hz), "control steps per simulated second");
    }
    let keys = [
        ("turn_sigma", m.turn_sigma, d.turn_sigma, "turn noise, rad per rad turned"),
        ("travel_sigma", m.travel_sigma, d.travel_sigma, "speed noise, fraction"),
        ("heading_drift", m.heading_drift, d.heading_drift, "heading drift, rad per cell driven"),
        ("waypoint_tolerance", m.waypoint_tolerance, d.waypoint_tolerance, "control point reached within, cells"),
    ];
    for (key, value, default, comment) in keys {
        if value != default {
            o.line(key, float(value), comment);
        } else if comments {
            o.comment(&format!("{key} = {} ({comment})", float(default)));
        }
    }
}

/// See [`Scenario::to_toml`] (`comments = true`) and [`Scenario::canonical_toml`].
pub(super) fn render(s: &Scenario, comments: bool) -> String {
    render_with_map(s, &s.map, comments)
}

/// [`render`] with `map` as the `map` key's value.
pub(super) fn render_with_map(s: &Scenario, map: &str, comments: bool) -> String {
    let mut o = Out { text: String::new(), comments, table: String::new() };
    if comments {
        o.text.push_str("# indoorsim scenario, every default filled in (units: cells, cells/s, rad/s, seconds)\n");
    }
    o.line("name", string(&s.name), "short name");
    o.line("description", string(&s.description), "one line");
    o.line("map", string(map), "relative to this file");
    o.line("start", point(s.start), "x (column), y (row), cells");
    o.line("goal", point(s.goal), "x (column), y (row), cells");
    o.line("goal_tolerance", float(s.goal_tolerance), "cells");
    // Every value a preset gave is written out below as well; the key keeps
    // the name for readers (and is absent in the seed mode, whose canonical
    // rendering and hash stay as they were).
    if s.preset != super::Preset::Seed {
        o.line("preset", string(s.preset.name()), "defaults of the keys the file leaves unset");
    }

    o.header("[robot]");
    o.line("radius", float(s.robot.radius), "footprint disc, cells (0 = point robot)");
    o.line("speed", float(s.robot.speed), "linear speed v, cells/s");
    o.line("angular_speed", float(s.robot.angular_speed), "turning in place ω, rad/s");
    o.line("track_width", float(s.robot.track_width), "W, cells");
    render_motion(&mut o, s, comments);

    o.header("[sensor]");
    o.line("model", string(s.sensor.model.as_str()), "\"beams\" | \"bins\"");
    o.line("max_range", float(s.sensor.max_range), "cells");
    o.line("sense_every", float(s.sensor.sense_every), "cells of travel between extra scans; 0 = off");
    // Off in the seed mode, which keeps its canonical rendering (and hash).
    match s.sensor.rate_hz {
        Some(rate) => o.line("rate_hz", float(rate), "scans per simulated second while moving"),
        None if comments => o.comment("rate_hz = off (scans per simulated second while moving; > 0 to set)"),
        None => {}
    }
    let noise = [
        ("range_sigma", s.sensor.range_sigma, "range noise, standard deviation in cells"),
        ("dropout", s.sensor.dropout, "probability that a reading is lost"),
        ("false_hit", s.sensor.false_hit, "probability of a spurious nearer return"),
    ];
    for (key, value, comment) in noise {
        if value != 0.0 {
            o.line(key, float(value), comment);
        } else if comments {
            o.comment(&format!("{key} = 0.0 ({comment}; 0 = off)"));
        }
    }

    o.header("[planner]");
    o.line("range", float(s.planner.range), "λ, cells");
    o.line("goal_bias", float(s.planner.goal_bias), "probability of sampling the goal");
    o.line("max_samples", s.planner.max_samples.to_string(), "sample budget per planner call");
    o.line(
        "refine_samples",
        s.planner.refine_samples.to_string(),
        "RRT* / RRT-Dynamic samples after the first solution",
    );
    // Off by default: the canonical rendering (and so the hash) of a
    // scenario without the cap is what it was before the key existed.
    match s.planner.max_time_s {
        Some(t) => o.line("max_time_s", float(t), "wall-clock cap per planner call, s"),
        None if comments => o.comment("max_time_s = off (wall-clock cap per planner call, s; > 0 to set)"),
        None => {}
    }
    // The seed mode's values render as comments only, so its canonical
    // rendering (and hash) is what it was before the keys existed.
    let unknown_comment = "unknown cells of a log-odds map: \"free\" | \"blocked\"";
    match s.planner.unknown {
        UnknownCells::Blocked => o.line("unknown", string("blocked"), unknown_comment),
        UnknownCells::Free if comments => o.comment(&format!("unknown = \"free\" ({unknown_comment})")),
        UnknownCells::Free => {}
    }

    o.header("[limits]");
    o.line("max_steps", s.limits.max_steps.to_string(), "motion commands");
    o.line("max_time_s", float(s.limits.max_time_s), "simulated seconds");

    for m in &s.movers {
        o.header("[[movers]]");
        match m.shape {
            MoverShape::Disc { radius } => {
                o.line("shape", string("disc"), "\"disc\" | \"box\"");
                o.line("radius", float(radius), "cells");
            }
            MoverShape::Box { half_width, half_height } => {
                o.line("shape", string("box"), "\"disc\" | \"box\"");
                o.line("half_width", float(half_width), "cells");
                o.line("half_height", float(half_height), "cells");
            }
        }
        o.line("speed", float(m.speed), "cells/s");
        let path: Vec<String> = m.path.iter().map(|p| point(*p)).collect();
        o.line("path", format!("[{}]", path.join(", ")), "waypoints, cells");
        o.line("mode", string(m.mode.as_str()), "\"ping-pong\" | \"loop\"");
        o.line("phase", float(m.phase), "seconds of head start along the path");
    }
    // People only where there are any: a scenario without them renders
    // (and hashes) as before the table existed.
    for p in &s.people {
        o.header("[[people]]");
        o.line("radius", float(p.radius), "cells");
        match p.speed {
            DesiredSpeed::Fixed(v) => o.line("speed", float(v), "desired speed, cells/s, or \"random\""),
            DesiredSpeed::Random => o.line("speed", string("random"), "N(1.3, 0.26²) m/s clipped to [0.5, 2]"),
        }
        let path: Vec<String> = p.waypoints.iter().map(|q| point(*q)).collect();
        o.line("path", format!("[{}]", path.join(", ")), "waypoints, cells");
        o.line("mode", string(p.mode.as_str()), "\"loop\" | \"ping-pong\" | \"vanish\"");
        o.line("ignores_robot", p.ignores_robot.to_string(), "walks as if the robot were not there");
    }
    // Flows likewise only where there are any.
    for f in &s.flows {
        o.header("[[flows]]");
        o.line("rate_per_min", float(f.rate_per_min), "mean spawns per minute (Poisson)");
        let area = |a: &indoorsim_core::people::Area| {
            format!("[{}, {}, {}, {}]", float(a.min.x), float(a.min.y), float(a.max.x), float(a.max.y))
        };
        o.line("spawn", area(&f.spawn), "[x_min, y_min, x_max, y_max], cells");
        o.line("destination", area(&f.destination), "[x_min, y_min, x_max, y_max], cells; vanish there");
        o.line("radius", float(f.radius), "cells");
        match f.speed {
            DesiredSpeed::Fixed(v) => o.line("speed", float(v), "desired speed, cells/s, or \"random\""),
            DesiredSpeed::Random => o.line("speed", string("random"), "N(1.3, 0.26²) m/s clipped to [0.5, 2]"),
        }
        o.line("ignores_robot", f.ignores_robot.to_string(), "walks as if the robot were not there");
        o.line("phase", float(f.phase_s), "seconds the flow has run at the start");
    }
    let model_comment = "what scans teach the local map: \"hits\" | \"log_odds\"";
    match s.local_map.model {
        LocalMapKind::LogOdds => {
            o.header("[local_map]");
            o.line("model", string(LocalMapKind::LogOdds.as_str()), model_comment);
        }
        LocalMapKind::Hits if comments => {
            o.text.push_str("\n# [local_map]\n");
            o.comment(&format!("model = \"hits\" ({model_comment})"));
        }
        LocalMapKind::Hits => {}
    }
    o.text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn string_escapes_round_trip_through_toml() {
        for s in ["plain", "quote \" and \\ backslash", "tab\tand\u{1}", "ünïcödé λ"] {
            let doc = format!("v = {}", string(s));
            let table: toml::Table = toml::from_str(&doc).unwrap();
            assert_eq!(table["v"].as_str(), Some(s), "{doc}");
        }
    }

    #[test]
    fn comments_stay_apart_from_long_values() {
        let mut out = Out { text: String::new(), comments: true, table: String::new() };
        out.line("short", "1".into(), "unit");
        out.line("description", string(&"x".repeat(40)), "one line");
        let lines: Vec<&str> = out.text.lines().collect();
        assert_eq!(lines[0].find('#'), Some(36));
        assert!(lines[1].ends_with(&format!("{}  # one line", string(&"x".repeat(40)))), "{}", lines[1]);
    }

    #[test]
    fn issue_13_comments_end_with_the_range_of_the_key() {
        let mut out = Out { text: String::new(), comments: true, table: String::new() };
        out.header("[robot]");
        out.line("speed", "20.0".into(), "cells/s");
        out.header("[[movers]]");
        out.line("speed", "12.0".into(), "cells/s");
        let lines: Vec<&str> = out.text.lines().filter(|l| l.contains('#')).collect();
        assert!(lines[0].ends_with("# cells/s; in [0.001, 1e6]"), "{}", lines[0]);
        assert!(lines[1].ends_with("# cells/s; in [0, 1e6]"), "{}", lines[1]);
    }

    #[test]
    fn float_renders_valid_toml_for_extremes() {
        for v in [0.0, -0.0, std::f64::consts::FRAC_PI_2, 0.05, 1e-7, 1e300, 123456789.125, f64::MIN_POSITIVE, f64::MAX]
        {
            let doc = format!("v = {}", float(v));
            let table: toml::Table = toml::from_str(&doc).unwrap();
            assert_eq!(table["v"].as_float(), Some(v), "{doc}");
        }
    }
}
