//! Checks of a resolved scenario against its loaded map (start and goal
//! free for the footprint, waypoints inside the map) and non-fatal warnings.

use indoorsim_core::{Compact, Occupancy, Point, Real};

use super::Scenario;
use crate::error::ScenarioError;

/// Cells nearer than this are resolved by 1° beams (`1 / tan 1°` ≈ 57.3,
/// SPEC §12); a static scenario with `λ + r` above it gets
/// [`ScenarioWarning::BeamGap`] (a point robot: [`ScenarioWarning::PointRobot`]).
pub use indoorsim_core::sensor::BEAM_RESOLVED_RANGE;

/// A non-fatal remark about a scenario, for the CLI to print.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ScenarioWarning {
    /// A static scenario whose `planner.range + robot.radius` exceeds
    /// [`BEAM_RESOLVED_RANGE`]: 1° beams may miss a thin obstacle that far
    /// away, so a route edge may cross one unseen and collisions are possible.
    BeamGap {
        /// The scenario's file name for messages.
        file: String,
        /// `planner.range + robot.radius`, cells.
        reach: Real,
    },
    /// A static scenario with a point robot (`robot.radius = 0`): a route may
    /// graze the corner of a seen obstacle into a cell that the obstacle
    /// hides from every beam (unseen cells are free on the local map), so
    /// collisions are possible whatever `λ` is. Any radius > 0 puts an
    /// inflated margin around seen corners, which is how the built-in
    /// static scenarios stay collision-free.
    PointRobot {
        /// The scenario's file name for messages.
        file: String,
    },
}

impl std::fmt::Display for ScenarioWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScenarioWarning::BeamGap { file, reach } => write!(
                f,
                "scenario {file}: planner.range + robot.radius = {reach} cells exceeds {BEAM_RESOLVED_RANGE}; \
                 1° beams may miss thin obstacles that far away, so collisions are possible"
            ),
            ScenarioWarning::PointRobot { file } => write!(
                f,
                "scenario {file}: robot.radius = 0; a point robot can graze a seen corner into a cell that \
                 corner hides from the sensor, so collisions are possible (give the robot a radius > 0)"
            ),
        }
    }
}

/// The diagonal of `map`, cells: the largest robot radius accepted on it
/// (a larger disc cannot be placed anywhere).
pub(crate) fn map_diagonal<O: Occupancy + ?Sized>(map: &O) -> Real {
    (map.width() as Real).hypot(map.height() as Real)
}

/// Whether a disc of radius `r` centred at `p` touches a blocked cell of
/// `map` or any cell outside it (cells are closed unit squares, so touching
/// counts; `r = 0` is a point).
///
/// The outside is the closed complement of the open rectangle
/// `(0, W) × (0, H)`, so it is touched exactly when the disc reaches a map
/// edge; otherwise only the cells under the disc's bounding box — all inside
/// the map — are tested. The work is at most the map's cells whatever `r`.
pub(crate) fn footprint_blocked<O: Occupancy + ?Sized>(map: &O, p: Point, r: Real) -> bool {
    let (w, h) = (map.width() as Real, map.height() as Real);
    if !(p.x - r > 0.0 && p.x + r < w && p.y - r > 0.0 && p.y + r < h) {
        return true;
    }
    // Inside the edges, so every index below is in 0..W and 0..H.
    // A cell `[c, c + 1]` can touch the disc when `c + 1 >= x − r` and `c <= x + r`.
    let span =
        |lo: Real, hi: Real, len: usize| ((lo.ceil() as i64 - 1).max(0), (hi.floor() as i64).min(len as i64 - 1));
    let (c0, c1) = span(p.x - r, p.x + r, map.width());
    let (r0, r1) = span(p.y - r, p.y + r, map.height());
    for row in r0..=r1 {
        for col in c0..=c1 {
            let dx = (col as Real - p.x).max(p.x - (col + 1) as Real).max(0.0);
            let dy = (row as Real - p.y).max(p.y - (row + 1) as Real).max(0.0);
            if dx * dx + dy * dy <= r * r && map.is_blocked_or_outside(col, row) {
                return true;
            }
        }
    }
    false
}

