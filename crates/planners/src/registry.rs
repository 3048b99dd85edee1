//! Planners by kebab-case name, as the CLI, scenarios and Python name them,
//! and [`PlannerConfig`]: a registry name plus its typed parameters, parsed
//! once at the edge and built into a planner as often as needed.

use indoorsim_core::Real;
use serde::Serialize;

use crate::params::{ParamDoc, Params};
use crate::planner::{PlanError, Planner};
use crate::{
    AStar, BitStar, BitStarParams, DStarLite, GridParams, InformedRrtStar, InformedRrtStarParams, Rrt, RrtConnect,
    RrtConnectParams, RrtDynamic, RrtDynamicParams, RrtParams, RrtStar, RrtStarParams, Shortcut, ThetaStar,
};

/// The algorithm behind a registry name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Algorithm {
    Rrt,
    RrtStar,
    RrtDynamic,
    RrtConnect,
    AStar,
    ThetaStar,
    DStarLite,
    InformedRrtStar,
    BitStar,
}

/// One registered name: its algorithm, and whether the route is shortcut.
#[derive(Debug)]
struct Entry {
    name: &'static str,
    algorithm: Algorithm,
    shortcut: bool,
}

/// Every registered name: the source study's four in its order (the
/// default benchmark set), then the named variants, the grid planners and
/// the informed sampling planners.
const ENTRIES: [Entry; 12] = [
    Entry { name: "rrt", algorithm: Algorithm::Rrt, shortcut: false },
    Entry { name: "rrt-star", algorithm: Algorithm::RrtStar, shortcut: false },
    Entry { name: "rrt-dynamic", algorithm: Algorithm::RrtDynamic, shortcut: false },
    Entry { name: "rrt-connect", algorithm: Algorithm::RrtConnect, shortcut: false },
    Entry { name: "rrt+shortcut", algorithm: Algorithm::Rrt, shortcut: true },
    Entry { name: "rrt-star+shortcut", algorithm: Algorithm::RrtStar, shortcut: true },
    Entry { name: "rrt-connect+shortcut", algorithm: Algorithm::RrtConnect, shortcut: true },
    Entry { name: "a-star", algorithm: Algorithm::AStar, shortcut: false },
    Entry { name: "theta-star", algorithm: Algorithm::ThetaStar, shortcut: false },
    Entry { name: "d-star-lite", algorithm: Algorithm::DStarLite, shortcut: false },
    Entry { name: "informed-rrt-star", algorithm: Algorithm::InformedRrtStar, shortcut: false },
    Entry { name: "bit-star", algorithm: Algorithm::BitStar, shortcut: false },
];

/// How many of [`ENTRIES`] are the source study's planners.
const PLANNERS: usize = 4;

/// Where the grid planners start in [`ENTRIES`] (after the variants).
const GRID: usize = 7;

/// Where the informed sampling planners start in [`ENTRIES`] (after the grid planners).
const INFORMED: usize = 10;

/// The names of [`ENTRIES`], in order.
const NAMES: [&str; ENTRIES.len()] = {
    let mut names = [""; ENTRIES.len()];
    let mut i = 0;
    while i < ENTRIES.len() {
        names[i] = ENTRIES[i].name;
        i += 1;
    }
    names
};

/// The source study's four planners, in the order it lists them: the
/// default benchmark set.
///
/// ```
/// assert_eq!(indoorsim_planners::planner_names(), ["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]);
/// ```
pub fn planner_names() -> &'static [&'static str] {
    &NAMES[..PLANNERS]
}

/// The named variants [`by_name`] also accepts, which are not benchmarked
/// unless asked for: `<inner>+shortcut` shortcuts the inner planner's route
/// (see [`Shortcut`]). RRT-Dynamic has no such variant: its timed edges
/// cannot be shortcut without re-timing them.
///
/// ```
/// assert_eq!(indoorsim_planners::variant_names(), ["rrt+shortcut", "rrt-star+shortcut", "rrt-connect+shortcut"]);
/// ```
pub fn variant_names() -> &'static [&'static str] {
    &NAMES[PLANNERS..GRID]
}

/// The grid planners [`by_name`] also accepts, which are not benchmarked
/// unless asked for: they plan on the checker's inflated cells
/// ([`crate::collision::GridCells`]), the classical baselines of the field.
///
/// ```
/// assert_eq!(indoorsim_planners::grid_planner_names(), ["a-star", "theta-star", "d-star-lite"]);
/// ```
pub fn grid_planner_names() -> &'static [&'static str] {
    &NAMES[GRID..INFORMED]
}

