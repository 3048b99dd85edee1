//! ROS `map_server` maps: a yaml file naming an image plus its metric frame
//! and thresholds.
//!
//! ```yaml
//! image: depot.pgm          # relative to the yaml file (absolute paths allowed)
//! resolution: 0.05          # metres per cell, in [1e-6, 1000]
//! origin: [0.0, 0.0, 0]     # world pose [x m, y m, yaw rad] of the bottom-left pixel's corner
//! negate: 0                 # 0/1 or false/true
//! occupied_thresh: 0.65     # in [0, 1]
//! free_thresh: 0.25         # in [0, 1], not above occupied_thresh
//! mode: trinary             # optional: trinary (default), scale, raw
//! ```
//!
//! `image`, `resolution`, `origin`, `negate`, `occupied_thresh` and
//! `free_thresh` are required, as in `map_server`; other keys are ignored.
//!
//! # Pixel rule (what `map_server` does, reduced to our tri-state)
//!
//! Both ROS 1 `map_server` (`image_loader.cpp`) and Nav2 (`map_io.cpp`) first
//! average the pixel's channels into `avg` (0..=`max`, `max` = 255 or 65535):
//! the colour channels, **plus alpha in `trinary` mode** when the image has
//! one (a quirk both keep "to preserve existing behaviour"); colour only in
//! `scale` and `raw` modes. Then:
//!
//! - **trinary** / **scale**: `p = (max − avg)/max`, or `p = avg/max` with
//!   `negate`. `p > occupied_thresh` ⇒ occupied (1); else
//!   `p < free_thresh` ⇒ free (0); else unknown (2). Comparisons are strict,
//!   as ROS 1 does. In `scale` mode a pixel that is not fully opaque is
//!   unknown (Nav2's rule), and the in-between probabilities that
//!   `map_server` would publish as 1..=99 are unknown here, since we keep only
//!   three states.
//! - **raw**: the grey value `v = round(avg · 255 / max)` is itself the cell
//!   value of the ROS occupancy grid; `negate` is ignored (as in Nav2).
//!   `v = 0` ⇒ free, `v = 100` ⇒ occupied, anything else ⇒ unknown: values
//!   above 100 (e.g. 255, which ROS reads as −1) are "no information", and
//!   1..=99 are occupancy probabilities that `map_server` does not threshold,
//!   so a tri-state map cannot call them free or occupied.
//!
//! Pixel 205 with `free_thresh: 0.196` gives `p = 50/255 = 0.19608 > 0.196`,
//! hence unknown; the same pixel with `free_thresh: 0.25` (Nav2's depot map)
//! is free. Nothing here hard-codes 205.
//!
//! Image row 0 is the top of the map, matching our frame; the attached
//! [`GeoReference`] converts cells to metres.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_saphyr::Spanned;

use super::image::{Samples, classify, decode, one_line};
use super::load::{LoadOptions, read_text};
use crate::math::Compact;

/// Smallest accepted `resolution`, metres per cell (a micrometre).
pub const MIN_RESOLUTION: f64 = 1e-6;

/// Largest accepted `resolution`, metres per cell (a kilometre: sizes in
/// metres stay finite and printable).
pub const MAX_RESOLUTION: f64 = 1e3;
use super::{CellState, GeoReference, OccupancyGrid};
use crate::error::MapError;

/// How a ROS map image's pixels become cell states (`mode` in the yaml).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RosMapMode {
    /// Thresholds give occupied / free / unknown (the default).
    Trinary,
    /// Thresholds as trinary; non-opaque pixels are unknown.
    Scale,
    /// Grey value is the ROS cell value: 0 free, 100 occupied, else unknown.
    Raw,
}

/// The parsed, validated contents of a ROS map yaml.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapYaml {
    /// The yaml file itself.
    pub path: PathBuf,
    /// The image path, resolved against the yaml file's directory.
    pub image: PathBuf,
    /// Metres per cell (> 0).
    pub resolution: f64,
    /// World pose `[x m, y m, yaw rad]` of the bottom-left pixel's bottom-left corner.
    pub origin: [f64; 3],
    /// Whether dark means free (`negate: 1`).
    pub negate: bool,
    /// Occupancy probability above which a cell is occupied, in `[0, 1]`.
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free, in `[0, free…occupied_thresh]`.
    pub free_thresh: f64,
    /// How pixels are interpreted.
    pub mode: RosMapMode,
    /// 1-based line of the `image` field (for error messages).
    image_line: Option<usize>,
}

