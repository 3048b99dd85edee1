//! One entry point for every map format: [`load`] picks the loader from the
//! file's extension, or from its first bytes when the extension says nothing.
//!
//! | extension | format | loader |
//! |---|---|---|
//! | `.yaml`, `.yml` | ROS `map_server` yaml + image | [`super::ros_yaml::load_ros_yaml`] |
//! | `.map` | MovingAI grid map | [`super::movingai::load_movingai_map`] |
//! | `.png`, `.pgm`, `.ppm`, `.pnm`, `.pbm`, `.pam`, `.bmp` | image | [`super::image::load_image`] |
//! | anything else | sniffed: image magic bytes, `type ` (MovingAI), a yaml `image:` key | |

use std::io::Read;
use std::path::{Path, PathBuf};

use super::{DEFAULT_CELL_LIMIT, OccupancyGrid};
use crate::error::MapError;
use crate::input::{InputError, open_regular_file, read_text_file};

/// Options shared by all map loaders.
///
/// ```
/// use indoorsim_core::grid::load::LoadOptions;
/// use indoorsim_core::grid::DEFAULT_CELL_LIMIT;
/// assert_eq!(LoadOptions::default().cell_limit(), DEFAULT_CELL_LIMIT);
/// assert_eq!(LoadOptions::default().with_cell_limit(100).cell_limit(), 100);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadOptions {
    cell_limit: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { cell_limit: DEFAULT_CELL_LIMIT }
    }
}

impl LoadOptions {
    /// The same options with at most `cell_limit` cells (`width × height`)
    /// accepted; larger maps fail with [`MapError::TooLarge`] before their
    /// pixels are allocated.
    pub fn with_cell_limit(mut self, cell_limit: u64) -> Self {
        self.cell_limit = cell_limit;
        self
    }

    /// The largest accepted number of cells.
    pub fn cell_limit(&self) -> u64 {
        self.cell_limit
    }
}

/// The map formats [`load`] understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapFormat {
    /// A PNG, PNM (PGM/PPM/PBM/PAM) or BMP image.
    Image,
    /// A ROS `map_server` yaml that names an image.
    RosYaml,
    /// A MovingAI benchmark `.map` file.
    MovingAi,
}

/// Loads the map at `path` with the default options (cell limit
/// [`DEFAULT_CELL_LIMIT`]), dispatching on its format (module docs).
///
/// ```no_run
/// let grid = indoorsim_core::grid::load::load("tests/data/real/nav2_depot/depot.yaml").unwrap();
/// assert!(grid.georef().is_some());
/// ```
pub fn load(path: impl AsRef<Path>) -> Result<OccupancyGrid, MapError> {
    load_with(path, &LoadOptions::default())
}

/// Loads the map at `path` with `options`, dispatching on its format.
///
/// ```no_run
/// use indoorsim_core::grid::load::{load_with, LoadOptions};
/// let err = load_with("big.png", &LoadOptions::default().with_cell_limit(1000)).unwrap_err();
/// println!("{err}");
/// ```
pub fn load_with(path: impl AsRef<Path>, options: &LoadOptions) -> Result<OccupancyGrid, MapError> {
    let path = path.as_ref();
    match detect_format(path)? {
        MapFormat::Image => super::image::load_image(path, options),
        MapFormat::RosYaml => super::ros_yaml::load_ros_yaml(path, options),
        MapFormat::MovingAi => super::movingai::load_movingai_map(path, options),
    }
}

/// Decides the format of `path`: by extension when it is a known one, else by
/// the first bytes of the file.
///
/// ```no_run
/// use indoorsim_core::grid::load::{detect_format, MapFormat};
/// assert_eq!(detect_format("arena2.map").unwrap(), MapFormat::MovingAi);
/// ```
pub fn detect_format(path: impl AsRef<Path>) -> Result<MapFormat, MapError> {
    let path = path.as_ref();
    if let Some(format) = format_from_extension(path) {
        return Ok(format);
    }
    let mut head = Vec::with_capacity(SNIFF_BYTES);
    open_input(path)?.take(SNIFF_BYTES as u64).read_to_end(&mut head).map_err(|e| io_error(path, &e))?;
    format_from_contents(&head).ok_or_else(|| MapError::UnknownFormat { path: path.to_path_buf() })
}

/// How many leading bytes [`detect_format`] inspects.
const SNIFF_BYTES: usize = 4096;

/// The format implied by a file name's extension (case-insensitive).
fn format_from_extension(path: &Path) -> Option<MapFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "yaml" | "yml" => Some(MapFormat::RosYaml),
        "map" => Some(MapFormat::MovingAi),
        "png" | "pgm" | "ppm" | "pnm" | "pbm" | "pam" | "bmp" => Some(MapFormat::Image),
        _ => None,
    }
}

