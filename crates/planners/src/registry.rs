//! Planners by kebab-case name, as the CLI, scenarios and Python name them.

use crate::planner::{PlanError, Planner};
use crate::{Rrt, RrtConnect, RrtDynamic, RrtStar, Shortcut};

/// The source study's four planners, in the order it lists them: the
/// default benchmark set.
///
/// ```
/// assert_eq!(indoorsim_planners::planner_names(), ["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]);
/// ```
pub fn planner_names() -> &'static [&'static str] {
    &["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]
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
    &["rrt+shortcut", "rrt-star+shortcut", "rrt-connect+shortcut"]
}

/// Every name [`by_name`] accepts: [`planner_names`], then [`variant_names`].
///
/// ```
/// let names: Vec<_> = indoorsim_planners::all_planner_names().collect();
/// assert_eq!(names.len(), 7);
/// assert!(names.contains(&"rrt-connect+shortcut"));
/// ```
pub fn all_planner_names() -> impl Iterator<Item = &'static str> {
    planner_names().iter().chain(variant_names()).copied()
}

/// A planner with default parameters by name (see [`all_planner_names`]).
///
/// ```
/// use indoorsim_planners::{PlanError, by_name};
/// let mut planner = by_name("rrt-star").unwrap();
/// planner.set_param("goal_bias", "0.1").unwrap();
/// assert_eq!(planner.name(), "rrt-star");
/// assert_eq!(by_name("rrt+shortcut").unwrap().name(), "rrt+shortcut");
/// assert!(matches!(by_name("prm"), Err(PlanError::UnknownPlanner { .. })));
/// assert!(matches!(by_name("rrt-dynamic+shortcut"), Err(PlanError::UnknownPlanner { .. })));
/// ```
pub fn by_name(name: &str) -> Result<Box<dyn Planner>, PlanError> {
    Ok(match name {
        "rrt" => Box::new(Rrt::default()),
        "rrt-star" => Box::new(RrtStar::default()),
        "rrt-dynamic" => Box::new(RrtDynamic::default()),
        "rrt-connect" => Box::new(RrtConnect::default()),
        "rrt+shortcut" => Box::new(Shortcut::new(Box::new(Rrt::default()))?),
        "rrt-star+shortcut" => Box::new(Shortcut::new(Box::new(RrtStar::default()))?),
        "rrt-connect+shortcut" => Box::new(Shortcut::new(Box::new(RrtConnect::default()))?),
        _ => {
            let known: Vec<_> = all_planner_names().collect();
            return Err(PlanError::UnknownPlanner { name: name.into(), known: known.join(", ") });
        }
    })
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
        }
    }

    #[test]
    fn unknown_planner_error_lists_the_variants() {
        let err = by_name("rrt-shortcut").unwrap_err().to_string();
        assert!(err.contains("rrt-connect, rrt+shortcut"), "{err}");
    }

    #[test]
    fn set_param_errors_name_the_planner() {
        let mut planner = by_name("rrt-connect").unwrap();
        assert_eq!(
            planner.set_param("goal_bias", "0.1"),
            Err(PlanError::UnknownParameter { planner: "rrt-connect".into(), name: "goal_bias".into() })
        );
        let mut planner = by_name("rrt-dynamic").unwrap();
        assert!(
            matches!(planner.set_param("x", "1"), Err(PlanError::UnknownParameter { ref planner, .. }) if planner == "rrt-dynamic")
        );
        let mut planner = by_name("rrt-connect+shortcut").unwrap();
        assert!(
            matches!(planner.set_param("goal_bias", "0.1"), Err(PlanError::UnknownParameter { ref planner, .. }) if planner == "rrt-connect+shortcut")
        );
    }
}
