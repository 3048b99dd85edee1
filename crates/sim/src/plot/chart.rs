//! Drawing grouped bar charts with plotters, into a PNG or an SVG.

use std::io::Cursor;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::{
    BitMapBackend, ChartBuilder, Color, DrawingArea, DrawingBackend, IntoDrawingArea, PathElement, RGBColor, Rectangle,
    SVGBackend, SeriesLabelPosition, TextStyle,
};
use plotters::prelude::{Cartesian2d, ChartContext};

use super::{Bar, ChartFormat, PlotError, PlotMetric};
use crate::font;
use crate::summary::BenchSummary;

/// Bar colours, one per scenario (cycled).
pub(crate) const SCENARIO_COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Error bars and text.
pub(crate) const INK: RGBColor = RGBColor(30, 30, 30);

/// Size in pixels of a chart of `panels` metrics: 960 × 600 for one, a
/// grid of 600 × 450 panels (three per row) plus a title band otherwise.
///
/// ```
/// use indoorsim_sim::plot::chart_size;
/// assert_eq!(chart_size(1), (960, 600));
/// assert_eq!(chart_size(6), (1800, 960));
/// ```
pub fn chart_size(panels: usize) -> (u32, u32) {
    if panels <= 1 {
        return (960, 600);
    }
    let columns = panels.min(3) as u32;
    let rows = panels.div_ceil(3) as u32;
    (600 * columns, 450 * rows + 60)
}

/// The groups to chart: planners and scenarios in first-appearance order.
struct Groups<'a> {
    planners: Vec<&'a str>,
    scenarios: Vec<&'a str>,
    summaries: &'a [BenchSummary],
}

impl<'a> Groups<'a> {
    fn new(summaries: &'a [BenchSummary]) -> Self {
        let mut planners: Vec<&str> = Vec::new();
        let mut scenarios: Vec<&str> = Vec::new();
        for s in summaries {
            if !planners.contains(&s.label()) {
                planners.push(s.label());
            }
            if !scenarios.contains(&s.scenario.as_str()) {
                scenarios.push(&s.scenario);
            }
        }
        Self { planners, scenarios, summaries }
    }

    fn bar(&self, planner: &str, scenario: &str, metric: PlotMetric) -> Option<Bar> {
        self.summaries.iter().find(|s| s.label() == planner && s.scenario == scenario).and_then(|s| metric.bar(s))
    }

    fn runs(&self) -> u64 {
        self.summaries.iter().map(|s| s.runs).max().unwrap_or(0)
    }
}

/// Charts `metrics` (one panel each; several in a grid of three per row,
/// under an overall title) of `summaries`, encoded as `format`.
///
/// Errors: no metric or no summary ([`PlotError::Empty`]), or a drawing
/// failure.
pub fn plot_summaries(
    summaries: &[BenchSummary],
    metrics: &[PlotMetric],
    format: ChartFormat,
) -> Result<Vec<u8>, PlotError> {
    if metrics.is_empty() {
        return Err(PlotError::Empty("no metric"));
    }
    if summaries.is_empty() {
        return Err(PlotError::Empty("no summaries"));
    }
    let groups = Groups::new(summaries);
    let (width, height) = chart_size(metrics.len());
    match format {
        ChartFormat::Png => {
            let mut buffer = vec![0u8; width as usize * height as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
                draw(&root, &groups, metrics)?;
                root.present().map_err(draw_error)?;
            }
            let image = image::RgbImage::from_raw(width, height, buffer)
                .ok_or_else(|| PlotError::Draw("pixel buffer of the wrong size".into()))?;
            let mut bytes = Vec::new();
            image.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png).map_err(draw_error)?;
            Ok(bytes)
        }
        ChartFormat::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
                draw(&root, &groups, metrics)?;
                root.present().map_err(draw_error)?;
            }
            Ok(text.into_bytes())
        }
    }
}

pub(crate) fn draw_error(err: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(err.to_string())
}

pub(crate) fn style(size_px: f64) -> Result<TextStyle<'static>, PlotError> {
    Ok(TextStyle::from(font::sans(size_px).map_err(PlotError::Draw)?).color(&INK))
}

/// The whole chart: one panel, or a titled grid.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    groups: &Groups<'_>,
    metrics: &[PlotMetric],
) -> Result<(), PlotError> {
    root.fill(&RGBColor(255, 255, 255)).map_err(draw_error)?;
    let note = "mean ± 95 % CI over successful runs; success rate over all runs";
    if let [metric] = metrics {
        let what = match metric {
            PlotMetric::SuccessRate => "share of all runs",
            _ => "mean ± 95 % CI over successful runs",
        };
        return panel(root, groups, *metric, &format!("{} ({what})", metric.title()));
    }
    let title = format!(
        "indoorsim bench: scenario{} {} · {} runs per planner · {note}",
        if groups.scenarios.len() == 1 { "" } else { "s" },
        groups.scenarios.join(", "),
        groups.runs()
    );
    let body = root.titled(&title, style(24.0)?).map_err(draw_error)?;
    let rows = metrics.len().div_ceil(3);
    let cells = body.split_evenly((rows, metrics.len().min(3)));
    for (cell, metric) in cells.iter().zip(metrics) {
        panel(cell, groups, *metric, metric.title())?;
    }
    Ok(())
}

