//! Map loaders against the real maps in `tests/data/real/` and against bad input.
//!
//! Expected cell counts are computed here by an independent per-pixel rule
//! (PGM pixels decoded by the `image` crate, MovingAI characters counted
//! directly) and are also pinned to the figures in `tests/data/real/SOURCES.md`.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use indoorsim_core::grid::load::{LoadOptions, MapFormat, detect_format};
use indoorsim_core::grid::movingai::load_scen;
use indoorsim_core::grid::ros_yaml::RosMapYaml;
use indoorsim_core::{CellState, MapError, Occupancy, OccupancyGrid, load, load_with};

fn real(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/real").join(rel)
}

/// A fresh, empty directory under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("indoorsim-maps-{}-{name}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

// ---------------------------------------------------------------------------
// Independent references.

/// The grey pixels of an 8-bit PGM, `(width, height, pixels)`, decoded by
/// the `image` crate (not through core's loaders, which these tests check).
fn grey_pixels(pgm: &Path) -> (usize, usize, Vec<u8>) {
    let image = image::open(pgm).unwrap_or_else(|e| panic!("{}: {e}", pgm.display()));
    assert!(matches!(image, image::DynamicImage::ImageLuma8(_)), "the real maps are 8-bit grey");
    let grey = image.into_luma8();
    (grey.width() as usize, grey.height() as usize, grey.into_raw())
}

/// `map_server`'s trinary rule for one grey value, negate 0, ROS 1 form.
fn ros_trinary(v: u8, occupied_thresh: f64, free_thresh: f64) -> CellState {
    let occ = (255.0 - f64::from(v)) / 255.0;
    if occ > occupied_thresh {
        CellState::Occupied
    } else if occ < free_thresh {
        CellState::Free
    } else {
        CellState::Unknown
    }
}

/// `(free, occupied, unknown)` of a ROS map computed pixel by pixel from its PGM.
fn reference_ros_counts(pgm: &Path, occupied_thresh: f64, free_thresh: f64) -> (usize, usize, usize, usize, usize) {
    let (w, h, pixels) = grey_pixels(pgm);
    let mut counts = [0usize; 3];
    for &v in &pixels {
        counts[ros_trinary(v, occupied_thresh, free_thresh) as usize] += 1;
    }
    (w, h, counts[0], counts[1], counts[2])
}

// ---------------------------------------------------------------------------
// Real maps.

/// One real ROS map and the figures `SOURCES.md` gives for it.
struct RosCase {
    yaml: &'static str,
    size: (usize, usize),
    /// `(occupied_thresh, free_thresh)` from the yaml.
    thresholds: (f64, f64),
    /// `(occupied, free, unknown)` from `SOURCES.md`.
    sources: (usize, usize, usize),
}

const ROS_MAPS: [RosCase; 6] = [
    RosCase {
        yaml: "nav2_tb3_sandbox/tb3_sandbox.yaml",
        size: (384, 384),
        thresholds: (0.65, 0.196),
        sources: (870, 7_903, 138_683),
    },
    RosCase { yaml: "nav2_depot/depot.yaml", size: (604, 307), thresholds: (0.65, 0.25), sources: (5_947, 179_481, 0) },
    RosCase {
        yaml: "nav2_warehouse/warehouse.yaml",
        size: (1006, 1674),
        thresholds: (0.65, 0.1),
        sources: (30_951, 1_422_292, 230_801),
    },
    RosCase {
        yaml: "nav2_smoothers_world/smoothers_world.yaml",
        size: (300, 300),
        thresholds: (0.65, 0.196),
        sources: (10_576, 79_424, 0),
    },
    RosCase {
        yaml: "aws_small_house/map.yaml",
        size: (500, 500),
        thresholds: (0.65, 0.196),
        sources: (3_442, 63_021, 183_537),
    },
    RosCase { yaml: "lse_arena/lse_arena.yaml", size: (80, 60), thresholds: (0.65, 0.196), sources: (345, 4_455, 0) },
];

