//! A GIF writer for mission animations: one global palette (the layer
//! colours exactly, the rest quantised with NeuQuant from sample frames),
//! and frame deltas — each frame after the first covers only the box of
//! pixels that changed, with unchanged pixels transparent, and is kept
//! (disposal "keep") so the next frame draws over it.
//!
//! The image crate's own GIF encoder quantises every frame separately and
//! always writes whole frames, so this writes through the `gif` crate.

use std::borrow::Cow;
use std::collections::HashMap;

use color_quant::NeuQuant;
use image::{Rgb, RgbImage};

use super::RenderError;

/// Palette index left transparent in delta frames.
const TRANSPARENT: u8 = 255;

/// A global palette of at most 255 colours (index 255 stays transparent).
struct Palette {
    colours: Vec<[u8; 3]>,
    lookup: HashMap<[u8; 3], u8>,
}

impl Palette {
    /// `fixed` colours first (kept exact), then every other colour of
    /// `samples` if they fit, else a NeuQuant palette of the samples.
    fn new(fixed: &[Rgb<u8>], samples: &[&RgbImage]) -> Self {
        let mut colours: Vec<[u8; 3]> = Vec::new();
        for c in fixed {
            if !colours.contains(&c.0) {
                colours.push(c.0);
            }
        }
        let room = usize::from(TRANSPARENT) - colours.len();
        let mut others: Vec<[u8; 3]> = Vec::new();
        let mut seen: std::collections::HashSet<[u8; 3]> = colours.iter().copied().collect();
        'collect: for image in samples {
            for p in image.pixels() {
                if seen.insert(p.0) {
                    others.push(p.0);
                    if others.len() > room {
                        break 'collect;
                    }
                }
            }
        }
        if others.len() <= room {
            colours.extend(others);
        } else {
            let rgba: Vec<u8> =
                samples.iter().flat_map(|i| i.pixels().flat_map(|p| [p.0[0], p.0[1], p.0[2], 255])).collect();
            let quant = NeuQuant::new(10, room, &rgba);
            colours.extend(quant.color_map_rgb().chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        }
        let lookup = colours.iter().enumerate().map(|(i, c)| (*c, i as u8)).collect();
        Self { colours, lookup }
    }

    /// The palette index of `colour`: exact when present, else the nearest.
    fn index(&mut self, colour: [u8; 3]) -> u8 {
        if let Some(i) = self.lookup.get(&colour) {
            return *i;
        }
        let distance = |c: &[u8; 3]| -> i32 { (0..3).map(|k| (i32::from(c[k]) - i32::from(colour[k])).pow(2)).sum() };
        let nearest = (0..self.colours.len()).min_by_key(|i| distance(&self.colours[*i])).unwrap_or(0) as u8;
        self.lookup.insert(colour, nearest);
        nearest
    }

    /// 256 RGB triples, flat (unused entries black).
    fn table(&self) -> Vec<u8> {
        let mut table: Vec<u8> = self.colours.iter().flatten().copied().collect();
        table.resize(256 * 3, 0);
        table
    }
}

/// Writes frames of one size into an in-memory GIF that loops forever.
pub(super) struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    palette: Palette,
    width: u16,
    height: u16,
    previous: Option<Vec<u8>>,
}

fn gif_error(err: impl std::fmt::Display) -> RenderError {
    RenderError::Gif(err.to_string())
}

impl GifWriter {
    /// A writer for `width × height` frames whose palette keeps `fixed`
    /// exact and covers the colours of `samples` (frames like the real ones).
    pub(super) fn new(width: u32, height: u32, fixed: &[Rgb<u8>], samples: &[&RgbImage]) -> Result<Self, RenderError> {
        let side = |v: u32| u16::try_from(v).map_err(|_| gif_error(format!("side of {v} pixels exceeds 65535")));
        let (width, height) = (side(width)?, side(height)?);
        let palette = Palette::new(fixed, samples);
        let mut encoder = gif::Encoder::new(Vec::new(), width, height, &palette.table()).map_err(gif_error)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
        Ok(Self { encoder, palette, width, height, previous: None })
    }