impl Scenario {
    /// Checks the scenario against its loaded global map (SPEC §12: blocked
    /// or outside is bad input): the start and the goal must lie inside the
    /// map and the robot's footprint there must not touch an occupied cell or
    /// the map's edge; every mover waypoint must lie inside the map.
    ///
    /// ```
    /// use indoorsim_core::OccupancyGrid;
    /// use indoorsim_sim::ScenarioFile;
    /// let map = OccupancyGrid::from_ascii("......\n..#...\n......").unwrap();
    /// let ok = ScenarioFile::parse("map = \"m.png\"\nstart = [0.5, 0.5]\ngoal = [5.5, 2.5]", "m.toml").unwrap();
    /// assert!(ok.resolve(None).unwrap().check_placement(&map).is_ok());
    /// let bad = ScenarioFile::parse("map = \"m.png\"\nstart = [0.5, 0.5]\ngoal = [2.5, 1.5]", "m.toml").unwrap();
    /// let err = bad.resolve(None).unwrap().check_placement(&map).unwrap_err();
    /// assert_eq!(err.to_string(), "scenario m.toml line 3: goal (2.5, 1.5) is blocked (footprint radius 0)");
    /// ```
    pub fn check_placement<O: Occupancy + ?Sized>(&self, map: &O) -> Result<(), ScenarioError> {
        let (w, h) = (map.width(), map.height());
        let diagonal = map_diagonal(map);
        if self.robot.radius > diagonal {
            return Err(ScenarioError::Invalid {
                file: self.file.clone(),
                line: self.lines.radius,
                field: "robot.radius".into(),
                expected: format!("<= the map's diagonal ({} cells)", Compact(diagonal)),
                value: Compact(self.robot.radius).to_string(),
            });
        }
        let placement = |field: String, line: Option<usize>, p: Point, reason: String| ScenarioError::Placement {
            file: self.file.clone(),
            line,
            field,
            x: p.x,
            y: p.y,
            reason,
        };
        for (field, p, line) in [("start", self.start, self.lines.start), ("goal", self.goal, self.lines.goal)] {
            if !map.contains_point(p) {
                return Err(placement(field.into(), line, p, format!("is outside the {w}x{h} map")));
            }
            if footprint_blocked(map, p, self.robot.radius) {
                return Err(placement(
                    field.into(),
                    line,
                    p,
                    format!("is blocked (footprint radius {})", Compact(self.robot.radius)),
                ));
            }
        }
        for (i, mover) in self.movers.iter().enumerate() {
            for (j, p) in mover.path.iter().enumerate() {
                if !map.contains_point(*p) {
                    let line = self.lines.movers.get(i).copied().flatten();
                    return Err(placement(
                        format!("movers[{i}].path[{j}]"),
                        line,
                        *p,
                        format!("is outside the {w}x{h} map"),
                    ));
                }
            }
        }
        // A flow's rectangles lie inside the map (both corners).
        for (i, flow) in self.flows.iter().enumerate() {
            for (name, area) in [("spawn", &flow.spawn), ("destination", &flow.destination)] {
                for p in [area.min, area.max] {
                    if !(p.x <= w as Real && p.y <= h as Real) {
                        let reason = format!("is outside the {w}x{h} map");
                        return Err(placement(format!("flows[{i}].{name}"), None, p, reason));
                    }
                }
            }
        }
        Ok(())
    }