impl RosMapYaml {
    /// Reads and validates the yaml file at `path` (without touching the image).
    ///
    /// ```no_run
    /// use indoorsim_core::grid::ros_yaml::RosMapYaml;
    /// let meta = RosMapYaml::from_file("tests/data/real/nav2_depot/depot.yaml").unwrap();
    /// assert_eq!(meta.free_thresh, 0.25);
    /// ```
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, MapError> {
        let path = path.as_ref();
        let text = read_text(path, crate::input::MAX_SMALL_TEXT_BYTES)?;
        Self::from_str_at(&text, path)
    }

    /// Parses and validates yaml `text` as if it were the file at `path`
    /// (used to resolve `image` and to name the file in errors).
    ///
    /// ```
    /// use indoorsim_core::grid::ros_yaml::{RosMapMode, RosMapYaml};
    /// use indoorsim_core::MapError;
    /// let text = "image: m.pgm\nresolution: 0.05\norigin: [-1, 2.5, 0]\nnegate: 0\n\
    ///             occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    /// let meta = RosMapYaml::from_str_at(text, "maps/m.yaml").unwrap();
    /// assert_eq!(meta.image, std::path::Path::new("maps/m.pgm"));
    /// assert_eq!((meta.origin, meta.mode), ([-1.0, 2.5, 0.0], RosMapMode::Trinary));
    ///
    /// let err = RosMapYaml::from_str_at(&text.replace("0.05", "-0.05"), "m.yaml").unwrap_err();
    /// assert!(matches!(err, MapError::InvalidField { ref field, line: Some(2), .. } if field == "resolution"));
    /// ```
    pub fn from_str_at(text: &str, path: impl AsRef<Path>) -> Result<Self, MapError> {
        let path = path.as_ref();
        let raw: RawYaml = parse_yaml(text, path)?;
        let fields = Fields { path };

        let (image_text, image_line) = fields.string("image", raw.image)?;
        if image_text.is_empty() {
            return Err(fields.invalid("image", image_line, "must not be empty".into()));
        }
        let image = path.parent().unwrap_or(Path::new("")).join(&image_text);

        let (resolution, line) = fields.number("resolution", raw.resolution)?;
        if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
            return Err(fields.invalid(
                "resolution",
                line,
                format!(
                    "must be in [{}, {}] metres per cell, got {}",
                    Compact(MIN_RESOLUTION),
                    Compact(MAX_RESOLUTION),
                    Compact(resolution)
                ),
            ));
        }

        let origin = fields.origin(raw.origin)?;

        let negate = fields.flag("negate", raw.negate)?;

        let (occupied_thresh, occ_line) = fields.number("occupied_thresh", raw.occupied_thresh)?;
        let (free_thresh, free_line) = fields.number("free_thresh", raw.free_thresh)?;
        for (name, value, line) in
            [("occupied_thresh", occupied_thresh, occ_line), ("free_thresh", free_thresh, free_line)]
        {
            if !(0.0..=1.0).contains(&value) {
                return Err(fields.invalid(name, line, format!("must be in [0, 1], got {value}")));
            }
        }
        if free_thresh > occupied_thresh {
            return Err(fields.invalid(
                "free_thresh",
                free_line,
                format!("must not exceed occupied_thresh ({occupied_thresh}), got {free_thresh}"),
            ));
        }

        let mode = match raw.mode {
            None => RosMapMode::Trinary,
            Some(spanned) => {
                let line = line_of(&spanned);
                match spanned.value {
                    Scalar::Text(t) if t == "trinary" => RosMapMode::Trinary,
                    Scalar::Text(t) if t == "scale" => RosMapMode::Scale,
                    Scalar::Text(t) if t == "raw" => RosMapMode::Raw,
                    other => {
                        return Err(fields.invalid(
                            "mode",
                            line,
                            format!("must be trinary, scale or raw, got {}", other.describe()),
                        ));
                    }
                }
            }
        };

