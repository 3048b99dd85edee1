//! The footer under a mission picture: a caption line (scenario, planner,
//! seed, outcome, plans, distance ratio) and a legend of the layers shown,
//! drawn with the bundled font. Caption pieces and legend entries flow left
//! to right and wrap onto more rows when the picture is narrow.

use image::{Rgb, RgbImage};
use plotters::prelude::{BitMapBackend, IntoDrawingArea, RGBColor, TextStyle};

use super::{
    BEAM_COLOUR, CONTROL_POINT_COLOUR, FREE_COLOUR, GLOBAL_COLOUR, GOAL_COLOUR, INFLATED_COLOUR, KNOWN_FREE_COLOUR,
    KNOWN_OCCUPIED_COLOUR, KNOWN_UNKNOWN_ALPHA, KNOWN_UNKNOWN_COLOUR, LOCAL_COLOUR, MOVER_COLOUR, MissionScene,
    ROBOT_COLOUR, ROUTE_COLOUR, RenderError, START_COLOUR, STOP_COLOUR, TEXT_COLOUR, TRAJECTORY_COLOUR, TREE_COLOUR,
};
use crate::font;
use crate::metrics::{RunMetrics, RunStatus};

/// What the caption line says about a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Caption {
    /// Scenario name.
    pub scenario: String,
    /// Planner name.
    pub planner: String,
    /// Mission seed.
    pub seed: u64,
    /// How the mission ended.
    pub outcome: RunStatus,
    /// Planner calls.
    pub plans: u64,
    /// Distance travelled / straight-line start–goal distance.
    pub distance_ratio: f64,
}

impl Caption {
    /// The caption of the mission that produced `record`.
    pub fn from_record(record: &RunMetrics) -> Self {
        Self {
            scenario: record.scenario.clone(),
            planner: record.planner.clone(),
            seed: record.seed,
            outcome: record.status,
            plans: record.plans,
            distance_ratio: record.distance_ratio,
        }
    }

    /// The caption line; pieces are separated by `" · "`.
    ///
    /// ```
    /// use indoorsim_sim::{RunMetrics, render::Caption};
    /// let mut record = RunMetrics::new("A", "rrt-star", 0, 42);
    /// record.plans = 3;
    /// record.distance_ratio = 1.234;
    /// assert_eq!(
    ///     Caption::from_record(&record).text(),
    ///     "scenario A · rrt-star · seed 42 · planner_failed · 3 plans · distance ratio 1.23"
    /// );
    /// ```
    pub fn text(&self) -> String {
        format!(
            "scenario {} · {} · seed {} · {} · {} plan{} · distance ratio {:.2}",
            self.scenario,
            self.planner,
            self.seed,
            self.outcome.as_str(),
            self.plans,
            if self.plans == 1 { "" } else { "s" },
            self.distance_ratio
        )
    }
}

/// One legend entry: a colour swatch and its label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegendEntry {
    /// Swatch colour (as it appears on the picture).
    pub colour: Rgb<u8>,
    /// What the colour shows.
    pub label: &'static str,
}

/// `colour` blended over white at opacity `alpha`, as a faint layer looks.
fn faint(colour: Rgb<u8>, alpha: f64) -> Rgb<u8> {
    Rgb(std::array::from_fn(|k| {
        (f64::from(FREE_COLOUR.0[k]) * (1.0 - alpha) + f64::from(colour.0[k]) * alpha).round() as u8
    }))
}