/// The format implied by the first bytes of a file.
fn format_from_contents(head: &[u8]) -> Option<MapFormat> {
    if ::image::guess_format(head).is_ok() {
        return Some(MapFormat::Image);
    }
    let text = String::from_utf8_lossy(head);
    let first = text.lines().map(str::trim).find(|l| !l.is_empty())?;
    if first.starts_with("type ") {
        return Some(MapFormat::MovingAi);
    }
    if text.lines().any(|l| l.trim_start().starts_with("image:")) {
        return Some(MapFormat::RosYaml);
    }
    None
}

/// Reads a whole text file of at most `limit` bytes (a regular file:
/// [`crate::input`]), naming `path` on failure.
pub(crate) fn read_text(path: &Path, limit: u64) -> Result<String, MapError> {
    read_text_file(path, limit).map_err(|e| input_error(path, e))
}

/// Opens the regular file at `path` ([`crate::input::open_regular_file`]).
pub(crate) fn open_input(path: &Path) -> Result<std::fs::File, MapError> {
    open_regular_file(path).map_err(|e| input_error(path, e))
}

/// Converts an input error into [`MapError::NotFound`] or [`MapError::Io`].
fn input_error(path: &Path, error: InputError) -> MapError {
    match error {
        InputError::NotFound => MapError::NotFound { path: path.to_path_buf() },
        other => MapError::Io { path: path.to_path_buf(), message: other.to_string() },
    }
}

/// Converts an io error into [`MapError::NotFound`] or [`MapError::Io`].
pub(crate) fn io_error(path: &Path, error: &std::io::Error) -> MapError {
    if error.kind() == std::io::ErrorKind::NotFound {
        MapError::NotFound { path: path.to_path_buf() }
    } else {
        MapError::Io { path: path.to_path_buf(), message: error.to_string() }
    }
}

/// Rejects empty maps and maps over `cell_limit` cells.
pub(crate) fn check_size(path: &Path, width: usize, height: usize, cell_limit: u64) -> Result<(), MapError> {
    if width == 0 || height == 0 {
        return Err(MapError::Empty { path: PathBuf::from(path), width, height });
    }
    let cells = (width as u64).saturating_mul(height as u64);
    if cells > cell_limit {
        return Err(MapError::TooLarge { path: PathBuf::from(path), cells, limit: cell_limit });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension_is_case_insensitive() {
        assert_eq!(format_from_extension(Path::new("a/B.YAML")), Some(MapFormat::RosYaml));
        assert_eq!(format_from_extension(Path::new("x.Map")), Some(MapFormat::MovingAi));
        assert_eq!(format_from_extension(Path::new("x.pgm")), Some(MapFormat::Image));
        assert_eq!(format_from_extension(Path::new("x.txt")), None);
        assert_eq!(format_from_extension(Path::new("noext")), None);
    }

    #[test]
    fn format_from_contents_sniffs_each_format() {
        assert_eq!(format_from_contents(b"\x89PNG\r\n\x1a\n...."), Some(MapFormat::Image));
        assert_eq!(format_from_contents(b"P5\n2 2\n255\n"), Some(MapFormat::Image));
        assert_eq!(format_from_contents(b"\ntype octile\nheight 1\n"), Some(MapFormat::MovingAi));
        assert_eq!(format_from_contents(b"resolution: 0.1\nimage: a.pgm\n"), Some(MapFormat::RosYaml));
        assert_eq!(format_from_contents(b"hello"), None);
        assert_eq!(format_from_contents(b""), None);
    }

    #[test]
    fn check_size_rejects_empty_and_large() {
        let p = Path::new("m.png");
        assert_eq!(check_size(p, 0, 5, 10), Err(MapError::Empty { path: p.into(), width: 0, height: 5 }));
        assert_eq!(check_size(p, 4, 3, 10), Err(MapError::TooLarge { path: p.into(), cells: 12, limit: 10 }));
        assert_eq!(check_size(p, 5, 2, 10), Ok(()));
        assert!(check_size(p, usize::MAX, usize::MAX, u64::MAX - 1).is_err());
    }

    #[test]
    fn io_error_not_found_is_its_own_variant() {
        let e = std::io::Error::from(std::io::ErrorKind::NotFound);
        assert_eq!(io_error(Path::new("x"), &e), MapError::NotFound { path: "x".into() });
        let e = std::io::Error::from(std::io::ErrorKind::PermissionDenied);
        assert!(matches!(io_error(Path::new("x"), &e), MapError::Io { .. }));
    }
}
