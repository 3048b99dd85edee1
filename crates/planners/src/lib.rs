//! Sampling-based planners of indoorsim (RRT family) and the collision
//! checking they plan with. Planners never read map cells directly.

pub mod collision;

mod grow;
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