/// The informed sampling planners [`by_name`] also accepts, not benchmarked
/// unless asked for: Informed RRT* and BIT*, which sample only where a
/// shorter route can be once they have one, the sampling state of the art
/// the field compares with.
///
/// ```
/// assert_eq!(indoorsim_planners::informed_planner_names(), ["informed-rrt-star", "bit-star"]);
/// ```
pub fn informed_planner_names() -> &'static [&'static str] {
    &NAMES[INFORMED..]
}

/// Every name [`by_name`] accepts: [`planner_names`], [`variant_names`],
/// [`grid_planner_names`], then [`informed_planner_names`].
///
/// ```
/// let names: Vec<_> = indoorsim_planners::all_planner_names().collect();
/// assert_eq!(names.len(), 12);
/// assert!(names.contains(&"rrt-connect+shortcut"));
/// ```
pub fn all_planner_names() -> impl Iterator<Item = &'static str> {
    NAMES.iter().copied()
}

/// The registered name of the shortcut variant of the planner named
/// `inner`, if there is one.
pub(crate) fn shortcut_name(inner: &str) -> Option<&'static str> {
    let algorithm = ENTRIES.iter().find(|e| !e.shortcut && e.name == inner)?.algorithm;
    ENTRIES.iter().find(|e| e.shortcut && e.algorithm == algorithm).map(|e| e.name)
}

/// A planner with default parameters by name (see [`all_planner_names`]).
///
/// ```
/// use indoorsim_planners::{PlanError, by_name};
/// let planner = by_name("rrt-star").unwrap();
/// assert_eq!(planner.name(), "rrt-star");
/// assert_eq!(by_name("rrt+shortcut").unwrap().name(), "rrt+shortcut");
/// assert!(matches!(by_name("prm"), Err(PlanError::UnknownPlanner { .. })));
/// assert!(matches!(by_name("rrt-dynamic+shortcut"), Err(PlanError::UnknownPlanner { .. })));
/// ```
pub fn by_name(name: &str) -> Result<Box<dyn Planner>, PlanError> {
    Ok(PlannerConfig::new(name)?.build())
}

/// The typed parameters of one planner (the variants of a planner share
/// its parameters). Serialises as the parameter struct itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
#[non_exhaustive]
pub enum PlannerParams {
    /// RRT's.
    Rrt(RrtParams),
    /// RRT*'s.
    RrtStar(RrtStarParams),
    /// RRT-Dynamic's.
    RrtDynamic(RrtDynamicParams),
    /// RRT-Connect's.
    RrtConnect(RrtConnectParams),
    /// A*'s (none).
    AStar(GridParams),
    /// Theta*'s (none).
    ThetaStar(GridParams),
    /// D* Lite's (none).
    DStarLite(GridParams),
    /// Informed RRT*'s (RRT*'s set, its own refinement default).
    InformedRrtStar(InformedRrtStarParams),
    /// BIT*'s.
    BitStar(BitStarParams),
}

impl PlannerParams {
    fn defaults(algorithm: Algorithm) -> Self {
        match algorithm {
            Algorithm::Rrt => Self::Rrt(RrtParams::DEFAULT),
            Algorithm::RrtStar => Self::RrtStar(RrtStarParams::DEFAULT),
            Algorithm::RrtDynamic => Self::RrtDynamic(RrtDynamicParams::DEFAULT),
            Algorithm::RrtConnect => Self::RrtConnect(RrtConnectParams::default()),
            Algorithm::AStar => Self::AStar(GridParams::default()),
            Algorithm::ThetaStar => Self::ThetaStar(GridParams::default()),
            Algorithm::DStarLite => Self::DStarLite(GridParams::default()),
            Algorithm::InformedRrtStar => Self::InformedRrtStar(InformedRrtStarParams::DEFAULT),
            Algorithm::BitStar => Self::BitStar(BitStarParams::DEFAULT),
        }
    }

    /// Name, current value, default, range, unit and doc of every parameter.
    pub fn describe(&self) -> Vec<ParamDoc> {
        match self {
            Self::Rrt(p) => p.describe(),
            Self::RrtStar(p) | Self::RrtDynamic(p) => p.describe(),
            Self::RrtConnect(p) => p.describe(),
            Self::AStar(p) | Self::ThetaStar(p) | Self::DStarLite(p) => p.describe(),
            Self::InformedRrtStar(p) => p.describe(),
            Self::BitStar(p) => p.describe(),
        }
    }

