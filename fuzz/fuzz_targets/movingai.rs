//! MovingAI `.map` grids and `.scen` problem lists (the first byte picks
//! which parser reads the rest).
#![no_main]

use indoorsim_core::grid::load::LoadOptions;
use indoorsim_core::grid::movingai::{parse_movingai_map, parse_scen};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    if which % 2 == 0 {
        let options = LoadOptions::default().with_cell_limit(1 << 20);
        let _ = parse_movingai_map(text, "fuzz/map.map", &options);
    } else if let Ok(problems) = parse_scen(text, "fuzz/map.scen") {
        for p in &problems {
            let _ = (p.start(), p.goal());
        }
    }
});