#[test]
fn ros_maps_real_counts_match_independently_decoded_pgm_and_sources() {
    for RosCase { yaml, size: (width, height), thresholds: (occ_th, free_th), sources: (occupied, free, unknown) } in
        ROS_MAPS
    {
        let path = real(yaml);
        let grid = load(&path).unwrap_or_else(|e| panic!("{yaml}: {e}"));
        assert_eq!((grid.width(), grid.height()), (width, height), "{yaml}");
        assert_eq!(grid.counts(), (free, occupied, unknown), "{yaml}: SOURCES.md counts");

        let meta = RosMapYaml::from_file(&path).unwrap();
        assert_eq!((meta.occupied_thresh, meta.free_thresh), (occ_th, free_th), "{yaml}");
        let (w, h, rf, ro, ru) = reference_ros_counts(&meta.image, occ_th, free_th);
        assert_eq!((w, h), (width, height), "{yaml}");
        assert_eq!(grid.counts(), (rf, ro, ru), "{yaml}: independently decoded counts");
        assert!(grid.georef().is_some(), "{yaml}");
    }
}

#[test]
fn ros_maps_real_cells_match_reference_pixel_by_pixel() {
    // Cell-by-cell (not just counts) for the small maps: row 0 = image top.
    for yaml in ["lse_arena/lse_arena.yaml", "nav2_tb3_sandbox/tb3_sandbox.yaml"] {
        let path = real(yaml);
        let grid = load(&path).unwrap();
        let meta = RosMapYaml::from_file(&path).unwrap();
        let (_, _, pixels) = grey_pixels(&meta.image);
        let expected: Vec<u8> =
            pixels.iter().map(|&v| ros_trinary(v, meta.occupied_thresh, meta.free_thresh) as u8).collect();
        assert_eq!(grid.cells(), expected.as_slice(), "{yaml}");
    }
}

#[test]
fn ros_depot_pixel_205_is_free_with_free_thresh_025() {
    let grid = load(real("nav2_depot/depot.yaml")).unwrap();
    let (_, _, pixels) = grey_pixels(&real("nav2_depot/depot.pgm"));
    let idx = pixels.iter().position(|&v| v == 205).expect("depot has 205 pixels");
    assert_eq!(CellState::from_u8(grid.cells()[idx]), CellState::Free);
    let sandbox = load(real("nav2_tb3_sandbox/tb3_sandbox.yaml")).unwrap();
    let (_, _, pixels) = grey_pixels(&real("nav2_tb3_sandbox/tb3_sandbox.pgm"));
    let idx = pixels.iter().position(|&v| v == 205).unwrap();
    assert_eq!(CellState::from_u8(sandbox.cells()[idx]), CellState::Unknown);
}

#[test]
fn georef_to_metres_tb3_sandbox_hand_computed() {
    let grid = load(real("nav2_tb3_sandbox/tb3_sandbox.yaml")).unwrap();
    let geo = *grid.georef().unwrap();
    assert_eq!((geo.resolution, geo.origin_x, geo.origin_y, geo.origin_yaw), (0.05, -10.0, -10.0, 0.0));
    let h = grid.height(); // 384
    let close = |(a, b, c): (f64, f64, f64), (x, y, z): (f64, f64, f64)| {
        assert!((a - x).abs() < 1e-12 && (b - y).abs() < 1e-12 && (c - z).abs() < 1e-12, "{a},{b},{c} vs {x},{y},{z}");
    };
    // Bottom-left corner of the map = the origin.
    close(geo.to_metres(0.0, 384.0, 0.0, h), (-10.0, -10.0, 0.0));
    // Top-left corner: y_m = -10 + 384 * 0.05 = 9.2.
    close(geo.to_metres(0.0, 0.0, 0.0, h), (-10.0, 9.2, 0.0));
    // Map centre: (-10 + 9.6, -10 + 9.6).
    close(geo.to_metres(192.0, 192.0, 0.0, h), (-0.4, -0.4, 0.0));
    // Centre of cell (10, 20), heading +y (down on screen) = -pi/2 in ROS.
    // x = -10 + 10.5*0.05 = -9.475; y = -10 + (384 - 20.5)*0.05 = 8.175.
    close(geo.to_metres(10.5, 20.5, std::f64::consts::FRAC_PI_2, h), (-9.475, 8.175, -std::f64::consts::FRAC_PI_2));
}

