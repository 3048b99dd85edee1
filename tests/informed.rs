//! Issue 16: the informed planners on scenario A's far pair with the map
//! fully known (`plan`'s query), against the exact optimum (the visibility
//! graph of `optimal_path_length`) and against RRT\* at the same samples.

use indoorsim_core::Point;
use indoorsim_planners::PlannerConfig;
use indoorsim_sim::optimal_path_length;
use indoorsim_sim::query::PlanQuery;
use indoorsim_sim::run_seed;

/// Lengths of the routes of `planner` (default parameters but `overrides`)
/// on A's far pair for the first `runs` run seeds of base 0.
fn far_pair_lengths(query: &PlanQuery, planner: &str, overrides: &[(&str, &str)], runs: u64) -> Vec<f64> {
    let config = PlannerConfig::new(planner).unwrap().with_overrides(overrides).unwrap();
    (0..runs)
        .map(|i| {
            let outcome = query.run(config.build().as_mut(), run_seed(0, i));
            outcome.length.unwrap_or_else(|| panic!("{planner} run {i} failed: {:?}", outcome.error))
        })
        .collect()
}

/// Informed RRT\* and BIT\* reach ≤ 1.05 × the exact optimum in ≥ 95 of 100
/// seeds within their default budgets, and on the same seeds and samples
/// their routes are no longer than RRT\*'s on average.
#[test]
fn informed_planners_reach_1_05_of_the_optimum_on_a_far_pair_in_95_percent_of_seeds() {
    let grid = indoorsim_core::load(concat!(env!("CARGO_MANIFEST_DIR"), "/maps/scenario_a.png")).unwrap();
    let (start, goal, radius) = (Point::new(60.5, 200.5), Point::new(400.5, 480.5), 3.0);
    let optimum = optimal_path_length(&grid, radius, start, goal).unwrap().expect("A's far pair is connected");
    let query = PlanQuery::new(&grid, start, goal, radius).unwrap();
    let runs = 100;
    let star = far_pair_lengths(&query, "rrt-star", &[("refine_samples", "5000")], runs);
    for planner in ["informed-rrt-star", "bit-star"] {
        let lengths = far_pair_lengths(&query, planner, &[], runs);
        assert!(lengths.iter().all(|&l| l >= optimum - 1e-6), "{planner} beat the exact optimum");
        let within = lengths.iter().filter(|&&l| l <= 1.05 * optimum).count();
        assert!(within >= 95, "{planner}: {within} of {runs} seeds within 1.05 × {optimum}");
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        assert!(mean(&lengths) <= mean(&star), "{planner} {} vs rrt-star {}", mean(&lengths), mean(&star));
    }
}