/// The legend of the layers `scene` shows (the tree, movers and beams only
/// when present).
pub fn legend_for(scene: &MissionScene<'_>) -> Vec<LegendEntry> {
    let entry = |colour, label| LegendEntry { colour, label };
    let mut legend = vec![entry(START_COLOUR, "start"), entry(GOAL_COLOUR, "goal")];
    legend.push(entry(TRAJECTORY_COLOUR, "trajectory"));
    legend.push(entry(ROUTE_COLOUR, "routes"));
    legend.push(entry(CONTROL_POINT_COLOUR, "control points"));
    if scene.tree.is_some() {
        legend.push(entry(faint(TREE_COLOUR, 0.6), "last tree"));
    }
    if scene.local_map.knowledge().is_some() {
        legend.push(entry(KNOWN_OCCUPIED_COLOUR, "occupied"));
        legend.push(entry(KNOWN_FREE_COLOUR, "free"));
        legend.push(entry(faint(KNOWN_UNKNOWN_COLOUR, KNOWN_UNKNOWN_ALPHA), "unknown"));
    } else {
        legend.push(entry(LOCAL_COLOUR, "seen"));
        legend.push(entry(GLOBAL_COLOUR, "unseen"));
    }
    legend.push(entry(faint(INFLATED_COLOUR, 0.3), "margin"));
    if !scene.stops.is_empty() {
        legend.push(entry(STOP_COLOUR, "stops"));
    }
    legend.push(entry(ROBOT_COLOUR, "robot"));
    if !scene.movers.is_empty() {
        legend.push(entry(MOVER_COLOUR, "movers"));
    }
    if !scene.people.is_empty() {
        legend.push(entry(super::PERSON_COLOUR, "people"));
    }
    if scene.beams.is_some() {
        legend.push(entry(faint(BEAM_COLOUR, 0.5), "beams"));
    }
    legend
}

/// One placed piece of the footer, position relative to the footer's top-left.
enum Placed {
    Text { x: i32, y: i32, text: String },
    Swatch { x: i32, y: i32, size: u32, colour: Rgb<u8> },
}

/// Where everything in a footer of `width` pixels goes.
struct Layout {
    font_px: f64,
    height: u32,
    placed: Vec<Placed>,
}

impl Layout {
    fn new(width: u32, caption: &str, legend: &[LegendEntry]) -> Result<Self, RenderError> {
        // About 50 characters per picture width, 11–22 pixels.
        let font_px = (f64::from(width) / 50.0).clamp(11.0, 22.0);
        let font = font::sans(font_px).map_err(RenderError::Text)?;
        let measure = |text: &str| font::text_size(&font, text).map(|(w, _)| w as i32).map_err(RenderError::Text);
        let pad = (font_px * 0.6) as i32;
        let row = (font_px * 1.6).ceil() as i32;
        let mut flow = Flow { x: pad, y: pad, left: pad, right: width as i32 - pad, row, placed: Vec::new() };
        let separator = measure(" · ")?;
        for (i, piece) in caption.split(" · ").enumerate() {
            let w = measure(piece)?;
            if i > 0 {
                if flow.fits(separator + w) {
                    flow.placed.push(Placed::Text { x: flow.x, y: flow.y, text: " · ".into() });
                    flow.x += separator;
                } else {
                    flow.newline();
                }
            }
            flow.placed.push(Placed::Text { x: flow.x, y: flow.y, text: piece.to_string() });
            flow.x += w;
        }
        if !caption.is_empty() {
            flow.newline();
        }
        let swatch = (font_px * 0.8) as i32;
        let gap = (font_px * 0.4) as i32;
        let spacing = font_px as i32;
        for entry in legend {
            let w = swatch + gap + measure(entry.label)?;
            if flow.x > flow.left && !flow.fits(w) {
                flow.newline();
            }
            let swatch_y = flow.y + (font_px * 0.15) as i32;
            flow.placed.push(Placed::Swatch { x: flow.x, y: swatch_y, size: swatch as u32, colour: entry.colour });
            flow.placed.push(Placed::Text { x: flow.x + swatch + gap, y: flow.y, text: entry.label.to_string() });
            flow.x += w + spacing;
        }
        let used = if flow.x > flow.left { flow.y + row } else { flow.y };
        Ok(Self { font_px, height: (used + pad - (row - font_px as i32)).max(1) as u32, placed: flow.placed })
    }
}

/// A left-to-right cursor that wraps at the right margin.
struct Flow {
    x: i32,
    y: i32,
    left: i32,
    right: i32,
    row: i32,
    placed: Vec<Placed>,
}

impl Flow {
    fn fits(&self, width: i32) -> bool {
        self.x + width <= self.right
    }

    fn newline(&mut self) {
        self.x = self.left;
        self.y += self.row;
    }
}

/// Height in pixels of the footer [`with_footer`] adds under a `width`-pixel
/// picture of `scene` with `caption`.
pub fn footer_height(width: u32, caption: &str, scene: &MissionScene<'_>) -> Result<u32, RenderError> {
    Ok(Layout::new(width, caption, &legend_for(scene))?.height)
}

