//! Pixel masks: which pixels a shape covers, composited with one colour
//! and one opacity. Shapes are given in continuous cells and drawn at
//! `scale` pixels per cell (pixel `(px, py)` has its centre at
//! `((px + 0.5) / scale, (py + 0.5) / scale)` cells).

use image::{Rgb, RgbImage};
use indoorsim_core::{Occupancy, OccupancyGrid, Point, Real};

/// A pixel mask: which pixels a shape covers, composited later with one
/// colour and one opacity (so overlapping strokes of one shape do not darken).
pub(crate) struct Mask {
    width: u32,
    height: u32,
    scale: Real,
    bits: Vec<bool>,
    /// Pixel box `[x0, x1) × [y0, y1)` that holds every set bit (`None`:
    /// nothing set), so painting a small shape does not scan the picture.
    touched: Option<(u32, u32, u32, u32)>,
}

impl Mask {
    pub(crate) fn new(width: u32, height: u32, scale: Real) -> Self {
        Self { width, height, scale, bits: vec![false; width as usize * height as usize], touched: None }
    }

    /// Widens [`Mask::touched`] to hold the pixel box `xs × ys`.
    fn touch(&mut self, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) {
        if xs.is_empty() || ys.is_empty() {
            return;
        }
        self.touched = Some(match self.touched {
            None => (xs.start, xs.end, ys.start, ys.end),
            Some((x0, x1, y0, y1)) => (x0.min(xs.start), x1.max(xs.end), y0.min(ys.start), y1.max(ys.end)),
        });
    }

    /// Pixel index range whose centres may lie within `reach` pixels of the
    /// world interval `[lo, hi]` along one axis of `size` pixels.
    fn span(&self, lo: Real, hi: Real, reach: Real, size: u32) -> std::ops::Range<u32> {
        let a = ((lo * self.scale - reach - 0.5).floor().max(0.0)) as u32;
        let b = ((hi * self.scale + reach + 0.5).ceil().max(0.0) as u32).min(size);
        a.min(b)..b
    }

    /// Sets every pixel whose centre satisfies `inside` (given in pixel
    /// coordinates), within the world box `[x0, x1] × [y0, y1]` widened by `reach` pixels.
    fn fill_where(&mut self, x0: Real, x1: Real, y0: Real, y1: Real, reach: Real, inside: impl Fn(Real, Real) -> bool) {
        let (ys, xs) = (self.span(y0, y1, reach, self.height), self.span(x0, x1, reach, self.width));
        self.touch(xs.clone(), ys.clone());
        for py in ys {
            for px in xs.clone() {
                if inside(px as Real + 0.5, py as Real + 0.5) {
                    self.bits[py as usize * self.width as usize + px as usize] = true;
                }
            }
        }
    }

    /// A segment from `a` to `b` (cells), `half_px` pixels either side.
    pub(crate) fn segment(&mut self, a: Point, b: Point, half_px: Real) {
        let s = self.scale;
        // Only the part that can reach a pixel: a beam of a 10⁷-cell sensor
        // on a small map is a few hundred pixels, not 10⁶ pieces.
        let margin = (half_px + 1.0) / s;
        let (w, h) = (self.width as Real / s, self.height as Real / s);
        let Some((a, b)) = clip(a, b, -margin, w + margin, -margin, h + margin) else { return };
        // Long segments in short pieces, so each bounding box stays small.
        let pieces = (((b - a).norm() * s) / 16.0).ceil().max(1.0) as usize;
        for i in 0..pieces {
            let p = a + (b - a) * (i as Real / pieces as Real);
            let q = a + (b - a) * ((i + 1) as Real / pieces as Real);
            let (px, py, qx, qy) = (p.x * s, p.y * s, q.x * s, q.y * s);
            let reach2 = half_px * half_px;
            self.fill_where(p.x.min(q.x), p.x.max(q.x), p.y.min(q.y), p.y.max(q.y), half_px, |x, y| {
                point_segment_distance2(x, y, px, py, qx, qy) <= reach2
            });
        }
    }

    /// A polyline through `points` (cells).
    pub(crate) fn polyline(&mut self, points: &[Point], half_px: Real) {
        if let [only] = points {
            self.disc(*only, half_px);
        }
        for w in points.windows(2) {
            self.segment(w[0], w[1], half_px);
        }
    }

    /// A filled disc around `c` (cells) of `radius_px` pixels.
    pub(crate) fn disc(&mut self, c: Point, radius_px: Real) {
        let (cx, cy) = (c.x * self.scale, c.y * self.scale);
        self.fill_where(c.x, c.x, c.y, c.y, radius_px, |x, y| {
            (x - cx).powi(2) + (y - cy).powi(2) <= radius_px * radius_px
        });
    }

    /// A ring around `c` (cells): radius `radius_px`, `half_px` either side.
    pub(crate) fn ring(&mut self, c: Point, radius_px: Real, half_px: Real) {
        let (cx, cy) = (c.x * self.scale, c.y * self.scale);
        self.fill_where(c.x, c.x, c.y, c.y, radius_px + half_px, |x, y| {
            ((x - cx).hypot(y - cy) - radius_px).abs() <= half_px
        });
    }