    /// Appends `image` (the writer's size) shown for `delay_cs` hundredths of a second.
    pub(super) fn push(&mut self, image: &RgbImage, delay_cs: u16) -> Result<(), RenderError> {
        if image.dimensions() != (u32::from(self.width), u32::from(self.height)) {
            return Err(gif_error(format!(
                "frame of {:?} pixels in a GIF of {}x{}",
                image.dimensions(),
                self.width,
                self.height
            )));
        }
        // Frames are mostly long runs of one colour: remember the last one.
        let mut last: Option<([u8; 3], u8)> = None;
        let indices: Vec<u8> = image
            .pixels()
            .map(|p| match last {
                Some((colour, index)) if colour == p.0 => index,
                _ => {
                    let index = self.palette.index(p.0);
                    last = Some((p.0, index));
                    index
                }
            })
            .collect();
        let w = usize::from(self.width);
        let mut frame = match &self.previous {
            None => gif::Frame {
                width: self.width,
                height: self.height,
                buffer: Cow::Borrowed(&indices),
                ..gif::Frame::default()
            },
            Some(previous) => {
                let changed = |i: usize| indices[i] != previous[i];
                let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
                for i in (0..indices.len()).filter(|i| changed(*i)) {
                    let (x, y) = (i % w, i / w);
                    (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
                }
                if x0 == usize::MAX {
                    // Nothing changed: one transparent pixel keeps the frame.
                    (x0, y0, x1, y1) = (0, 0, 0, 0);
                }
                let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let i = y * w + x;
                        buffer.push(if changed(i) { indices[i] } else { TRANSPARENT });
                    }
                }
                gif::Frame {
                    left: x0 as u16,
                    top: y0 as u16,
                    width: (x1 - x0 + 1) as u16,
                    height: (y1 - y0 + 1) as u16,
                    transparent: Some(TRANSPARENT),
                    buffer: Cow::Owned(buffer),
                    ..gif::Frame::default()
                }
            }
        };
        frame.delay = delay_cs;
        frame.dispose = gif::DisposalMethod::Keep;
        self.encoder.write_frame(&frame).map_err(gif_error)?;
        self.previous = Some(indices);
        Ok(())
    }

    /// The finished GIF file.
    pub(super) fn finish(self) -> Result<Vec<u8>, RenderError> {
        self.encoder.into_inner().map_err(gif_error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::AnimationDecoder;

    fn decode(bytes: &[u8]) -> Vec<image::Frame> {
        let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes)).unwrap();
        decoder.into_frames().collect_frames().unwrap()
    }

    #[test]
    fn delta_frames_decode_to_the_pictures_written() {
        let red = Rgb([255, 0, 0]);
        let a = RgbImage::from_fn(40, 30, |x, y| if (x + y) % 7 == 0 { Rgb([0, 0, 0]) } else { Rgb([255, 255, 255]) });
        let mut b = a.clone();
        for x in 10..20 {
            b.put_pixel(x, 12, red);
        }
        let mut writer = GifWriter::new(40, 30, &[red], &[&a]).unwrap();
        writer.push(&a, 10).unwrap();
        writer.push(&b, 10).unwrap();
        writer.push(&b, 10).unwrap();
        let bytes = writer.finish().unwrap();
        let frames = decode(&bytes);
        assert_eq!(frames.len(), 3);
        for (frame, want) in frames.iter().zip([&a, &b, &b]) {
            let got = image::DynamicImage::ImageRgba8(frame.buffer().clone()).to_rgb8();
            assert_eq!(&got, want);
            assert_eq!(frame.delay().numer_denom_ms(), (100, 1));
        }
    }

    #[test]
    fn many_colours_are_quantised_and_fixed_ones_stay_exact() {
        let image = RgbImage::from_fn(64, 64, |x, y| Rgb([(x * 4) as u8, (y * 4) as u8, 128]));
        let fixed = Rgb([255, 255, 0]);
        let mut palette = Palette::new(&[fixed], &[&image]);
        assert!(palette.colours.len() <= 255);
        assert_eq!(palette.index(fixed.0), 0);
        let index = usize::from(palette.index([100, 100, 128]));
        let near = palette.colours[index];
        assert!(near.iter().zip([100, 100, 128]).all(|(a, b)| (i32::from(*a) - b).abs() < 24), "{near:?}");
    }

    #[test]
    fn oversized_frames_are_errors() {
        assert!(matches!(GifWriter::new(70_000, 2, &[], &[]), Err(RenderError::Gif(_))));
        let mut writer = GifWriter::new(4, 4, &[], &[]).unwrap();
        assert!(writer.push(&RgbImage::new(5, 4), 1).is_err());
    }
}