    /// Non-fatal remarks about static scenarios (no movers): `λ + r > 57`
    /// (SPEC §12: not guaranteed collision-free) or a point robot.
    ///
    /// ```
    /// use indoorsim_sim::{ScenarioFile, ScenarioWarning};
    /// let text = "map = \"m.png\"\nstart = [1, 1]\ngoal = [9, 9]\n[robot]\nradius = 1.0\n[planner]\nrange = 60.0";
    /// let s = ScenarioFile::parse(text, "m.toml").unwrap().resolve(None).unwrap();
    /// assert!(matches!(s.warnings()[..], [ScenarioWarning::BeamGap { .. }]));
    /// let point = text.replace("radius = 1.0", "radius = 0.0").replace("60.0", "50.0");
    /// let s = ScenarioFile::parse(&point, "m.toml").unwrap().resolve(None).unwrap();
    /// assert!(matches!(s.warnings()[..], [ScenarioWarning::PointRobot { .. }]));
    /// ```
    pub fn warnings(&self) -> Vec<ScenarioWarning> {
        let mut out = Vec::new();
        if !self.movers.is_empty() {
            return out;
        }
        let reach = self.planner.range + self.robot.radius;
        if reach > BEAM_RESOLVED_RANGE {
            out.push(ScenarioWarning::BeamGap { file: self.file.clone(), reach });
        }
        if self.robot.radius == 0.0 {
            out.push(ScenarioWarning::PointRobot { file: self.file.clone() });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use indoorsim_core::OccupancyGrid;
    use proptest::prelude::*;

    /// Brute-force reference: sample the disc boundary and interior densely
    /// and see whether any sample lies in (or on) a blocked/outside square.
    fn reference_blocked(map: &OccupancyGrid, p: Point, r: Real) -> bool {
        let steps = 2000;
        let mut pts = vec![p];
        for i in 0..steps {
            let a = i as Real / steps as Real * std::f64::consts::TAU;
            for k in 1..=8 {
                let rr = r * k as Real / 8.0;
                pts.push(Point::new(p.x + rr * a.cos(), p.y + rr * a.sin()));
            }
        }
        pts.iter().any(|q| {
            // A point on a cell boundary touches every square it lies on.
            let cols = [q.x.floor() as i64, (q.x.ceil() as i64) - 1];
            let rows = [q.y.floor() as i64, (q.y.ceil() as i64) - 1];
            cols.iter().any(|&c| rows.iter().any(|&rw| map.is_blocked_or_outside(c, rw)))
        })
    }

    #[test]
    fn footprint_blocked_point_on_a_wall_corner_touches_it() {
        let map = OccupancyGrid::from_ascii(".....\n.....\n..#..\n.....\n.....").unwrap();
        assert!(footprint_blocked(&map, Point::new(2.0, 2.0), 0.0));
        assert!(footprint_blocked(&map, Point::new(3.0, 3.0), 0.0));
        assert!(footprint_blocked(&map, Point::new(2.5, 3.0), 0.0));
        assert!(!footprint_blocked(&map, Point::new(1.5, 1.5), 0.0));
        // Distance from (1.5, 1.5) to the square [2,3]² is √0.5 ≈ 0.707.
        assert!(!footprint_blocked(&map, Point::new(1.5, 1.5), 0.7));
        assert!(footprint_blocked(&map, Point::new(1.5, 1.5), 0.71));
    }

    #[test]
    fn footprint_blocked_map_edge_counts() {
        let map = OccupancyGrid::new_free(4, 4);
        assert!(footprint_blocked(&map, Point::new(0.0, 2.0), 0.0));
        assert!(footprint_blocked(&map, Point::new(0.5, 2.0), 0.5));
        assert!(!footprint_blocked(&map, Point::new(0.6, 2.0), 0.5));
    }

    proptest! {
        #[test]
        fn footprint_blocked_agrees_with_sampling_away_from_the_boundary(
            x in 0.0f64..8.0, y in 0.0f64..6.0, r in 0.0f64..2.5, seed in 0u64..1000,
        ) {
            let mut cells = vec![0u8; 8 * 6];
            let mut s = seed;
            for c in cells.iter_mut() {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                *c = u8::from((s >> 60) < 3);
            }
            let map = OccupancyGrid::from_cells(8, 6, cells).unwrap();
            let p = Point::new(x, y);
            let exact = footprint_blocked(&map, p, r);
            // Sampling can only under-report, and only near a tangency: compare
            // against slightly shrunk and grown discs (0.05 cell margin).
            if exact {
                prop_assert!(reference_blocked(&map, p, r + 0.05));
            } else {
                prop_assert!(!reference_blocked(&map, p, (r - 0.05).max(0.0)));
            }
        }
    }
}
