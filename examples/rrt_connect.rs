//! RRT-Connect on a small built-in floor plan: prints the route and the statistics.
//!
//! Run with `cargo run --example rrt_connect`.

use indoorsim_testkit::three_rooms;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    three_rooms::plan_and_print(&mut indoorsim_planners::RrtConnect::default())
}