#[test]
fn movingai_maps_real_counts_match_direct_character_counts() {
    // (file, width, height, SOURCES.md '.', '@', 'T')
    for (file, width, height, dots, ats, trees) in [
        ("movingai/8room_000.map", 512, 512, 206_642, 54_913, 589),
        ("movingai/arena2.map", 281, 209, 24_311, 31_147, 3_271),
    ] {
        let path = real(file);
        let grid = load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!((grid.width(), grid.height()), (width, height), "{file}");
        assert_eq!(grid.counts(), (dots, ats + trees, 0), "{file}: SOURCES.md counts");

        let text = std::fs::read_to_string(&path).unwrap();
        let body: Vec<&str> = text.lines().skip(4).collect();
        let count = |set: &[char]| body.iter().flat_map(|l| l.chars()).filter(|c| set.contains(c)).count();
        assert_eq!(grid.counts(), (count(&['.', 'G', 'S']), count(&['@', 'O', 'T', 'W']), 0), "{file}");
        // Spot-check cell-by-cell on the first and last rows.
        for row in [0, height - 1] {
            for (col, ch) in body[row].chars().enumerate() {
                assert_eq!(grid.is_blocked(col, row), "@OTW".contains(ch), "{file} ({col}, {row})");
            }
        }
    }
}

#[test]
fn movingai_scen_real_files_parse_with_expected_rows() {
    for (scen, map, rows, last_bucket) in [
        ("movingai/8room_000.map.scen", "8room_000.map", 2140, 213),
        ("movingai/arena2.map.scen", "arena2.map", 910, 90),
    ] {
        let problems = load_scen(real(scen)).unwrap();
        let lines = std::fs::read_to_string(real(scen)).unwrap().lines().filter(|l| !l.trim().is_empty()).count();
        assert_eq!(problems.len(), rows, "{scen}");
        assert_eq!(lines - 1, rows, "{scen}: one problem per line after `version 1`");
        assert_eq!(problems.last().unwrap().bucket, last_bucket, "{scen}");
        let grid = load(real(&format!("movingai/{map}"))).unwrap();
        for p in &problems {
            assert_eq!(p.map, map);
            assert_eq!((p.width, p.height), (grid.width(), grid.height()));
            assert!(!grid.is_blocked(p.start_x, p.start_y), "{scen}: start {p:?} blocked");
            assert!(!grid.is_blocked(p.goal_x, p.goal_y), "{scen}: goal {p:?} blocked");
            assert_eq!((p.start().x, p.start().y), (p.start_x as f64 + 0.5, p.start_y as f64 + 0.5));
            assert_eq!((p.goal().x, p.goal().y), (p.goal_x as f64 + 0.5, p.goal_y as f64 + 0.5));
            assert_eq!(p.bucket, (p.optimal_length / 4.0).floor() as u32, "{scen}: {p:?}");
        }
    }
}

#[test]
fn detect_format_real_files() {
    assert_eq!(detect_format(real("lse_arena/lse_arena.yaml")).unwrap(), MapFormat::RosYaml);
    assert_eq!(detect_format(real("lse_arena/lse_arena.pgm")).unwrap(), MapFormat::Image);
    assert_eq!(detect_format(real("movingai/arena2.map")).unwrap(), MapFormat::MovingAi);
}

#[test]
fn load_sniffs_contents_when_extension_is_unknown() {
    let dir = temp_dir("sniff");
    let pgm = write(&dir, "arena.data", &std::fs::read(real("lse_arena/lse_arena.pgm")).unwrap());
    let movingai = write(&dir, "arena.txt", &std::fs::read(real("movingai/arena2.map")).unwrap());
    assert_eq!(load(&pgm).unwrap().counts(), (4455, 345, 0));
    assert_eq!((load(&movingai).unwrap().width()), 281);
    let junk = write(&dir, "junk.bin", b"hello world");
    assert_eq!(load(&junk).unwrap_err(), MapError::UnknownFormat { path: junk.clone() });
}

// ---------------------------------------------------------------------------
// Image formats and the 50 % rule.

