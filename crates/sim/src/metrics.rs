//! The per-run record, [`RunMetrics`] (SPEC §7, §12 "Metrics").
//!
//! One flat record per mission. Its field names and their order are the
//! public JSON Lines and Python keys, so they never change silently; units
//! are in the names where they are not cells (`_s` seconds, `_rad` radians,
//! `_m` metres). Statistics over many records live in [`crate::summary`].

pub use indoorsim_core::CollisionKind;
use serde::{Deserialize, Serialize};

/// How a mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The robot reached the goal (within the tolerance).
    Reached,
    /// A planner call failed (budget exhausted, start or goal blocked).
    PlannerFailed,
    /// The robot's footprint touched a static obstacle or a mover.
    Collision,
    /// More motion commands than allowed, or the simulated-time cap.
    StepLimit,
}

impl RunStatus {
    /// The name used in JSON and tables (`reached`, `planner_failed`, …).
    ///
    /// ```
    /// use indoorsim_sim::RunStatus;
    /// assert_eq!(RunStatus::PlannerFailed.as_str(), "planner_failed");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Reached => "reached",
            RunStatus::PlannerFailed => "planner_failed",
            RunStatus::Collision => "collision",
            RunStatus::StepLimit => "step_limit",
        }
    }

    /// Whether the run counts as a success (only [`RunStatus::Reached`]).
    pub fn is_success(self) -> bool {
        self == RunStatus::Reached
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The metrics of one mission: one flat record, serialised with exactly
/// these keys in this order (see [`RunMetrics::KEYS`]).
///
/// `distance_m` is present only when the map has a resolution (it is skipped,
/// not `null`, otherwise); `collision_with` and `optimality_ratio` are `null`
/// when not applicable or unknown.
///
/// ```
/// use indoorsim_sim::{RunMetrics, RunStatus};
/// let mut m = RunMetrics::new("B", "rrt", 0, 7);
/// m.status = RunStatus::Reached;
/// let json = serde_json::to_string(&m).unwrap();
/// assert!(json.starts_with(r#"{"scenario":"B","planner":"rrt","run_index":0,"seed":7,"status":"reached""#));
/// assert!(!json.contains("distance_m"));
/// let back: RunMetrics = serde_json::from_str(&json).unwrap();
/// assert_eq!(back, m);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// Scenario name.
    pub scenario: String,
    /// Planner name (kebab-case, e.g. `rrt-star`).
    pub planner: String,
    /// The parameter-sweep variant's label, e.g. `rrt[range=25]`; only in
    /// sweeps (`--param PLANNER.KEY=V1,V2,…`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// The variant's full effective parameter set (name → value); only in
    /// sweeps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub params: Option<serde_json::Map<String, serde_json::Value>>,
    /// Index of the run within its benchmark (0-based).
    pub run_index: u64,
    /// The run's seed, `run_seed(base, run_index)`.
    pub seed: u64,
    /// How the mission ended.
    pub status: RunStatus,
    /// Planner calls, including a failing one (≥ 1 once the mission started).
    pub plans: u64,
    /// Route points reached, summed over all routes (each route's own start
    /// excluded, the goal included).
    pub control_points: u64,
    /// Distance travelled ÷ straight-line start–goal distance.
    pub distance_ratio: f64,
    /// Wall time spent inside planners, seconds.
    pub planning_time_s: f64,
    /// Number of collisions: 0 or 1 (a collision ends the mission).
    pub collisions: u64,
    /// What the robot hit, when it hit something.
    pub collision_with: Option<CollisionKind>,
    /// Distance travelled, cells.
    pub distance: f64,
    /// Distance travelled ÷ optimal any-angle path on the global map, when known.
    pub optimality_ratio: Option<f64>,
    /// Simulated mission time, seconds (from `v` and `ω`).
    pub mission_time_s: f64,
    /// Sum of absolute turn angles, radians.
    pub rotation_rad: f64,
    /// Tree vertices summed over all plans.
    pub tree_size: u64,
    /// Number of sensor sweeps.
    pub sensor_updates: u64,
    /// Wall time spent updating the local map and rebuilding checkers, seconds.
    pub map_update_time_s: f64,
    /// Wall time of the whole mission, seconds.
    pub wall_time_s: f64,
    /// Distance travelled, metres (only where the map has a resolution).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_m: Option<f64>,
    /// Smallest clearance of the disc over the driven path, cells (with path
    /// metrics on; see [`crate::path_metrics`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_min: Option<f64>,
    /// Mean clearance over the path's samples, cells (with path metrics on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_mean: Option<f64>,
    /// `rotation_rad ÷ distance`, radians per cell (with path metrics on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_irregularity: Option<f64>,
    /// Mid-segment stops: replans begun where a scan taken during a motion
    /// found the rest of the segment blocked (with sensing while moving,
    /// `[sensor] rate_hz`, SPEC §13; absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stops: Option<u64>,
    /// Smallest edge-to-edge distance between the robot and a person, cells
    /// (only in scenarios with people; `null` if no person was ever there).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub min_person_distance: Option<Option<f64>>,
    /// Simulated time with some person within personal space (1.2 m, or
    /// 24 cells without a resolution, edge to edge), s (only with people).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub personal_space_time_s: Option<f64>,
    /// Simulated time with some person within intimate space (0.45 m, or
    /// 9 cells), s (only with people).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intimate_space_time_s: Option<f64>,
    /// Smallest constant-velocity time to contact with a person, s (only
    /// with people; `null` if never on a collision course).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub min_time_to_collision_s: Option<Option<f64>>,
    /// `Σ|Δθ| ÷ distance` (= `rotation_rad ÷ distance`), radians per cell:
    /// how much the robot turned per cell driven. Only with
    /// `[robot] motion = "turn_while_travel"` (SPEC §13); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curvature_mean: Option<f64>,
}