        Ok(Self {
            path: path.to_path_buf(),
            image,
            resolution,
            origin,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
            image_line,
        })
    }

    /// The metric reference this yaml gives its grid.
    ///
    /// ```
    /// use indoorsim_core::grid::ros_yaml::RosMapYaml;
    /// let text = "image: m.pgm\nresolution: 0.05\norigin: [-10, -10, 0]\nnegate: 0\n\
    ///             occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    /// let geo = RosMapYaml::from_str_at(text, "m.yaml").unwrap().georef();
    /// assert_eq!((geo.resolution, geo.origin_x, geo.origin_y), (0.05, -10.0, -10.0));
    /// ```
    pub fn georef(&self) -> GeoReference {
        GeoReference {
            resolution: self.resolution,
            origin_x: self.origin[0],
            origin_y: self.origin[1],
            origin_yaw: self.origin[2],
        }
    }

    /// The cell state of one pixel under this yaml's mode, negate flag and
    /// thresholds (module docs).
    ///
    /// ```
    /// use indoorsim_core::CellState;
    /// use indoorsim_core::grid::image::Samples;
    /// use indoorsim_core::grid::ros_yaml::RosMapYaml;
    /// let text = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n\
    ///             occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    /// let meta = RosMapYaml::from_str_at(text, "m.yaml").unwrap();
    /// assert_eq!(meta.classify(Samples::grey(0, 255)), CellState::Occupied);
    /// assert_eq!(meta.classify(Samples::grey(205, 255)), CellState::Unknown);
    /// assert_eq!(meta.classify(Samples::grey(254, 255)), CellState::Free);
    /// ```
    pub fn classify(&self, s: Samples) -> CellState {
        let max = f64::from(s.max);
        let colour_sum = if s.grey { f64::from(s.r) } else { f64::from(s.r) + f64::from(s.g) + f64::from(s.b) };
        let colour_channels = if s.grey { 1.0 } else { 3.0 };
        match self.mode {
            RosMapMode::Raw => {
                let v = (colour_sum / colour_channels * 255.0 / max).round();
                if v == 0.0 {
                    CellState::Free
                } else if v == 100.0 {
                    CellState::Occupied
                } else {
                    CellState::Unknown
                }
            }
            RosMapMode::Trinary | RosMapMode::Scale => {
                let avg = match (self.mode, s.alpha) {
                    (RosMapMode::Trinary, Some(a)) => (colour_sum + f64::from(a)) / (colour_channels + 1.0),
                    (RosMapMode::Scale, Some(a)) if a != s.max => return CellState::Unknown,
                    _ => colour_sum / colour_channels,
                };
                let avg = if self.negate { max - avg } else { avg };
                let p = (max - avg) / max;
                if p > self.occupied_thresh {
                    CellState::Occupied
                } else if p < self.free_thresh {
                    CellState::Free
                } else {
                    CellState::Unknown
                }
            }
        }
    }
}

/// Loads a ROS map yaml and its image as a tri-state grid with a
/// [`GeoReference`] attached.
///
/// Errors name the yaml file and the field (and its line when known); a
/// missing image is [`MapError::ImageNotFound`] naming the resolved image
/// path; image decoding errors name the image file.
///
/// ```no_run
/// use indoorsim_core::grid::load::LoadOptions;
/// use indoorsim_core::grid::ros_yaml::load_ros_yaml;
/// let grid = load_ros_yaml("tests/data/real/lse_arena/lse_arena.yaml", &LoadOptions::default()).unwrap();
/// assert_eq!(grid.counts(), (4455, 345, 0));
/// ```
pub fn load_ros_yaml(path: impl AsRef<Path>, options: &LoadOptions) -> Result<OccupancyGrid, MapError> {
    let meta = RosMapYaml::from_file(path)?;
    if meta.image.is_dir() {
        return Err(MapError::ImageIsDirectory { path: meta.path, line: meta.image_line, image: meta.image });
    }
    if !meta.image.exists() {
        return Err(MapError::ImageNotFound { path: meta.path, line: meta.image_line, image: meta.image });
    }
    let image = decode(&meta.image, options.cell_limit())?;
    let (width, height) = (image.width() as usize, image.height() as usize);
    let cells = classify(&image, |s| meta.classify(s));
    let grid = OccupancyGrid::from_cells(width, height, cells).map_err(|_| MapError::Empty {
        path: meta.image.clone(),
        width,
        height,
    })?;
    Ok(grid.with_georef(meta.georef()))
}