/// Independent float form of the plain-image rule.
fn plain_reference(rgb: [f64; 3], alpha: Option<f64>) -> u8 {
    if alpha.is_some_and(|a| a < 0.5) {
        return 0;
    }
    let y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    u8::from(y < 0.5)
}

fn assert_plain(path: &Path, expected: &[u8], what: &str) {
    let grid = load(path).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(grid.cells(), expected, "{what}");
    assert!(grid.georef().is_none());
}

#[test]
fn image_formats_grey_rgb_rgba_16bit_follow_the_50_percent_rule() {
    let dir = temp_dir("formats");
    // 8-bit grey ramp 0..=255 as a 16x16 image, in PNG, PGM and BMP (BMP as RGB).
    let grey = ::image::GrayImage::from_fn(16, 16, |x, y| ::image::Luma([(y * 16 + x) as u8]));
    let expected: Vec<u8> = (0..=255u32).map(|v| plain_reference([f64::from(v) / 255.0; 3], None)).collect();
    assert_eq!(expected.iter().filter(|&&c| c == 1).count(), 128, "grey < 128 is occupied");
    for ext in ["png", "pgm", "bmp"] {
        let path = dir.join(format!("grey.{ext}"));
        if ext == "bmp" {
            ::image::DynamicImage::ImageLuma8(grey.clone()).to_rgb8().save(&path).unwrap();
        } else {
            grey.save(&path).unwrap();
        }
        assert_plain(&path, &expected, ext);
    }

    // RGB and RGBA with a fixed pseudo-random pattern (deterministic LCG).
    let mut state = 12345u32;
    let mut next = || {
        state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
        (state >> 16) as u8
    };
    let rgba = ::image::RgbaImage::from_fn(20, 10, |_, _| ::image::Rgba([next(), next(), next(), next()]));
    let to_f = |v: u8| f64::from(v) / 255.0;
    let exp_rgba: Vec<u8> =
        rgba.pixels().map(|p| plain_reference([to_f(p[0]), to_f(p[1]), to_f(p[2])], Some(to_f(p[3])))).collect();
    let exp_rgb: Vec<u8> = rgba.pixels().map(|p| plain_reference([to_f(p[0]), to_f(p[1]), to_f(p[2])], None)).collect();
    assert!(exp_rgba != exp_rgb, "alpha must matter in this pattern");
    let p = dir.join("rgba.png");
    rgba.save(&p).unwrap();
    assert_plain(&p, &exp_rgba, "rgba png");
    let rgb = ::image::DynamicImage::ImageRgba8(rgba.clone()).to_rgb8();
    for ext in ["png", "ppm", "bmp"] {
        let p = dir.join(format!("rgb.{ext}"));
        rgb.save(&p).unwrap();
        assert_plain(&p, &exp_rgb, ext);
    }

    // 16-bit grey around the 50 % boundary.
    let values = [0u16, 32767, 32768, 65535];
    let grey16 =
        ::image::ImageBuffer::<::image::Luma<u16>, Vec<u16>>::from_fn(4, 1, |x, _| ::image::Luma([values[x as usize]]));
    let p = dir.join("grey16.png");
    grey16.save(&p).unwrap();
    assert_plain(&p, &[1, 1, 0, 0], "16-bit png");
}