    /// A filled axis-aligned box, world `[x0, x1] × [y0, y1]` (cells).
    pub(crate) fn rect(&mut self, x0: Real, x1: Real, y0: Real, y1: Real) {
        let s = self.scale;
        self.fill_where(x0, x1, y0, y1, 0.0, |x, y| x >= x0 * s && x <= x1 * s && y >= y0 * s && y <= y1 * s);
    }

    /// Every pixel whose centre lies in a cell of `grid` for which `pick` holds.
    pub(crate) fn cells(&mut self, grid: &OccupancyGrid, pick: impl Fn(u8) -> bool) {
        let (gw, gh) = (Occupancy::width(grid), Occupancy::height(grid));
        self.touch(0..self.width, 0..self.height);
        let cols: Vec<usize> =
            (0..self.width).map(|px| (((px as Real + 0.5) / self.scale) as usize).min(gw.saturating_sub(1))).collect();
        let width = self.width as usize;
        for py in 0..self.height {
            let row = (((py as Real + 0.5) / self.scale) as usize).min(gh.saturating_sub(1));
            let cells = &grid.cells()[row * gw..][..gw];
            let bits = &mut self.bits[py as usize * width..][..width];
            for (bit, &col) in bits.iter_mut().zip(&cols) {
                if pick(cells[col]) {
                    *bit = true;
                }
            }
        }
    }

    /// Paints the covered pixels of `image` with `colour` at opacity `alpha` (0–1).
    pub(crate) fn paint(&self, image: &mut RgbImage, colour: Rgb<u8>, alpha: Real) {
        let Some((x0, x1, y0, y1)) = self.touched else { return };
        let alpha = alpha.clamp(0.0, 1.0);
        // The blend of every channel value with the colour, computed once.
        let mix: [[u8; 256]; 3] = std::array::from_fn(|k| {
            std::array::from_fn(|v| {
                let mixed = v as Real * (1.0 - alpha) + colour.0[k] as Real * alpha;
                mixed.round().clamp(0.0, 255.0) as u8
            })
        });
        for y in y0..y1 {
            let row = &self.bits[y as usize * self.width as usize..][..self.width as usize];
            for x in x0..x1 {
                if row[x as usize] {
                    let pixel = image.get_pixel_mut(x, y);
                    for k in 0..3 {
                        pixel.0[k] = mix[k][usize::from(pixel.0[k])];
                    }
                }
            }
        }
    }
}

/// The part of the segment `a`–`b` inside the box `[x0, x1] × [y0, y1]`
/// (Liang–Barsky), `None` when it misses the box.
fn clip(a: Point, b: Point, x0: Real, x1: Real, y0: Real, y1: Real) -> Option<(Point, Point)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0, 1.0);
    for (p, q) in [(-d.x, a.x - x0), (d.x, x1 - a.x), (-d.y, a.y - y0), (d.y, y1 - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = Real::max(t0, t);
            } else {
                t1 = Real::min(t1, t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: Real| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            a + d * t
        }
    };
    Some((at(t0), at(t1)))
}

/// Squared distance from `(x, y)` to the segment `(ax, ay)`–`(bx, by)`
/// (squared, so a stroke's test needs no square root).
fn point_segment_distance2(x: Real, y: Real, ax: Real, ay: Real, bx: Real, by: Real) -> Real {
    let (dx, dy) = (bx - ax, by - ay);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((x - ax) * dx + (y - ay) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (x - (ax + t * dx)).powi(2) + (y - (ay + t * dy)).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_segment_covers_the_pixels_its_clipped_part_covers() {
        let (mut long, mut short) = (Mask::new(40, 30, 2.0), Mask::new(40, 30, 2.0));
        long.segment(Point::new(3.0, 4.0), Point::new(3.0 + 1e7, 4.0 + 0.5e7), 0.5);
        short.segment(Point::new(3.0, 4.0), Point::new(3.0 + 40.0, 4.0 + 20.0), 0.5);
        assert_eq!(long.bits, short.bits);
        let mut outside = Mask::new(40, 30, 2.0);
        outside.segment(Point::new(-50.0, -5.0), Point::new(100.0, -5.0), 0.5);
        assert!(!outside.bits.iter().any(|&b| b) && outside.touched.is_none());
        assert!(clip(Point::new(1.0, 1.0), Point::new(2.0, 2.0), 0.0, 5.0, 0.0, 5.0).is_some());
    }

    #[test]
    fn segment_distance_matches_brute_force_sampling() {
        let (ax, ay, bx, by) = (1.0, 2.0, 7.0, -1.0);
        for &(x, y) in &[(0.0, 0.0), (4.0, 4.0), (9.0, -3.0), (3.0, 1.0)] {
            let brute = (0..=10_000)
                .map(|i| {
                    let t = i as Real / 10_000.0;
                    (x - (ax + t * (bx - ax))).hypot(y - (ay + t * (by - ay)))
                })
                .fold(Real::INFINITY, Real::min);
            assert!((point_segment_distance2(x, y, ax, ay, bx, by).sqrt() - brute).abs() < 1e-3);
        }
    }
}
