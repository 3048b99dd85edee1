//! Planners by kebab-case name, as the CLI, scenarios and Python name them.

use crate::planner::{PlanError, Planner};
use crate::{Rrt, RrtConnect, RrtDynamic, RrtStar};

/// The names [`by_name`] accepts, in the order the source study lists them.
///
/// ```
/// assert_eq!(indoorsim_planners::planner_names(), ["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]);
/// ```
pub fn planner_names() -> &'static [&'static str] {
    &["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]
}

/// A planner with default parameters by name (`rrt`, `rrt-star`,
/// `rrt-dynamic`, `rrt-connect`).
///
/// ```
/// use indoorsim_planners::{PlanError, by_name};
/// let mut planner = by_name("rrt-star").unwrap();
/// planner.set_param("goal_bias", "0.1").unwrap();
/// assert_eq!(planner.name(), "rrt-star");
/// assert!(matches!(by_name("prm"), Err(PlanError::UnknownPlanner { .. })));
/// ```
pub fn by_name(name: &str) -> Result<Box<dyn Planner>, PlanError> {
    Ok(match name {
        "rrt" => Box::new(Rrt::default()),
        "rrt-star" => Box::new(RrtStar::default()),
        "rrt-dynamic" => Box::new(RrtDynamic::default()),
        "rrt-connect" => Box::new(RrtConnect::default()),
        _ => return Err(PlanError::UnknownPlanner { name: name.into(), known: planner_names().join(", ") }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_builds_a_planner_of_that_name() {
        for &name in planner_names() {
            let planner = by_name(name).unwrap();
            assert_eq!(planner.name(), name);
            assert_eq!(planner.info().name, name);
        }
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
    }
}
