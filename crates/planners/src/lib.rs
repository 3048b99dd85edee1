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
//! The grid planners (`a-star`, `theta-star`, `d-star-lite`) share the
//! graph, costs and route rule of `grid_search.rs` and read cells only
//! through the checker's [`collision::GridCells`] view.
//!
//! ```
//! use indoorsim_planners::PlannerConfig;
//! let mut config = PlannerConfig::new("rrt-star").unwrap();
//! config.set("refine_samples", "0").unwrap();
//! let planner = config.build();
//! assert_eq!(planner.info().params[1].value, "0");
//! ```

mod a_star;
mod bit_star;
pub mod collision;
mod d_star_lite;
mod grid_search;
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
mod theta_star;
mod tree;

pub use a_star::AStar;
pub use bit_star::BitStar;
pub use d_star_lite::{DStarLite, Repair};
pub use informed_rrt_star::InformedRrtStar;
pub use params::{
    BitStarParams, GridParams, InformedRrtStarParams, ParamDoc, Params, RrtConnectParams, RrtDynamicParams, RrtParams,
    RrtStarParams,
};
pub use planner::{
    Bounds, Budget, MotionLimits, Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, TreeSnapshot,
    route_length,
};
pub use registry::{
    PlannerConfig, PlannerParams, all_planner_names, by_name, grid_planner_names, informed_planner_names,
    planner_names, variant_names,
};
pub use rrt::Rrt;
pub use rrt_connect::RrtConnect;
pub use rrt_dynamic::RrtDynamic;
pub use rrt_star::RrtStar;
pub use shortcut::Shortcut;
pub use theta_star::ThetaStar;