#[test]
fn ros_yaml_with_png_rgba_trinary_and_scale() {
    let dir = temp_dir("ros-png");
    // White opaque, white transparent, black opaque, mid grey opaque.
    let px = [[255, 255, 255, 255], [255, 255, 255, 0], [0, 0, 0, 255], [128, 128, 128, 255]];
    let img = ::image::RgbaImage::from_fn(4, 1, |x, _| ::image::Rgba(px[x as usize]));
    img.save(dir.join("m.png")).unwrap();
    let yaml =
        "image: m.png\nresolution: 0.1\norigin: [1, 2, 0.5]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let trinary = load(write(&dir, "t.yaml", yaml.as_bytes())).unwrap();
    // Trinary averages alpha in: transparent white -> avg 191.25 -> p = 0.25 -> unknown.
    assert_eq!(trinary.cells(), &[0, 2, 1, 2]);
    let scale = load(write(&dir, "s.yaml", format!("{yaml}mode: scale\n").as_bytes())).unwrap();
    assert_eq!(scale.cells(), &[0, 2, 1, 2]);
    // Negated, alpha still averaged in, p = avg/255 (as map_server):
    // white opaque avg 255 -> p 1 -> occupied; white transparent avg 191.25 -> p 0.75 -> occupied;
    // black opaque avg 63.75 -> p 0.25 -> unknown; grey 128 opaque avg 159.75 -> p 0.626 -> unknown.
    let negated = load(write(&dir, "n.yaml", yaml.replace("negate: 0", "negate: 1").as_bytes())).unwrap();
    assert_eq!(negated.cells(), &[1, 1, 2, 2]);
    let geo = trinary.georef().unwrap();
    assert_eq!((geo.resolution, geo.origin_x, geo.origin_y, geo.origin_yaw), (0.1, 1.0, 2.0, 0.5));
}

#[test]
fn ros_yaml_raw_mode_values() {
    let dir = temp_dir("ros-raw");
    let grey = ::image::GrayImage::from_fn(4, 1, |x, _| ::image::Luma([[0u8, 100, 255, 50][x as usize]]));
    grey.save(dir.join("raw.pgm")).unwrap();
    let yaml = "image: raw.pgm\nmode: raw\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let grid = load(write(&dir, "raw.yaml", yaml.as_bytes())).unwrap();
    assert_eq!(grid.cells(), &[0, 1, 2, 2]);
}

// ---------------------------------------------------------------------------
// Bad input: one test each; each asserts the variant and that the message
// names the file (and field / line).

fn assert_names(err: &MapError, needles: &[&str]) {
    let msg = err.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    for needle in needles {
        assert!(msg.contains(needle), "{msg:?} should contain {needle:?}");
    }
}

#[test]
fn bad_input_missing_file_is_not_found() {
    let dir = temp_dir("missing");
    for name in ["nope.png", "nope.yaml", "nope.map", "nope"] {
        let path = dir.join(name);
        let err = load(&path).unwrap_err();
        assert_eq!(err, MapError::NotFound { path: path.clone() }, "{name}");
        assert_names(&err, &[&path.display().to_string()]);
    }
}

#[test]
fn bad_input_text_named_png_is_an_image_error() {
    let dir = temp_dir("notimage");
    let path = write(&dir, "fake.png", b"this is not a picture\n");
    let err = load(&path).unwrap_err();
    assert!(matches!(err, MapError::Image { path: ref p, .. } if p == &path), "{err:?}");
    assert_names(&err, &[&path.display().to_string()]);
}

#[test]
fn bad_input_truncated_png_is_an_image_error() {
    let dir = temp_dir("truncated");
    let full = dir.join("full.png");
    ::image::GrayImage::from_fn(64, 64, |x, y| ::image::Luma([((x * 7 + y * 13) % 256) as u8])).save(&full).unwrap();
    let bytes = std::fs::read(&full).unwrap();
    for cut in [8, 30, bytes.len() / 2, bytes.len() - 13] {
        let path = write(&dir, &format!("cut{cut}.png"), &bytes[..cut]);
        let err = load(&path).unwrap_err();
        assert!(matches!(err, MapError::Image { path: ref p, .. } if p == &path), "cut {cut}: {err:?}");
        assert_names(&err, &[&path.display().to_string()]);
    }
}

#[test]
fn bad_input_zero_by_zero_image_is_empty() {
    let dir = temp_dir("empty");
    let path = write(&dir, "empty.pgm", b"P5\n0 0\n255\n");
    let err = load(&path).unwrap_err();
    assert_eq!(err, MapError::Empty { path: path.clone(), width: 0, height: 0 });
    assert_names(&err, &[&path.display().to_string(), "empty"]);
}

