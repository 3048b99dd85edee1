//! Plain image maps: PNG, PGM/PPM/PNM and BMP, grey or colour, with or without
//! alpha, 8 or 16 bits per sample. One pixel becomes one cell (image row 0 =
//! grid row 0, the top of the map).
//!
//! # Pixel rule
//!
//! With `max` the largest sample value of the image's bit depth (255 or 65535):
//!
//! 1. **Alpha below 50 % ⇒ free.** A pixel with alpha `a` where `2·a < max`
//!    (8-bit: `a ≤ 127`) is free whatever its colour — transparent areas are
//!    open floor.
//! 2. **Luminance below 50 % ⇒ occupied.** Otherwise the luma
//!    `Y = 0.2126·R + 0.7152·G + 0.0722·B` (the Rec. 709 weights that
//!    [`image`]'s grey conversion uses, applied to the stored, gamma-encoded
//!    samples; a grey pixel's luma is its grey value) is compared exactly, in
//!    integers: occupied iff `2·Y < max`. For 8-bit images that is
//!    `Y ≤ 127` (grey 127 is occupied, 128 free); for 16-bit, `Y ≤ 32767`.
//! 3. Everything else is free. Plain images never produce unknown cells.
//!
//! PNM files with a `maxval` other than 255/65535 are rescaled by the decoder
//! to the full 8- or 16-bit range before the rule is applied.
//!
//! # Safety against hostile files
//!
//! The decoder runs under [`::image::Limits`] derived from the cell limit
//! (longest side and total allocation), and the header's dimensions are checked
//! against the cell limit before any pixel buffer is allocated. 0×0 images are
//! [`MapError::Empty`].

use std::io::BufReader;
use std::path::Path;

use ::image::{DynamicImage, ImageDecoder, ImageError, ImageFormat, ImageReader, Limits};

use super::OccupancyGrid;
use super::load::{LoadOptions, check_size, io_error, open_input};
use crate::error::MapError;
use crate::grid::CellState;

/// Loads an image file as a binary map (free/occupied) by the pixel rule in
/// the module docs.
///
/// The format is taken from the file's contents, falling back to its
/// extension. Errors: [`MapError::NotFound`] / [`MapError::Io`] when the file
/// cannot be read, [`MapError::Image`] when it does not decode,
/// [`MapError::Empty`] for 0×0 images and [`MapError::TooLarge`] when
/// `width × height` exceeds `options.cell_limit()`.
///
/// ```no_run
/// use indoorsim_core::grid::image::load_image;
/// use indoorsim_core::grid::load::LoadOptions;
/// let grid = load_image("maps/scenario_a.png", &LoadOptions::default()).unwrap();
/// println!("{:?}", grid.counts());
/// ```
pub fn load_image(path: impl AsRef<Path>, options: &LoadOptions) -> Result<OccupancyGrid, MapError> {
    let path = path.as_ref();
    plain_grid(&decode(path, options.cell_limit())?, path)
}

/// The state of one pixel under the plain-image rule (module docs).
///
/// ```
/// use indoorsim_core::CellState;
/// use indoorsim_core::grid::image::{plain_rule, Samples};
/// assert_eq!(plain_rule(Samples::grey(127, 255)), CellState::Occupied);
/// assert_eq!(plain_rule(Samples::grey(128, 255)), CellState::Free);
/// // Black but transparent: free.
/// assert_eq!(plain_rule(Samples { alpha: Some(100), ..Samples::grey(0, 255) }), CellState::Free);
/// ```
pub fn plain_rule(s: Samples) -> CellState {
    let max = u64::from(s.max);
    if let Some(alpha) = s.alpha
        && 2 * u64::from(alpha) < max
    {
        return CellState::Free;
    }
    // Luma times 10,000, exact in integers.
    let luma_e4 = 2126 * u64::from(s.r) + 7152 * u64::from(s.g) + 722 * u64::from(s.b);
    if 2 * luma_e4 < max * 10_000 { CellState::Occupied } else { CellState::Free }
}

/// The samples of one decoded pixel at the image's own bit depth.
///
/// Grey pixels have `r == g == b` and `grey == true`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Samples {
    /// Red (or grey) sample, `0..=max`.
    pub r: u32,
    /// Green (or grey) sample, `0..=max`.
    pub g: u32,
    /// Blue (or grey) sample, `0..=max`.
    pub b: u32,
    /// Alpha sample `0..=max` (`max` = opaque) when the image has an alpha channel.
    pub alpha: Option<u32>,
    /// Whether the image is a grey-level image (one colour channel).
    pub grey: bool,
    /// The largest sample value: 255 for 8-bit images, 65535 for 16-bit ones.
    pub max: u32,
}

