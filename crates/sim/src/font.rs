//! The bundled font: DejaVu Sans (`assets/fonts/`, Bitstream Vera licence
//! beside it), registered with plotters as its `sans-serif` family so that
//! captions and charts need no system font library.

use std::sync::OnceLock;

use plotters::style::{FontDesc, FontFamily, FontStyle};

/// DejaVu Sans, regular.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font once; `false` if it could not be parsed.
pub(crate) fn register() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS).is_ok())
}

/// The bundled font at `size_px` pixels, after registering it.
pub(crate) fn sans(size_px: f64) -> Result<FontDesc<'static>, String> {
    if !register() {
        return Err("the bundled DejaVu Sans font does not parse".into());
    }
    Ok(FontDesc::new(FontFamily::SansSerif, size_px, FontStyle::Normal))
}

/// Width and height of `text` in `font`, pixels.
pub(crate) fn text_size(font: &FontDesc<'_>, text: &str) -> Result<(u32, u32), String> {
    font.box_size(text).map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_font_parses_and_measures_text() {
        let font = sans(20.0).unwrap();
        let (short, h) = text_size(&font, "ab").unwrap();
        let (long, _) = text_size(&font, "abababab").unwrap();
        assert!(h > 5 && h < 40, "height {h}");
        assert!(long > 3 * short, "{long} vs {short}");
    }
}