/// The yaml document as written: every field optional and loosely typed, with
/// its location, so that validation can name field and line itself.
#[derive(Debug, Deserialize)]
struct RawYaml {
    image: Option<Spanned<Scalar>>,
    resolution: Option<Spanned<Scalar>>,
    origin: Option<Spanned<Scalar>>,
    negate: Option<Spanned<Scalar>>,
    occupied_thresh: Option<Spanned<Scalar>>,
    free_thresh: Option<Spanned<Scalar>>,
    mode: Option<Spanned<Scalar>>,
}

/// Any yaml value, loosely typed.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Scalar {
    Bool(bool),
    Int(i64),
    Float(f64),
    Text(String),
    List(Vec<Scalar>),
    Other(serde::de::IgnoredAny),
}

impl Scalar {
    /// The value as a number, if it is one.
    fn as_number(&self) -> Option<f64> {
        match *self {
            Scalar::Int(i) => Some(i as f64),
            Scalar::Float(f) => Some(f),
            _ => None,
        }
    }

    /// A short rendering of the value for messages.
    fn describe(&self) -> String {
        match self {
            Scalar::Bool(b) => b.to_string(),
            Scalar::Int(i) => i.to_string(),
            Scalar::Float(f) => f.to_string(),
            Scalar::Text(t) => format!("{t:?}"),
            Scalar::List(items) => format!("a list of {} items", items.len()),
            Scalar::Other(_) => "a mapping".into(),
        }
    }
}

/// Deserialises `text` into [`RawYaml`], mapping syntax errors to [`MapError::Yaml`].
fn parse_yaml(text: &str, path: &Path) -> Result<RawYaml, MapError> {
    serde_saphyr::from_str::<Option<RawYaml>>(text)
        .map_err(|e| {
            let line = e.location().map(|l| l.line() as usize).filter(|&l| l > 0);
            MapError::Yaml { path: path.to_path_buf(), line, message: one_line(&e.without_snippet().to_string()) }
        })?
        .ok_or_else(|| MapError::Yaml { path: path.to_path_buf(), line: None, message: "document is empty".into() })
}

/// 1-based line of a spanned value, `None` when the parser did not record it.
fn line_of<T>(spanned: &Spanned<T>) -> Option<usize> {
    Some(spanned.referenced.line() as usize).filter(|&l| l > 0)
}

/// Field validation helpers that know the yaml file's path.
struct Fields<'a> {
    path: &'a Path,
}