impl Samples {
    /// An opaque grey pixel of value `value` out of `max`.
    ///
    /// ```
    /// use indoorsim_core::grid::image::Samples;
    /// let s = Samples::grey(205, 255);
    /// assert_eq!((s.r, s.g, s.b, s.alpha), (205, 205, 205, None));
    /// ```
    pub fn grey(value: u32, max: u32) -> Self {
        Self { r: value, g: value, b: value, alpha: None, grey: true, max }
    }
}

/// Opens and decodes an image under limits derived from `cell_limit`, checking
/// the header's dimensions before the pixels are decoded.
pub(crate) fn decode(path: &Path, cell_limit: u64) -> Result<DynamicImage, MapError> {
    let file = open_input(path)?;
    decode_from(BufReader::new(file), path, cell_limit)
}

/// Decodes an image from `reader`; `path` names it in errors and hints the
/// format by its extension.
fn decode_from<R: std::io::BufRead + std::io::Seek>(
    reader: R,
    path: &Path,
    cell_limit: u64,
) -> Result<DynamicImage, MapError> {
    let mut reader = ImageReader::new(reader);
    if let Ok(format) = ImageFormat::from_path(path) {
        reader.set_format(format);
    }
    let mut reader = reader.with_guessed_format().map_err(|e| io_error(path, &e))?;
    if reader.format().is_none() {
        return Err(MapError::Image { path: path.to_path_buf(), message: "unrecognised image format".into() });
    }
    reader.limits(limits_for(cell_limit));
    let decoder = reader.into_decoder().map_err(|e| image_error(path, e))?;
    let (width, height) = decoder.dimensions();
    check_size(path, width as usize, height as usize, cell_limit)?;
    DynamicImage::from_decoder(decoder).map_err(|e| image_error(path, e))
}

/// Decodes an in-memory image (a map compiled into the binary) by the same
/// pixel rule as [`load_image`]; `label` names it in errors.
///
/// ```
/// use indoorsim_core::grid::image::decode_image_bytes;
/// use indoorsim_core::grid::load::LoadOptions;
/// let err = decode_image_bytes(b"not an image", "built-in/x.png", &LoadOptions::default()).unwrap_err();
/// assert!(err.to_string().contains("built-in/x.png"));
/// ```
pub fn decode_image_bytes(
    bytes: &[u8],
    label: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<OccupancyGrid, MapError> {
    let path = label.as_ref();
    plain_grid(&decode_from(std::io::Cursor::new(bytes), path, options.cell_limit())?, path)
}

/// A decoded image as a binary map by the plain-image rule; `path` names it
/// in the error for an empty image.
fn plain_grid(image: &DynamicImage, path: &Path) -> Result<OccupancyGrid, MapError> {
    let (width, height) = (image.width() as usize, image.height() as usize);
    let cells = classify(image, plain_rule);
    OccupancyGrid::from_cells(width, height, cells).map_err(|_| MapError::Empty {
        path: path.to_path_buf(),
        width,
        height,
    })
}

/// Decoder limits for a map of at most `cell_limit` cells: no side longer
/// than the limit, and at most 8 bytes per cell (RGBA, 16 bit) plus 1 MiB of
/// decoder scratch space.
fn limits_for(cell_limit: u64) -> Limits {
    let mut limits = Limits::default();
    let side = u32::try_from(cell_limit.max(1)).unwrap_or(u32::MAX);
    limits.max_image_width = Some(side);
    limits.max_image_height = Some(side);
    limits.max_alloc = Some(cell_limit.saturating_mul(8).saturating_add(1 << 20));
    limits
}

/// Converts a decoder error into a [`MapError::Image`] naming `path`, on one line.
fn image_error(path: &Path, error: ImageError) -> MapError {
    let message = match &error {
        ImageError::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            "unexpected end of file (truncated image)".to_string()
        }
        _ => error.to_string(),
    };
    MapError::Image { path: path.to_path_buf(), message: one_line(&message) }
}

/// Collapses a possibly multi-line message into one line.
pub(crate) fn one_line(message: &str) -> String {
    message.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ")
}