/// A key that is present (even as `null`) deserialises to `Some`.
fn present<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Option<f64>>, D::Error> {
    Option::<f64>::deserialize(d).map(Some)
}

impl RunMetrics {
    /// Every key of the serialised record, in order. `variant` and `params`
    /// are omitted outside parameter sweeps, `distance_m` when the map has no
    /// resolution, the [`RunMetrics::PATH_KEYS`] when path metrics are off,
    /// `stops` without sensing while moving, the
    /// [`RunMetrics::SOCIAL_KEYS`] without people.
    pub const KEYS: [&'static str; 31] = [
        "scenario",
        "planner",
        "variant",
        "params",
        "run_index",
        "seed",
        "status",
        "plans",
        "control_points",
        "distance_ratio",
        "planning_time_s",
        "collisions",
        "collision_with",
        "distance",
        "optimality_ratio",
        "mission_time_s",
        "rotation_rad",
        "tree_size",
        "sensor_updates",
        "map_update_time_s",
        "wall_time_s",
        "distance_m",
        "clearance_min",
        "clearance_mean",
        "path_irregularity",
        "stops",
        "min_person_distance",
        "personal_space_time_s",
        "intimate_space_time_s",
        "min_time_to_collision_s",
        "curvature_mean",
    ];

    /// The social metrics' keys, present only in scenarios with people.
    pub const SOCIAL_KEYS: [&'static str; 4] =
        ["min_person_distance", "personal_space_time_s", "intimate_space_time_s", "min_time_to_collision_s"];

    /// The path metrics' keys, present only when a run measured them.
    pub const PATH_KEYS: [&'static str; 3] = ["clearance_min", "clearance_mean", "path_irregularity"];

    /// The keys that hold wall-clock measurements: the only ones allowed to
    /// differ between two runs with the same inputs and seed (mask them in
    /// golden files).
    pub const TIME_KEYS: [&'static str; 3] = ["planning_time_s", "map_update_time_s", "wall_time_s"];

    /// A record for the given run with every counter zero, status
    /// `planner_failed` (nothing has happened yet) and optional fields empty;
    /// the mission fills it in.
    ///
    /// ```
    /// use indoorsim_sim::{RunMetrics, RunStatus};
    /// let m = RunMetrics::new("A", "rrt-star", 3, 99);
    /// assert_eq!((m.run_index, m.seed, m.plans), (3, 99, 0));
    /// assert_eq!(m.status, RunStatus::PlannerFailed);
    /// ```
    pub fn new(scenario: impl Into<String>, planner: impl Into<String>, run_index: u64, seed: u64) -> Self {
        Self {
            scenario: scenario.into(),
            planner: planner.into(),
            variant: None,
            params: None,
            run_index,
            seed,
            status: RunStatus::PlannerFailed,
            plans: 0,
            control_points: 0,
            distance_ratio: 0.0,
            planning_time_s: 0.0,
            collisions: 0,
            collision_with: None,
            distance: 0.0,
            optimality_ratio: None,
            mission_time_s: 0.0,
            rotation_rad: 0.0,
            tree_size: 0,
            sensor_updates: 0,
            map_update_time_s: 0.0,
            wall_time_s: 0.0,
            distance_m: None,
            clearance_min: None,
            clearance_mean: None,
            path_irregularity: None,
            stops: None,
            min_person_distance: None,
            personal_space_time_s: None,
            intimate_space_time_s: None,
            min_time_to_collision_s: None,
            curvature_mean: None,
        }
    }

    /// What summaries, comparisons and charts group this run under: its
    /// sweep variant's label, else its planner name.
    pub fn group(&self) -> &str {
        self.variant.as_deref().unwrap_or(&self.planner)
    }

    /// The numeric metrics of this record, in key order, as
    /// `(key, value)`; `None` for an optional metric that is absent.
    /// Identifiers (`run_index`, `seed`) are not metrics and are left out.
    /// This is what [`crate::BenchSummary`] reduces.
    ///
    /// ```
    /// use indoorsim_sim::RunMetrics;
    /// let m = RunMetrics::new("A", "rrt", 0, 0);
    /// let keys: Vec<&str> = m.numeric_metrics().iter().map(|(k, _)| *k).collect();
    /// assert_eq!(keys[0], "plans");
    /// assert_eq!(*keys.last().unwrap(), "curvature_mean");
    /// ```
    pub fn numeric_metrics(&self) -> [(&'static str, Option<f64>); 23] {
        [
            ("plans", Some(self.plans as f64)),
            ("control_points", Some(self.control_points as f64)),
            ("distance_ratio", Some(self.distance_ratio)),
            ("planning_time_s", Some(self.planning_time_s)),
            ("collisions", Some(self.collisions as f64)),
            ("distance", Some(self.distance)),
            ("optimality_ratio", self.optimality_ratio),
            ("mission_time_s", Some(self.mission_time_s)),
            ("rotation_rad", Some(self.rotation_rad)),
            ("tree_size", Some(self.tree_size as f64)),
            ("sensor_updates", Some(self.sensor_updates as f64)),
            ("map_update_time_s", Some(self.map_update_time_s)),
            ("wall_time_s", Some(self.wall_time_s)),
            ("distance_m", self.distance_m),
            ("clearance_min", self.clearance_min),
            ("clearance_mean", self.clearance_mean),
            ("path_irregularity", self.path_irregularity),
            ("stops", self.stops.map(|n| n as f64)),
            ("min_person_distance", self.min_person_distance.flatten()),
            ("personal_space_time_s", self.personal_space_time_s),
            ("intimate_space_time_s", self.intimate_space_time_s),
            ("min_time_to_collision_s", self.min_time_to_collision_s.flatten()),
            ("curvature_mean", self.curvature_mean),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RunMetrics {
        RunMetrics {
            scenario: "A".into(),
            planner: "rrt-connect".into(),
            variant: Some("rrt-connect[range=25]".into()),
            params: Some(serde_json::from_str(r#"{"goal_bias":0.05,"range":25.0}"#).unwrap()),
            run_index: 4,
            seed: u64::MAX,
            status: RunStatus::Collision,
            plans: 3,
            control_points: 17,
            distance_ratio: 2.25,
            planning_time_s: 0.125,
            collisions: 1,
            collision_with: Some(CollisionKind::Mover),
            distance: 450.5,
            optimality_ratio: Some(1.5),
            mission_time_s: 30.0,
            rotation_rad: 6.5,
            tree_size: 1200,
            sensor_updates: 21,
            map_update_time_s: 0.01,
            wall_time_s: 0.5,
            distance_m: Some(22.525),
            clearance_min: Some(0.25),
            clearance_mean: Some(4.5),
            path_irregularity: Some(0.0144),
            stops: Some(2),
            min_person_distance: Some(Some(2.5)),
            personal_space_time_s: Some(1.25),
            intimate_space_time_s: Some(0.5),
            min_time_to_collision_s: Some(None),
            curvature_mean: Some(0.0125),
        }
    }

    fn keys_of(json: &str) -> Vec<String> {
        let value: serde_json::Value = serde_json::from_str(json).unwrap();
        // serde_json's Map keeps insertion order only with `preserve_order`;
        // read the keys off the text instead, in order of appearance.
        let obj = value.as_object().unwrap();
        let mut keys: Vec<(usize, String)> =
            obj.keys().map(|k| (json.find(&format!("\"{k}\":")).unwrap(), k.clone())).collect();
        keys.sort();
        keys.into_iter().map(|(_, k)| k).collect()
    }

    #[test]
    fn serialize_full_record_has_all_keys_in_order() {
        let json = serde_json::to_string(&sample()).unwrap();
        assert_eq!(keys_of(&json), RunMetrics::KEYS.to_vec());
        assert!(json.contains(r#""status":"collision""#));
        assert!(json.contains(r#""collision_with":"mover""#));
        assert!(json.contains(r#""seed":18446744073709551615"#));
    }

    #[test]
    fn serialize_without_resolution_or_path_metrics_skips_their_keys_but_keeps_nulls() {
        let mut m = sample();
        m.distance_m = None;
        (m.clearance_min, m.clearance_mean, m.path_irregularity) = (None, None, None);
        m.stops = None;
        m.curvature_mean = None;
        m.collision_with = None;
        m.optimality_ratio = None;
        (m.variant, m.params) = (None, None);
        let json = serde_json::to_string(&m).unwrap();
        let skipped = [
            "variant",
            "params",
            "distance_m",
            "clearance_min",
            "clearance_mean",
            "path_irregularity",
            "stops",
            "curvature_mean",
        ];
        let expected: Vec<&str> = RunMetrics::KEYS.iter().copied().filter(|k| !skipped.contains(k)).collect();
        assert_eq!(keys_of(&json), expected);
        assert!(json.contains(r#""collision_with":null"#));
        assert!(json.contains(r#""optimality_ratio":null"#));
    }

    #[test]
    fn deserialize_round_trips_and_tolerates_a_type_tag() {
        let m = sample();
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(serde_json::from_str::<RunMetrics>(&json).unwrap(), m);
        let tagged = json.replacen('{', r#"{"type":"run","#, 1);
        assert_eq!(serde_json::from_str::<RunMetrics>(&tagged).unwrap(), m);
        let mut no_m = m.clone();
        no_m.distance_m = None;
        let json = serde_json::to_string(&no_m).unwrap();
        assert_eq!(serde_json::from_str::<RunMetrics>(&json).unwrap(), no_m);
    }

    #[test]
    fn deserialize_unknown_status_is_an_error() {
        let json = serde_json::to_string(&sample()).unwrap().replace("\"collision\"", "\"crashed\"");
        assert!(serde_json::from_str::<RunMetrics>(&json).is_err());
    }

    #[test]
    fn status_names_match_serde() {
        for status in [RunStatus::Reached, RunStatus::PlannerFailed, RunStatus::Collision, RunStatus::StepLimit] {
            assert_eq!(serde_json::to_string(&status).unwrap(), format!("\"{}\"", status.as_str()));
            assert_eq!(status.is_success(), status == RunStatus::Reached);
        }
    }

    #[test]
    fn numeric_metrics_names_are_record_keys_in_order() {
        let m = sample();
        let names: Vec<&str> = m.numeric_metrics().iter().map(|(k, _)| *k).collect();
        let in_keys: Vec<&str> = RunMetrics::KEYS.iter().copied().filter(|k| names.contains(k)).collect();
        assert_eq!(names, in_keys);
        let json: serde_json::Value = serde_json::to_value(&m).unwrap();
        for (key, value) in m.numeric_metrics() {
            assert_eq!(json[key].as_f64(), value, "{key}");
        }
    }
}
