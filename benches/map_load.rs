//! Map-loading benchmarks: every real map in `tests/data/real/` through the
//! format dispatch, plus a generated 640x480 RGBA PNG.
//!
//! Run with `cargo bench --bench map_load`.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use indoorsim_core::load;

/// The real maps, by short name and path relative to the repository root.
const REAL_MAPS: [(&str, &str); 8] = [
    ("lse_arena", "lse_arena/lse_arena.yaml"),
    ("smoothers_world", "nav2_smoothers_world/smoothers_world.yaml"),
    ("tb3_sandbox", "nav2_tb3_sandbox/tb3_sandbox.yaml"),
    ("depot", "nav2_depot/depot.yaml"),
    ("aws_small_house", "aws_small_house/map.yaml"),
    ("warehouse", "nav2_warehouse/warehouse.yaml"),
    ("movingai_arena2", "movingai/arena2.map"),
    ("movingai_8room_000", "movingai/8room_000.map"),
];

/// Writes a 640x480 RGBA PNG with walls, rooms and a transparent patch, once.
fn synthetic_png() -> PathBuf {
    let path = std::env::temp_dir().join(format!("indoorsim-bench-640x480-{}.png", std::process::id()));
    let img = image::RgbaImage::from_fn(640, 480, |x, y| {
        let wall = x % 80 < 3 || y % 60 < 3;
        let door = (x % 80 < 3 && y % 60 > 25 && y % 60 < 35) || (y % 60 < 3 && x % 80 > 35 && x % 80 < 45);
        let grey = if wall && !door { 20 } else { 235 };
        let alpha = if x > 600 && y > 440 { 0 } else { 255 };
        image::Rgba([grey, grey, grey, alpha])
    });
    img.save(&path).expect("write the synthetic benchmark png");
    path
}

fn bench_map_load(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/real");
    let mut group = c.benchmark_group("map_load");
    for (name, rel) in REAL_MAPS {
        let path = root.join(rel);
        group.bench_function(name, |b| b.iter(|| load(black_box(&path)).expect("real map loads")));
    }
    let png = synthetic_png();
    group.bench_function("png_640x480_rgba", |b| b.iter(|| load(black_box(&png)).expect("png loads")));
    group.finish();
    let _ = std::fs::remove_file(png);
}

criterion_group!(benches, bench_map_load);
criterion_main!(benches);
