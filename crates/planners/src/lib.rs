//! Sampling-based planners of indoorsim (RRT family) and the collision
//! checking they plan with. Planners never read map cells directly.
//!
//! Planners are built from typed parameters: [`PlannerConfig::new`] takes a
//! registry name (`rrt-star`, `rrt+shortcut`, …) with the defaults of its
//! parameter struct ([`RrtParams`], [`RrtStarParams`], …; serde, unknown
//! fields refused), [`PlannerConfig::set`] parses a `KEY=VALUE` override
//! once, and [`PlannerConfig::build`] makes a fresh planner, e.g. one per
//! mission. Each struct's descriptor table ([`Params::SPECS`]: name, range,
//! unit, doc) drives its validation, its parsing and the listing
//! `indoorsim planners --show` prints.
//!
//! The RRT variants share one skeleton (`grow.rs`: `extend`, one iteration,
//! the route and the end of a call); RRT\* adds `choose_parent` and `rewire`
//! (`rrt_star.rs`), which RRT-Dynamic reuses with arrival times as costs.
//!
//! ```
//! use indoorsim_planners::PlannerConfig;
//! let mut config = PlannerConfig::new("rrt-star").unwrap();
//! config.set("refine_samples", "0").unwrap();
//! let planner = config.build();
//! assert_eq!(planner.info().params[1].value, "0");
//! ```

pub mod collision;

mod grow;
mod informed_rrt_star;
mod nearest;
pub mod params;
mod planner;
mod registry;
mod rrt;
mod rrt_connect;
mod rrt_dynamic;
mod rrt_star;
mod shortcut;
mod steer;
#[cfg(test)]
mod test_support;
mod tree;

pub use informed_rrt_star::InformedRrtStar;
pub use params::{ParamDoc, Params, RrtConnectParams, RrtDynamicParams, RrtParams, RrtStarParams};
pub use planner::{
    Bounds, Budget, MotionLimits, Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, TreeSnapshot,
    route_length,
};
pub use registry::{PlannerConfig, PlannerParams, all_planner_names, by_name, planner_names, variant_names};
pub use rrt::Rrt;
pub use rrt_connect::RrtConnect;
pub use rrt_dynamic::RrtDynamic;
pub use rrt_star::RrtStar;
pub use shortcut::Shortcut;