/// `map` with a footer below it: `caption` (pieces separated by `" · "`)
/// and then `legend`, wrapped to the picture's width.
pub fn with_footer(map: &RgbImage, caption: &str, legend: &[LegendEntry]) -> Result<RgbImage, RenderError> {
    let (width, map_height) = map.dimensions();
    let layout = Layout::new(width, caption, legend)?;
    let height = map_height.checked_add(layout.height).ok_or(RenderError::BadSize {
        width: u64::from(width),
        height: u64::from(map_height) + u64::from(layout.height),
        max: super::MAX_RENDER_PIXELS,
    })?;
    let mut image = RgbImage::from_pixel(width, height, FREE_COLOUR);
    image::imageops::replace(&mut image, map, 0, 0);
    // A thin rule between map and footer.
    for x in 0..width {
        image.put_pixel(x, map_height, GLOBAL_COLOUR);
    }
    let top = map_height as i32;
    for placed in &layout.placed {
        if let Placed::Swatch { x, y, size, colour } = placed {
            for dy in 0..*size {
                for dx in 0..*size {
                    let (px, py) = ((*x).max(0) as u32 + dx, (top + *y).max(0) as u32 + dy);
                    if px < width && py < height {
                        image.put_pixel(px, py, *colour);
                    }
                }
            }
        }
    }
    let font = font::sans(layout.font_px).map_err(RenderError::Text)?;
    let [r, g, b] = TEXT_COLOUR.0;
    let ink = RGBColor(r, g, b);
    let style = TextStyle::from(font).color(&ink);
    let area = BitMapBackend::with_buffer(&mut image, (width, height)).into_drawing_area();
    for placed in &layout.placed {
        if let Placed::Text { x, y, text } = placed {
            area.draw_text(text, &style, (*x, top + *y)).map_err(|err| RenderError::Text(err.to_string()))?;
        }
    }
    area.present().map_err(|err| RenderError::Text(err.to_string()))?;
    drop(area);
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dark_pixels(image: &RgbImage, from_row: u32) -> usize {
        image.enumerate_pixels().filter(|(_, y, p)| *y > from_row && p.0.iter().all(|c| *c < 120)).count()
    }

    #[test]
    fn footer_holds_caption_and_legend_below_the_map() {
        let map = RgbImage::from_pixel(400, 100, Rgb([10, 200, 10]));
        let legend = [LegendEntry { colour: START_COLOUR, label: "start" }];
        let image = with_footer(&map, "scenario A · rrt · seed 1", &legend).unwrap();
        assert_eq!(image.width(), 400);
        assert!(image.height() > 130, "room for two rows: {}", image.height());
        assert_eq!(*image.get_pixel(5, 5), Rgb([10, 200, 10]), "the map is unchanged at the top");
        assert!(dark_pixels(&image, 101) > 50, "text is drawn");
        assert!(image.pixels().any(|p| *p == START_COLOUR), "the swatch is drawn");
    }

    #[test]
    fn narrow_pictures_wrap_onto_more_rows() {
        let legend = [LegendEntry { colour: START_COLOUR, label: "start" }; 8];
        let caption = "scenario A · rrt-star · seed 42 · reached · 3 plans · distance ratio 1.23";
        let wide = Layout::new(2000, caption, &legend).unwrap();
        let narrow = Layout::new(200, caption, &legend).unwrap();
        let rows = |layout: &Layout| {
            let mut ys: Vec<i32> = layout
                .placed
                .iter()
                .map(|p| match p {
                    Placed::Text { y, .. } => *y,
                    Placed::Swatch { .. } => i32::MIN,
                })
                .filter(|y| *y != i32::MIN)
                .collect();
            ys.dedup();
            ys.len()
        };
        assert_eq!(rows(&wide), 2, "caption row and legend row");
        assert!(rows(&narrow) > 3, "{} rows", rows(&narrow));
        for placed in &narrow.placed {
            if let Placed::Swatch { x, size, .. } = placed {
                assert!(*x + *size as i32 <= 200, "swatch inside the picture");
            }
        }
    }
}