#[test]
fn bad_input_image_over_the_cell_limit_is_too_large() {
    let options = LoadOptions::default().with_cell_limit(1000);
    let path = real("lse_arena/lse_arena.pgm");
    let err = load_with(&path, &options).unwrap_err();
    assert_eq!(err, MapError::TooLarge { path: path.clone(), cells: 4800, limit: 1000 });
    assert_names(&err, &[&path.display().to_string(), "4800", "1000"]);
    // The same limit applies to the image behind a ROS yaml and to MovingAI maps.
    let err = load_with(real("lse_arena/lse_arena.yaml"), &options).unwrap_err();
    assert!(matches!(err, MapError::TooLarge { cells: 4800, .. }), "{err:?}");
    let err = load_with(real("movingai/arena2.map"), &options).unwrap_err();
    assert!(matches!(err, MapError::TooLarge { cells: 58_729, .. }), "{err:?}");
    // An absurd header under the default limit fails before any allocation.
    let dir = temp_dir("huge");
    let huge = write(&dir, "huge.pgm", b"P5\n100000 100000\n255\n\0\0\0");
    let err = load(&huge).unwrap_err();
    assert!(matches!(err, MapError::TooLarge { cells: 10_000_000_000, .. }), "{err:?}");
    assert_names(&err, &[&huge.display().to_string()]);
}

const GOOD_YAML: &str = "image: lse_arena.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// Writes `yaml` next to a copy of lse_arena.pgm and loads it.
fn load_yaml(name: &str, yaml: &str) -> (PathBuf, MapError) {
    let dir = temp_dir(name);
    std::fs::copy(real("lse_arena/lse_arena.pgm"), dir.join("lse_arena.pgm")).unwrap();
    let path = write(&dir, "map.yaml", yaml.as_bytes());
    let err = load(&path).unwrap_err();
    (path, err)
}

#[test]
fn bad_input_yaml_good_copy_loads() {
    let dir = temp_dir("good-yaml");
    std::fs::copy(real("lse_arena/lse_arena.pgm"), dir.join("lse_arena.pgm")).unwrap();
    let grid = load(write(&dir, "map.yaml", GOOD_YAML.as_bytes())).unwrap();
    assert_eq!(grid.counts(), (4455, 345, 0));
}

#[test]
fn bad_input_yaml_missing_field_names_file_and_field() {
    let (path, err) = load_yaml("missing-field", &GOOD_YAML.replace("resolution: 0.05\n", ""));
    assert_eq!(err, MapError::MissingField { path: path.clone(), field: "resolution".into() });
    assert_names(&err, &[&path.display().to_string(), "resolution"]);
}

#[test]
fn bad_input_yaml_negative_resolution_names_field_and_line() {
    let (path, err) = load_yaml("negative", &GOOD_YAML.replace("0.05", "-0.05"));
    assert!(matches!(&err, MapError::InvalidField { field, line: Some(2), .. } if field == "resolution"), "{err:?}");
    assert_names(&err, &[&format!("{}:2", path.display()), "resolution", "-0.05"]);
}

#[test]
fn bad_input_yaml_non_numeric_names_field_and_line() {
    let (path, err) = load_yaml("non-numeric", &GOOD_YAML.replace("occupied_thresh: 0.65", "occupied_thresh: high"));
    assert!(
        matches!(&err, MapError::InvalidField { field, line: Some(5), .. } if field == "occupied_thresh"),
        "{err:?}"
    );
    assert_names(&err, &[&format!("{}:5", path.display()), "occupied_thresh", "high"]);
}

#[test]
fn bad_input_yaml_thresholds_outside_unit_interval() {
    for (from, to, field, line) in [
        ("occupied_thresh: 0.65", "occupied_thresh: 1.2", "occupied_thresh", 5),
        ("free_thresh: 0.196", "free_thresh: -0.5", "free_thresh", 6),
    ] {
        let (path, err) = load_yaml("thresh", &GOOD_YAML.replace(from, to));
        assert!(
            matches!(&err, MapError::InvalidField { field: f, line: Some(l), .. } if f == field && *l == line),
            "{err:?}"
        );
        assert_names(&err, &[&format!("{}:{line}", path.display()), field, "[0, 1]"]);
    }
}

#[test]
fn bad_input_yaml_image_does_not_exist_names_the_image() {
    let (path, err) = load_yaml("no-image", &GOOD_YAML.replace("lse_arena.pgm", "gone.pgm"));
    let image = path.parent().unwrap().join("gone.pgm");
    assert_eq!(err, MapError::ImageNotFound { path: path.clone(), line: Some(1), image: image.clone() });
    assert_names(&err, &[&path.display().to_string(), &image.display().to_string()]);
}