/// One grouped bar chart of `metric`.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    groups: &Groups<'_>,
    metric: PlotMetric,
    title: &str,
) -> Result<(), PlotError> {
    let planners = &groups.planners;
    let scenarios = &groups.scenarios;
    let bars: Vec<Vec<Option<Bar>>> =
        planners.iter().map(|p| scenarios.iter().map(|s| groups.bar(p, s, metric)).collect()).collect();
    let highest = bars.iter().flatten().flatten().map(|b| b.value + b.error.unwrap_or(0.0)).fold(0.0, f64::max);
    let top = match metric {
        // Room for the legend above a full bar, ticks up to 100 % only.
        PlotMetric::SuccessRate => 119.0,
        _ if highest > 0.0 && highest.is_finite() => highest * 1.2,
        _ => 1.0,
    };
    let mut chart = planner_chart(area, planners, title, metric.axis_label(), 0.0..top)?;
    let slot = 0.8 / scenarios.len() as f64;
    for (si, scenario) in scenarios.iter().enumerate() {
        let colour = SCENARIO_COLOURS[si % SCENARIO_COLOURS.len()];
        let placed: Vec<(f64, Bar)> = bars
            .iter()
            .enumerate()
            .filter_map(|(pi, row)| row[si].map(|b| (pi as f64 - 0.4 + slot * (si as f64 + 0.5), b)))
            .collect();
        chart
            .draw_series(
                placed.iter().map(|(x, b)| {
                    Rectangle::new([(x - slot * 0.45, 0.0), (x + slot * 0.45, b.value)], colour.filled())
                }),
            )
            .map_err(draw_error)?
            .label(*scenario)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled()));
        let cap = slot * 0.15;
        let whiskers = placed.iter().filter_map(|(x, b)| b.error.map(|e| (*x, b.value, e))).flat_map(|(x, v, e)| {
            let (lo, hi) = ((v - e).max(0.0), v + e);
            [
                PathElement::new(vec![(x, lo), (x, hi)], INK.stroke_width(1)),
                PathElement::new(vec![(x - cap, lo), (x + cap, lo)], INK.stroke_width(1)),
                PathElement::new(vec![(x - cap, hi), (x + cap, hi)], INK.stroke_width(1)),
            ]
        });
        chart.draw_series(whiskers).map_err(draw_error)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(INK)
        .background_style(RGBColor(255, 255, 255).mix(0.85))
        .label_font(style(14.0)?)
        .draw()
        .map_err(draw_error)?;
    Ok(())
}

/// A chart with one slot per planner along x (labelled with its name at
/// `0, 1, …`) and `y` along y, its caption, axes and mesh drawn: the bar
/// charts' and the report's box plots' common frame.
pub(crate) fn planner_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    planners: &[&str],
    title: &str,
    axis_label: &str,
    y: std::ops::Range<f64>,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, PlotError> {
    let n = planners.len() as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(title, style(20.0)?)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.5..n - 0.5, y)
        .map_err(draw_error)?;
    let label = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 {
            planners.get(i as usize).map_or_else(String::new, |p| p.to_string())
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(RGBColor(255, 255, 255))
        .x_labels(planners.len())
        .x_desc("planner")
        .y_desc(axis_label)
        .x_label_formatter(&label)
        .y_label_formatter(&|v: &f64| tick(*v))
        .label_style(style(14.0)?)
        .axis_desc_style(style(15.0)?)
        .draw()
        .map_err(draw_error)?;
    Ok(chart)
}

/// A tick label: at most three decimals, trailing zeros dropped.
pub(crate) fn tick(v: f64) -> String {
    let text = format!("{v:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{RunMetrics, RunStatus};
    use crate::summary::summarize;

    fn summaries() -> Vec<BenchSummary> {
        let mut runs = Vec::new();
        for (scenario, planner, plans) in [
            ("A", "rrt", 2),
            ("A", "rrt", 4),
            ("B", "rrt", 1),
            ("A", "rrt-star", 3),
            ("B", "rrt-star", 5),
            ("B", "rrt-star", 7),
        ] {
            let mut run = RunMetrics::new(scenario, planner, 0, 1);
            run.status = RunStatus::Reached;
            run.plans = plans;
            run.distance_ratio = 1.0 + plans as f64 / 10.0;
            runs.push(run);
        }
        summarize(&runs)
    }

    fn decode(bytes: &[u8]) -> image::RgbImage {
        image::load_from_memory_with_format(bytes, image::ImageFormat::Png).unwrap().to_rgb8()
    }

    #[test]
    fn one_metric_is_one_panel_with_a_colour_per_scenario() {
        let image = decode(&plot_summaries(&summaries(), &[PlotMetric::Plans], ChartFormat::Png).unwrap());
        assert_eq!(image.dimensions(), chart_size(1));
        for colour in &SCENARIO_COLOURS[..2] {
            let count = image.pixels().filter(|p| p.0 == [colour.0, colour.1, colour.2]).count();
            assert!(count > 500, "bars of {colour:?}: {count} pixels");
        }
        let third = SCENARIO_COLOURS[2];
        assert!(!image.pixels().any(|p| p.0 == [third.0, third.1, third.2]), "two scenarios, two colours");
    }

    #[test]
    fn all_metrics_fill_a_grid_and_svg_is_text() {
        let image = decode(&plot_summaries(&summaries(), &PlotMetric::ALL, ChartFormat::Png).unwrap());
        assert_eq!(image.dimensions(), (1800, 960));
        let svg = String::from_utf8(plot_summaries(&summaries(), &PlotMetric::ALL, ChartFormat::Svg).unwrap()).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("rrt-star") && svg.contains("planner calls per mission"));
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!([tick(0.0), tick(2.5000000000000004), tick(10.0), tick(0.0125)], ["0", "2.5", "10", "0.013"]);
    }

    #[test]
    fn nothing_to_plot_is_an_error() {
        assert!(matches!(plot_summaries(&[], &[PlotMetric::Plans], ChartFormat::Png), Err(PlotError::Empty(_))));
        assert!(matches!(plot_summaries(&summaries(), &[], ChartFormat::Svg), Err(PlotError::Empty(_))));
    }
}