/// Applies `rule` to every pixel (row-major, top row first) and returns the
/// canonical cell values.
pub(crate) fn classify(image: &DynamicImage, rule: impl Fn(Samples) -> CellState) -> Vec<u8> {
    match image {
        DynamicImage::ImageLuma8(buf) => map_pixels(buf.as_raw(), 1, true, false, 255, rule),
        DynamicImage::ImageLumaA8(buf) => map_pixels(buf.as_raw(), 2, true, true, 255, rule),
        DynamicImage::ImageRgb8(buf) => map_pixels(buf.as_raw(), 3, false, false, 255, rule),
        DynamicImage::ImageRgba8(buf) => map_pixels(buf.as_raw(), 4, false, true, 255, rule),
        DynamicImage::ImageLuma16(buf) => map_pixels(buf.as_raw(), 1, true, false, 65535, rule),
        DynamicImage::ImageLumaA16(buf) => map_pixels(buf.as_raw(), 2, true, true, 65535, rule),
        DynamicImage::ImageRgb16(buf) => map_pixels(buf.as_raw(), 3, false, false, 65535, rule),
        DynamicImage::ImageRgba16(buf) => map_pixels(buf.as_raw(), 4, false, true, 65535, rule),
        // Float images (not produced by the enabled decoders) and future
        // variants: go through 16-bit RGBA, keeping whether alpha existed.
        other => {
            let has_alpha = other.color().has_alpha();
            let rgba = other.to_rgba16();
            let rule = |mut s: Samples| {
                if !has_alpha {
                    s.alpha = None;
                }
                rule(s)
            };
            map_pixels(rgba.as_raw(), 4, false, true, 65535, rule)
        }
    }
}

/// Runs `rule` over interleaved samples with `channels` per pixel.
fn map_pixels<T: Copy + Into<u32>>(
    samples: &[T],
    channels: usize,
    grey: bool,
    has_alpha: bool,
    max: u32,
    rule: impl Fn(Samples) -> CellState,
) -> Vec<u8> {
    samples
        .chunks_exact(channels)
        .map(|px| {
            let (r, g, b) = if grey {
                let v = px[0].into();
                (v, v, v)
            } else {
                (px[0].into(), px[1].into(), px[2].into())
            };
            let alpha = has_alpha.then(|| px[channels - 1].into());
            rule(Samples { r, g, b, alpha, grey, max }) as u8
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: the rule written with floats.
    fn reference(r: u32, g: u32, b: u32, alpha: Option<u32>, max: u32) -> CellState {
        let m = f64::from(max);
        if alpha.is_some_and(|a| f64::from(a) / m < 0.5) {
            return CellState::Free;
        }
        let y = (0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b)) / m;
        if y < 0.5 { CellState::Occupied } else { CellState::Free }
    }

    #[test]
    fn plain_rule_grey_8bit_threshold_is_128() {
        for v in 0..=255u32 {
            let expected = if v < 128 { CellState::Occupied } else { CellState::Free };
            assert_eq!(plain_rule(Samples::grey(v, 255)), expected, "grey {v}");
        }
    }

    #[test]
    fn plain_rule_grey_16bit_threshold_is_32768() {
        assert_eq!(plain_rule(Samples::grey(32767, 65535)), CellState::Occupied);
        assert_eq!(plain_rule(Samples::grey(32768, 65535)), CellState::Free);
    }

    #[test]
    fn plain_rule_alpha_threshold_is_128() {
        let black = Samples::grey(0, 255);
        assert_eq!(plain_rule(Samples { alpha: Some(127), ..black }), CellState::Free);
        assert_eq!(plain_rule(Samples { alpha: Some(128), ..black }), CellState::Occupied);
    }

    proptest::proptest! {
        #[test]
        fn plain_rule_matches_float_reference(r in 0u32..=255, g in 0u32..=255, b in 0u32..=255,
                                              a in proptest::option::of(0u32..=255)) {
            let s = Samples { r, g, b, alpha: a, grey: false, max: 255 };
            // Skip the measure-zero float ties where y is within rounding of 0.5.
            let y = (0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b)) / 255.0;
            proptest::prop_assume!((y - 0.5).abs() > 1e-9);
            proptest::prop_assert_eq!(plain_rule(s), reference(r, g, b, a, 255));
        }
    }

    #[test]
    fn classify_rgba_image_keeps_row_major_order() {
        let mut img = ::image::RgbaImage::new(2, 2);
        img.put_pixel(1, 0, ::image::Rgba([0, 0, 0, 255])); // black, opaque: occupied
        img.put_pixel(0, 1, ::image::Rgba([0, 0, 0, 0])); // black, transparent: free
        img.put_pixel(0, 0, ::image::Rgba([255, 255, 255, 255]));
        img.put_pixel(1, 1, ::image::Rgba([255, 0, 0, 255])); // red: luma 54 -> occupied
        let cells = classify(&DynamicImage::ImageRgba8(img), plain_rule);
        assert_eq!(cells, vec![0, 1, 0, 1]);
    }

    #[test]
    fn limits_for_tiny_limit_is_strict() {
        let limits = limits_for(16);
        assert_eq!(limits.max_image_width, Some(16));
        assert_eq!(limits.max_alloc, Some(16 * 8 + (1 << 20)));
        assert_eq!(limits_for(u64::MAX).max_image_width, Some(u32::MAX));
    }
}
