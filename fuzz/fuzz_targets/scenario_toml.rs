//! Scenario TOML: parse, resolve (with and without a map resolution), check
//! the bounds, render the resolved scenario back to TOML and check its
//! placement on a small map. Any input must give a value or a typed error.
#![no_main]

use indoorsim_core::OccupancyGrid;
use indoorsim_sim::ScenarioFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(file) = ScenarioFile::parse(text, "fuzz.toml") else { return };
    let grid = OccupancyGrid::new_free(64, 48);
    for resolution in [None, Some(0.05)] {
        if let Ok(scenario) = file.resolve(resolution) {
            let _ = scenario.check_bounds();
            let _ = scenario.check_placement(&grid);
            let _ = scenario.to_toml();
            let _ = scenario.warnings();
        }
    }
});