    fn set_text(&mut self, planner: &str, name: &str, text: &str) -> Result<(), PlanError> {
        match self {
            Self::Rrt(p) => p.set_text(planner, name, text),
            Self::RrtStar(p) | Self::RrtDynamic(p) => p.set_text(planner, name, text),
            Self::RrtConnect(p) => p.set_text(planner, name, text),
            Self::AStar(p) | Self::ThetaStar(p) | Self::DStarLite(p) => p.set_text(planner, name, text),
            Self::InformedRrtStar(p) => p.set_text(planner, name, text),
            Self::BitStar(p) => p.set_text(planner, name, text),
        }
    }
}

/// A registered planner and its typed parameters: made from a registry
/// name ([`PlannerConfig::new`]), given `KEY=VALUE` overrides once at the
/// edge ([`PlannerConfig::set`]), then built into as many planners as
/// needed ([`PlannerConfig::build`], one per mission).
///
/// ```
/// use indoorsim_planners::{PlanError, PlannerConfig};
/// let mut config = PlannerConfig::new("rrt-star+shortcut").unwrap();
/// config.set("refine_samples", "0").unwrap();
/// assert_eq!(config.describe()[1].value, "0");
/// assert!(matches!(config.set("nope", "1"), Err(PlanError::UnknownParameter { .. })));
/// assert!(matches!(config.set("goal_bias", "2"), Err(PlanError::InvalidParameter { .. })));
/// assert_eq!(config.build().name(), "rrt-star+shortcut");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerConfig {
    /// The registry name (`rrt-star+shortcut`).
    name: &'static str,
    /// Its parameters, always valid.
    params: PlannerParams,
    #[serde(skip)]
    shortcut: bool,
}

