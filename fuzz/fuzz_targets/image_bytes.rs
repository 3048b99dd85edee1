//! Image headers and pixels (PNG, PNM/PGM, BMP) through the map decoder,
//! with a cell limit small enough that no input allocates a huge grid.
#![no_main]

use indoorsim_core::grid::image::decode_image_bytes;
use indoorsim_core::grid::load::LoadOptions;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let options = LoadOptions::default().with_cell_limit(1 << 20);
    let _ = decode_image_bytes(data, "fuzz/map.png", &options);
});
