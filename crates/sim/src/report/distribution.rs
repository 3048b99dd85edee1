//! Box plots of per-run metrics, one panel per metric, one box per planner
//! (or sweep variant), drawn with the bar charts' plotters code into SVG.
//!
//! A box spans the first to the third quartile (numpy's linear
//! interpolation, as the summaries' p90), a line marks the median, whiskers
//! reach the farthest run within 1.5 interquartile ranges of the box
//! (Tukey), and runs beyond are dots. Only successful runs are drawn, as
//! the summaries' statistics.

use plotters::coord::Shift;
use plotters::prelude::{
    Circle, Color, DrawingArea, DrawingBackend, IntoDrawingArea, PathElement, RGBColor, Rectangle, SVGBackend,
};

use crate::metrics::RunMetrics;
use crate::plot::{INK, PlotError, SCENARIO_COLOURS, draw_error, planner_chart, style};
use crate::summary::quantile_sorted;

/// The panels: record key, title, axis label, scale factor.
const PANELS: [(&str, &str, &str, f64); 6] = [
    ("plans", "Planner calls", "planner calls per mission", 1.0),
    ("control_points", "Control points", "control points reached", 1.0),
    ("distance", "Distance", "distance travelled (cells)", 1.0),
    ("optimality_ratio", "Optimality ratio", "distance / optimum", 1.0),
    ("planning_time_s", "Planning time", "planning time per mission (ms)", 1e3),
    ("mission_time_s", "Mission time", "simulated mission time (s)", 1.0),
];

/// One box: quartiles, whisker ends and the values beyond them.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BoxStats {
    q1: f64,
    median: f64,
    q3: f64,
    low: f64,
    high: f64,
    outliers: Vec<f64>,
}

impl BoxStats {
    /// The box of `values`; `None` when there are none.
    pub(super) fn new(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let (q1, median, q3) =
            (quantile_sorted(&sorted, 0.25), quantile_sorted(&sorted, 0.5), quantile_sorted(&sorted, 0.75));
        let reach = 1.5 * (q3 - q1);
        let inside = |v: &&f64| **v >= q1 - reach && **v <= q3 + reach;
        let low = sorted.iter().find(inside).copied().unwrap_or(q1);
        let high = sorted.iter().rev().find(inside).copied().unwrap_or(q3);
        let outliers = sorted.iter().copied().filter(|v| *v < low || *v > high).collect();
        Some(Self { q1, median, q3, low, high, outliers })
    }
}

/// The groups of `runs` in first-appearance order.
fn groups<'a>(runs: &[&'a RunMetrics]) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for run in runs {
        if !out.contains(&run.group()) {
            out.push(run.group());
        }
    }
    out
}

/// The metric `key` of `run` (a numeric record key).
fn value(run: &RunMetrics, key: &str) -> Option<f64> {
    run.numeric_metrics().into_iter().find(|(k, _)| *k == key).and_then(|(_, v)| v)
}

/// The box plots of `runs` (one scenario's) as an SVG document.
pub(super) fn box_plots(scenario: &str, runs: &[&RunMetrics]) -> Result<String, String> {
    let (width, height) = (1800, 960);
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
        draw(&root, scenario, runs).map_err(|err| err.to_string())?;
        root.present().map_err(|err| err.to_string())?;
    }
    Ok(text)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scenario: &str,
    runs: &[&RunMetrics],
) -> Result<(), PlotError> {
    root.fill(&RGBColor(255, 255, 255)).map_err(draw_error)?;
    let title = format!("scenario {scenario}: per-run distributions over the successful runs");
    let body = root.titled(&title, style(24.0)?).map_err(draw_error)?;
    let cells = body.split_evenly((2, 3));
    let names = groups(runs);
    for (cell, (key, title, axis, factor)) in cells.iter().zip(PANELS) {
        let boxes: Vec<Option<BoxStats>> = names
            .iter()
            .map(|name| {
                let values: Vec<f64> = runs
                    .iter()
                    .filter(|r| r.group() == *name && r.status.is_success())
                    .filter_map(|r| value(r, key))
                    .map(|v| v * factor)
                    .collect();
                BoxStats::new(&values)
            })
            .collect();
        panel(cell, &names, &boxes, title, axis)?;
    }
    Ok(())
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    names: &[&str],
    boxes: &[Option<BoxStats>],
    title: &str,
    axis: &str,
) -> Result<(), PlotError> {
    let values = boxes.iter().flatten().flat_map(|b| b.outliers.iter().copied().chain([b.low, b.high]));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let (lo, hi) = if lo.is_finite() && hi > lo {
        let pad = (hi - lo) * 0.08;
        ((lo - pad).max(0.0), hi + pad)
    } else if lo.is_finite() {
        ((lo - 1.0).max(0.0), hi + 1.0)
    } else {
        (0.0, 1.0)
    };
    let mut chart = planner_chart(area, names, title, axis, lo..hi)?;
    for (i, b) in boxes.iter().enumerate() {
        let Some(b) = b else { continue };
        let x = i as f64;
        let colour = SCENARIO_COLOURS[i % SCENARIO_COLOURS.len()];
        let half = 0.3;
        chart
            .draw_series([Rectangle::new([(x - half, b.q1), (x + half, b.q3)], colour.mix(0.35).filled())])
            .map_err(draw_error)?;
        chart
            .draw_series([
                Rectangle::new([(x - half, b.q1), (x + half, b.q3)], INK.stroke_width(1)),
                Rectangle::new([(x - half, b.median), (x + half, b.median)], INK.stroke_width(2)),
            ])
            .map_err(draw_error)?;
        chart
            .draw_series([
                PathElement::new(vec![(x, b.q3), (x, b.high)], INK.stroke_width(1)),
                PathElement::new(vec![(x, b.q1), (x, b.low)], INK.stroke_width(1)),
                PathElement::new(vec![(x - half / 2.0, b.high), (x + half / 2.0, b.high)], INK.stroke_width(1)),
                PathElement::new(vec![(x - half / 2.0, b.low), (x + half / 2.0, b.low)], INK.stroke_width(1)),
            ])
            .map_err(draw_error)?;
        chart.draw_series(b.outliers.iter().map(|v| Circle::new((x, *v), 2, colour.filled()))).map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_stats_follow_tukey() {
        let b = BoxStats::new(&[1.0, 2.0, 3.0, 4.0, 100.0]).unwrap();
        assert_eq!((b.q1, b.median, b.q3), (2.0, 3.0, 4.0));
        assert_eq!((b.low, b.high), (1.0, 4.0));
        assert_eq!(b.outliers, [100.0]);
        assert!(BoxStats::new(&[]).is_none());
        let one = BoxStats::new(&[5.0]).unwrap();
        assert_eq!((one.low, one.q1, one.median, one.q3, one.high), (5.0, 5.0, 5.0, 5.0, 5.0));
    }
}