#[test]
fn bad_input_yaml_syntax_error_names_file_and_line() {
    let (path, err) = load_yaml("syntax", "image: lse_arena.pgm\nresolution: [0.05\norigin: {\n");
    assert!(matches!(&err, MapError::Yaml { path: p, .. } if p == &path), "{err:?}");
    assert_names(&err, &[&path.display().to_string()]);
}

#[test]
fn bad_input_movingai_bad_header_names_file_and_line() {
    let dir = temp_dir("mai-header");
    let path = write(&dir, "bad.map", b"type octile\nheight 2\nwidht 3\nmap\n...\n...\n");
    let err = load(&path).unwrap_err();
    assert!(matches!(&err, MapError::MovingAiHeader { path: p, line: 3, .. } if p == &path), "{err:?}");
    assert_names(&err, &[&format!("{}:3", path.display()), "widht"]);
}

#[test]
fn bad_input_movingai_wrong_row_length_names_file_and_line() {
    let dir = temp_dir("mai-row");
    let path = write(&dir, "bad.map", b"type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
    let err = load(&path).unwrap_err();
    assert_eq!(err, MapError::RowLength { path: path.clone(), line: 6, expected: 3, found: 2 });
    assert_names(&err, &[&format!("{}:6", path.display()), "2 cells", "expected 3"]);
}

#[test]
fn bad_input_movingai_wrong_row_count_names_file_and_line() {
    let dir = temp_dir("mai-count");
    let path = write(&dir, "bad.map", b"type octile\nheight 3\nwidth 3\nmap\n...\n...\n");
    let err = load(&path).unwrap_err();
    assert_eq!(err, MapError::RowCount { path: path.clone(), line: 7, expected: 3, found: 2 });
    assert_names(&err, &[&format!("{}:7", path.display())]);
}

#[test]
fn bad_input_scen_bad_line_names_file_and_line() {
    let dir = temp_dir("scen");
    let path = write(&dir, "bad.scen", b"version 1\n0\ta.map\t4\t4\t0\t0\t1\t1\t1.41421356\n0\ta.map\t4\t4\t0\n");
    let err = load_scen(&path).unwrap_err();
    assert!(matches!(&err, MapError::Scen { path: p, line: 3, .. } if p == &path), "{err:?}");
    assert_names(&err, &[&format!("{}:3", path.display())]);
}

// ---------------------------------------------------------------------------
// Fuzz-ish: arbitrary bytes never panic.

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    /// Prefixes that push the loaders past their first checks.
    fn seeded_bytes() -> impl Strategy<Value = Vec<u8>> {
        let prefixes: Vec<&'static [u8]> = vec![
            b"",
            b"\x89PNG\r\n\x1a\n",
            b"P5\n",
            b"P6\n3 2\n255\n",
            b"BM",
            b"type octile\nheight 2\nwidth 2\nmap\n",
            b"image: x.pgm\nresolution: ",
        ];
        (proptest::sample::select(prefixes), proptest::collection::vec(any::<u8>(), 0..300))
            .prop_map(|(prefix, tail)| [prefix, tail.as_slice()].concat())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn load_arbitrary_bytes_never_panics(bytes in seeded_bytes(),
                                              ext in proptest::sample::select(vec!["png", "pgm", "bmp", "yaml", "map", "bin"])) {
            let dir = temp_dir("fuzz");
            let path = write(&dir, &format!("input.{ext}"), &bytes);
            let result: Result<OccupancyGrid, MapError> = load_with(&path, &LoadOptions::default().with_cell_limit(1 << 16));
            if let Err(err) = &result {
                let msg = err.to_string();
                prop_assert!(!msg.contains('\n'), "multi-line message: {msg:?}");
                prop_assert!(msg.contains(&path.display().to_string()) || matches!(err, MapError::ImageNotFound { .. }),
                             "message does not name the file: {msg:?}");
            }
            let _ = load_scen(&path);
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}