impl PlannerConfig {
    /// The planner `name` (see [`all_planner_names`]) with its default
    /// parameters; `UnknownPlanner` for a name the registry lacks.
    pub fn new(name: &str) -> Result<Self, PlanError> {
        let entry = ENTRIES
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| PlanError::UnknownPlanner { name: name.into(), known: NAMES.join(", ") })?;
        Ok(Self { name: entry.name, params: PlannerParams::defaults(entry.algorithm), shortcut: entry.shortcut })
    }

    /// The registry name.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The typed parameters.
    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// Parses the override `key=value` (text, as `--param` gives it) into the
    /// typed parameter: `UnknownParameter` (naming this planner) for a key it
    /// lacks, `InvalidParameter` for a bad value. Unchanged on error.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), PlanError> {
        self.params.set_text(self.name, key, value)
    }

    /// [`PlannerConfig::set`] for each override, in order.
    pub fn with_overrides<K: AsRef<str>, V: AsRef<str>>(mut self, overrides: &[(K, V)]) -> Result<Self, PlanError> {
        for (key, value) in overrides {
            self.set(key.as_ref(), value.as_ref())?;
        }
        Ok(self)
    }

    /// Sets the goal bias of the planners that have one (every one but
    /// RRT-Connect, whose goal is a tree root, BIT\*, whose goal is a sample
    /// of every batch, and the grid planners, which do not sample);
    /// `InvalidParameter` outside
    /// `[0, 1]`, unchanged then.
    pub fn set_goal_bias(&mut self, goal_bias: Real) -> Result<(), PlanError> {
        let field = match &mut self.params {
            PlannerParams::Rrt(p) => &mut p.goal_bias,
            PlannerParams::RrtStar(p) | PlannerParams::RrtDynamic(p) => &mut p.goal_bias,
            PlannerParams::InformedRrtStar(p) => &mut p.goal_bias,
            PlannerParams::RrtConnect(_)
            | PlannerParams::BitStar(_)
            | PlannerParams::AStar(_)
            | PlannerParams::ThetaStar(_)
            | PlannerParams::DStarLite(_) => return Ok(()),
        };
        crate::params::ParamKind::Probability.check("goal_bias", crate::params::ParamValue::Real(goal_bias))?;
        *field = goal_bias;
        Ok(())
    }

    /// Sets the refinement samples of the source study's refining planners
    /// (RRT*, RRT-Dynamic and RRT*'s variant: the scenario key
    /// `planner.refine_samples`). The informed planners keep their own
    /// default ([`InformedRrtStarParams`], [`BitStarParams`]); only
    /// [`PlannerConfig::set`] changes theirs.
    pub fn set_refine_samples(&mut self, refine_samples: u64) {
        if let PlannerParams::RrtStar(p) | PlannerParams::RrtDynamic(p) = &mut self.params {
            p.refine_samples = refine_samples;
        }
    }

    /// Name, current value, default, range, unit and doc of every parameter
    /// (the listing of `indoorsim planners --show`).
    pub fn describe(&self) -> Vec<ParamDoc> {
        self.params.describe()
    }

    /// A fresh planner with these parameters.
    pub fn build(&self) -> Box<dyn Planner> {
        let inner: Box<dyn Planner> = match self.params {
            PlannerParams::Rrt(p) => Box::new(Rrt::with_params(p)),
            PlannerParams::RrtStar(p) => Box::new(RrtStar::with_params(p)),
            PlannerParams::RrtDynamic(p) => Box::new(RrtDynamic::with_params(p)),
            PlannerParams::RrtConnect(p) => Box::new(RrtConnect::with_params(p)),
            PlannerParams::AStar(p) => Box::new(AStar::with_params(p)),
            PlannerParams::ThetaStar(p) => Box::new(ThetaStar::with_params(p)),
            PlannerParams::DStarLite(p) => Box::new(DStarLite::with_params(p)),
            PlannerParams::InformedRrtStar(p) => Box::new(InformedRrtStar::with_params(p)),
            PlannerParams::BitStar(p) => Box::new(BitStar::with_params(p)),
        };
        if self.shortcut { Box::new(Shortcut::named(inner, self.name)) } else { inner }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_builds_a_planner_of_that_name() {
        for name in all_planner_names() {
            let planner = by_name(name).unwrap();
            assert_eq!(planner.name(), name);
            assert_eq!(planner.info().name, name);
            assert_eq!(PlannerConfig::new(name).unwrap().describe(), planner.info().params);
        }
    }

    #[test]
    fn unknown_planner_error_lists_the_variants() {
        let err = by_name("rrt-shortcut").unwrap_err().to_string();
        assert!(err.contains("rrt-connect, rrt+shortcut"), "{err}");
    }

    #[test]
    fn override_errors_name_the_planner() {
        let mut config = PlannerConfig::new("rrt-connect").unwrap();
        assert_eq!(
            config.set("goal_bias", "0.1"),
            Err(PlanError::UnknownParameter { planner: "rrt-connect".into(), name: "goal_bias".into() })
        );
        let config = PlannerConfig::new("rrt-dynamic").unwrap();
        assert!(
            matches!(config.with_overrides(&[("x", "1")]), Err(PlanError::UnknownParameter { ref planner, .. }) if planner == "rrt-dynamic")
        );
        let mut config = PlannerConfig::new("rrt-connect+shortcut").unwrap();
        assert!(
            matches!(config.set("goal_bias", "0.1"), Err(PlanError::UnknownParameter { ref planner, .. }) if planner == "rrt-connect+shortcut")
        );
    }

    #[test]
    fn shared_parameters_apply_only_where_they_exist() {
        let mut connect = PlannerConfig::new("rrt-connect").unwrap();
        connect.set_goal_bias(0.3).unwrap();
        connect.set_refine_samples(0);
        assert_eq!(connect, PlannerConfig::new("rrt-connect").unwrap());
        let mut rrt = PlannerConfig::new("rrt").unwrap();
        rrt.set_goal_bias(0.3).unwrap();
        rrt.set_refine_samples(0);
        assert_eq!(rrt.params(), &PlannerParams::Rrt(RrtParams { goal_bias: 0.3 }));
        assert!(matches!(rrt.set_goal_bias(1.5), Err(PlanError::InvalidParameter { .. })));
        let mut star = PlannerConfig::new("rrt-star+shortcut").unwrap();
        star.set_refine_samples(7);
        assert_eq!(
            star.params(),
            &PlannerParams::RrtStar(RrtStarParams { refine_samples: 7, ..RrtStarParams::DEFAULT })
        );
    }

    #[test]
    fn informed_planners_keep_their_own_refinement_default_under_the_scenario_key() {
        for name in ["informed-rrt-star", "bit-star"] {
            let mut config = PlannerConfig::new(name).unwrap();
            config.set_refine_samples(1_000);
            assert_eq!(config, PlannerConfig::new(name).unwrap(), "{name}");
            assert_eq!(config.describe().iter().find(|d| d.name == "refine_samples").unwrap().value, "5000");
            config.set("refine_samples", "7").unwrap();
            assert_eq!(config.describe().iter().find(|d| d.name == "refine_samples").unwrap().value, "7");
        }
        let mut bit = PlannerConfig::new("bit-star").unwrap();
        bit.set_goal_bias(0.5).unwrap();
        assert_eq!(bit, PlannerConfig::new("bit-star").unwrap());
    }

    #[test]
    fn shortcut_names_come_from_the_registry() {
        assert_eq!(shortcut_name("rrt-star"), Some("rrt-star+shortcut"));
        assert_eq!(shortcut_name("rrt-dynamic"), None);
        assert_eq!(shortcut_name("rrt+shortcut"), None);
    }
}