impl Fields<'_> {
    fn missing(&self, field: &str) -> MapError {
        MapError::MissingField { path: self.path.to_path_buf(), field: field.into() }
    }

    fn invalid(&self, field: &str, line: Option<usize>, message: String) -> MapError {
        MapError::InvalidField { path: self.path.to_path_buf(), field: field.into(), line, message }
    }

    fn string(&self, field: &str, value: Option<Spanned<Scalar>>) -> Result<(String, Option<usize>), MapError> {
        let value = value.ok_or_else(|| self.missing(field))?;
        let line = line_of(&value);
        match value.value {
            Scalar::Text(t) => Ok((t, line)),
            other => Err(self.invalid(field, line, format!("must be a file name, got {}", other.describe()))),
        }
    }

    fn number(&self, field: &str, value: Option<Spanned<Scalar>>) -> Result<(f64, Option<usize>), MapError> {
        let value = value.ok_or_else(|| self.missing(field))?;
        let line = line_of(&value);
        match value.value.as_number() {
            Some(n) if n.is_finite() => Ok((n, line)),
            _ => Err(self.invalid(field, line, format!("must be a finite number, got {}", value.value.describe()))),
        }
    }

    fn flag(&self, field: &str, value: Option<Spanned<Scalar>>) -> Result<bool, MapError> {
        let value = value.ok_or_else(|| self.missing(field))?;
        let line = line_of(&value);
        match value.value {
            Scalar::Bool(b) => Ok(b),
            Scalar::Int(0) => Ok(false),
            Scalar::Int(1) => Ok(true),
            other => Err(self.invalid(field, line, format!("must be 0, 1, false or true, got {}", other.describe()))),
        }
    }

    fn origin(&self, value: Option<Spanned<Scalar>>) -> Result<[f64; 3], MapError> {
        let value = value.ok_or_else(|| self.missing("origin"))?;
        let line = line_of(&value);
        let expected = "must be a list [x, y, yaw] of 3 finite numbers";
        let Scalar::List(items) = &value.value else {
            return Err(self.invalid("origin", line, format!("{expected}, got {}", value.value.describe())));
        };
        if items.len() != 3 {
            return Err(self.invalid("origin", line, format!("{expected}, got {} items", items.len())));
        }
        let mut origin = [0.0; 3];
        for (slot, item) in origin.iter_mut().zip(items) {
            *slot = item
                .as_number()
                .filter(|n| n.is_finite())
                .ok_or_else(|| self.invalid("origin", line, format!("{expected}, got {}", item.describe())))?;
        }
        Ok(origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "image: m.pgm\nresolution: 0.05\norigin: [-12.5, -12.5, 0.0]\nnegate: 0\n\
                        occupied_thresh: 0.65\nfree_thresh: 0.196\n";

    fn meta(text: &str) -> Result<RosMapYaml, MapError> {
        RosMapYaml::from_str_at(text, "dir/m.yaml")
    }

    fn field_error(text: &str) -> (String, Option<usize>, String) {
        match meta(text).unwrap_err() {
            MapError::InvalidField { field, line, message, .. } => (field, line, message),
            other => panic!("expected InvalidField, got {other:?}"),
        }
    }

    #[test]
    fn from_str_at_good_yaml_parses_every_field() {
        let m = meta(GOOD).unwrap();
        assert_eq!(m.image, Path::new("dir/m.pgm"));
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, [-12.5, -12.5, 0.0]);
        assert!(!m.negate);
        assert_eq!((m.occupied_thresh, m.free_thresh, m.mode), (0.65, 0.196, RosMapMode::Trinary));
        assert_eq!(m.image_line, Some(1));
    }

    #[test]
    fn from_str_at_absolute_image_path_is_kept() {
        let m = meta(&GOOD.replace("m.pgm", "/abs/m.pgm")).unwrap();
        assert_eq!(m.image, Path::new("/abs/m.pgm"));
    }

    #[test]
    fn from_str_at_modes_and_bool_negate() {
        let m = meta(&format!("{GOOD}mode: raw\n").replace("negate: 0", "negate: true")).unwrap();
        assert_eq!(m.mode, RosMapMode::Raw);
        assert!(m.negate);
        assert_eq!(meta(&format!("{GOOD}mode: scale\n")).unwrap().mode, RosMapMode::Scale);
        let (field, line, _) = field_error(&format!("{GOOD}mode: fancy\n"));
        assert_eq!((field.as_str(), line), ("mode", Some(7)));
    }

    #[test]
    fn from_str_at_missing_field_names_it() {
        for field in ["image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"] {
            let text: String = GOOD.lines().filter(|l| !l.starts_with(field)).map(|l| format!("{l}\n")).collect();
            assert_eq!(
                meta(&text).unwrap_err(),
                MapError::MissingField { path: "dir/m.yaml".into(), field: field.into() },
                "{field}"
            );
        }
    }

    #[test]
    fn from_str_at_non_numeric_and_negative_values_name_field_and_line() {
        let (field, line, message) = field_error(&GOOD.replace("0.05", "fast"));
        assert_eq!((field.as_str(), line), ("resolution", Some(2)));
        assert!(message.contains("\"fast\""), "{message}");
        let (field, line, _) = field_error(&GOOD.replace("0.05", "0"));
        assert_eq!((field.as_str(), line), ("resolution", Some(2)));
        let (field, line, _) = field_error(&GOOD.replace("0.65", "1.5"));
        assert_eq!((field.as_str(), line), ("occupied_thresh", Some(5)));
        let (field, line, _) = field_error(&GOOD.replace("0.196", "-0.1"));
        assert_eq!((field.as_str(), line), ("free_thresh", Some(6)));
        let (field, _, _) = field_error(&GOOD.replace("0.196", "0.7"));
        assert_eq!(field, "free_thresh");
        let (field, line, _) = field_error(&GOOD.replace("negate: 0", "negate: 2"));
        assert_eq!((field.as_str(), line), ("negate", Some(4)));
        let (field, line, _) = field_error(&GOOD.replace("image: m.pgm", "image: [1]"));
        assert_eq!((field.as_str(), line), ("image", Some(1)));
    }

    #[test]
    fn from_str_at_bad_origin_is_rejected() {
        for bad in ["[1, 2]", "[1, 2, x]", "3", "[1, 2, 3, 4]"] {
            let (field, line, _) = field_error(&GOOD.replace("[-12.5, -12.5, 0.0]", bad));
            assert_eq!((field.as_str(), line), ("origin", Some(3)), "{bad}");
        }
    }

    #[test]
    fn from_str_at_syntax_error_is_yaml_error() {
        let err = meta("image: [unclosed\nresolution: 0.05\n").unwrap_err();
        assert!(matches!(err, MapError::Yaml { .. }), "{err:?}");
        let err = meta("").unwrap_err();
        assert!(matches!(err, MapError::Yaml { .. }), "{err:?}");
        assert!(!err.to_string().contains('\n'));
    }

    /// Independent reference: the ROS 1 rule for an 8-bit grey pixel, written
    /// the way `image_loader.cpp` does.
    fn ros1_grey(v: u8, negate: bool, occ_th: f64, free_th: f64) -> CellState {
        let mut color_avg = f64::from(v);
        if negate {
            color_avg = 255.0 - color_avg;
        }
        let occ = (255.0 - color_avg) / 255.0;
        if occ > occ_th {
            CellState::Occupied
        } else if occ < free_th {
            CellState::Free
        } else {
            CellState::Unknown
        }
    }

    #[test]
    fn classify_trinary_grey_matches_ros1_for_every_value() {
        for (negate, free) in [(false, 0.196), (true, 0.196), (false, 0.25)] {
            let mut m = meta(GOOD).unwrap();
            m.negate = negate;
            m.free_thresh = free;
            for v in 0..=255u8 {
                assert_eq!(m.classify(Samples::grey(v.into(), 255)), ros1_grey(v, negate, 0.65, free), "v {v}");
            }
        }
    }

    #[test]
    fn classify_pixel_205_depends_on_free_thresh() {
        let mut m = meta(GOOD).unwrap();
        assert_eq!(m.classify(Samples::grey(205, 255)), CellState::Unknown);
        m.free_thresh = 0.25;
        assert_eq!(m.classify(Samples::grey(205, 255)), CellState::Free);
    }

    #[test]
    fn classify_alpha_trinary_averages_scale_is_unknown() {
        let mut m = meta(GOOD).unwrap();
        // White, fully transparent: trinary averages (255*3 + 0)/4 = 191.25 -> p = 0.25 -> unknown.
        let px = Samples { r: 255, g: 255, b: 255, alpha: Some(0), grey: false, max: 255 };
        assert_eq!(m.classify(px), CellState::Unknown);
        m.mode = RosMapMode::Scale;
        assert_eq!(m.classify(px), CellState::Unknown);
        assert_eq!(m.classify(Samples { alpha: Some(255), ..px }), CellState::Free);
        assert_eq!(m.classify(Samples { alpha: Some(254), ..px }), CellState::Unknown);
    }

    #[test]
    fn classify_raw_keeps_only_0_and_100() {
        let mut m = meta(GOOD).unwrap();
        m.mode = RosMapMode::Raw;
        m.negate = true; // ignored in raw mode
        assert_eq!(m.classify(Samples::grey(0, 255)), CellState::Free);
        assert_eq!(m.classify(Samples::grey(100, 255)), CellState::Occupied);
        assert_eq!(m.classify(Samples::grey(255, 255)), CellState::Unknown);
        assert_eq!(m.classify(Samples::grey(50, 255)), CellState::Unknown);
        // 16-bit: 100/255 of full scale.
        assert_eq!(m.classify(Samples::grey(25700, 65535)), CellState::Occupied);
    }
}
