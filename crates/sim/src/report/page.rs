//! The report's HTML: a header with the provenance, then one section per
//! scenario. Every text that comes from a file is escaped; the charts are
//! inline SVG without namespace URLs, so the page names nothing outside it.

use std::fmt::Write;

use super::{ReportInput, ReportSpec};
use crate::compare::{CompareTest, Comparison};
use crate::metrics::RunMetrics;
use crate::summary::{BenchSummary, MetricStats};

/// The page's style: readable tables and charts that shrink to the window.
const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:2rem auto;max-width:1200px;padding:0 1rem;color:#1e1e1e}\
h1{font-size:1.6rem}h2{margin-top:2.5rem;border-bottom:2px solid #1f77b4}h3{margin-top:1.5rem}\
table{border-collapse:collapse;margin:.5rem 0 1rem;font-size:.9rem}\
th,td{border:1px solid #ccc;padding:.25rem .5rem;text-align:right}th{background:#f0f4f8}\
td:first-child,th:first-child{text-align:left}.meta td{text-align:left}\
.sig{font-weight:bold;color:#b00}.ns{color:#777}figure{margin:1rem 0}\
figure svg,figure img{max-width:100%;height:auto}figcaption{font-size:.85rem;color:#555}\
.note{color:#555;font-size:.9rem}";

/// The summary table's metric columns: record key, header, scale factor.
const SUMMARY_COLUMNS: [(&str, &str, f64); 9] = [
    ("plans", "plans", 1.0),
    ("control_points", "control pts", 1.0),
    ("distance", "distance (cells)", 1.0),
    ("distance_ratio", "distance ratio", 1.0),
    ("optimality_ratio", "optimality", 1.0),
    ("planning_time_s", "planning time (ms)", 1e3),
    ("mission_time_s", "mission time (s)", 1.0),
    ("rotation_rad", "rotation (rad)", 1.0),
    ("clearance_min", "clearance min (cells)", 1.0),
];

/// An HTML document being written.
#[derive(Debug)]
pub(super) struct Page {
    html: String,
}

/// `text` with the five HTML special characters escaped.
pub(super) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number with `digits` decimals, or a dash.
fn number(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "–".to_string(), |v| format!("{v:.digits$}"))
}

/// Decimals that show `value` with about four significant digits.
fn digits_for(value: f64) -> usize {
    let magnitude = value.abs();
    if magnitude >= 100.0 {
        1
    } else if magnitude >= 1.0 {
        3
    } else {
        4
    }
}

/// `mean ± ci95` of `stats` scaled by `factor`.
fn mean_ci(stats: Option<&MetricStats>, factor: f64) -> String {
    match stats {
        None => "–".into(),
        Some(s) => {
            let digits = digits_for(s.mean * factor);
            match s.ci95 {
                Some(ci) => format!("{:.digits$} ± {:.digits$}", s.mean * factor, ci * factor),
                None => format!("{:.digits$}", s.mean * factor),
            }
        }
    }
}

/// The significance mark of a Holm-adjusted p-value.
fn mark(p_holm: f64) -> &'static str {
    match p_holm {
        p if p < 0.001 => "***",
        p if p < 0.01 => "**",
        p if p < 0.05 => "*",
        _ => "n.s.",
    }
}

/// An inline SVG document as an HTML element: without its XML prologue and
/// namespace declarations (HTML parses `<svg>` without them).
fn inline_svg(svg: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    svg[start..]
        .replace(" xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "")
}

impl Page {
    /// The head and the provenance of `inputs`.
    pub(super) fn new(inputs: &[ReportInput], spec: &ReportSpec, baseline: &str) -> Self {
        let mut html = String::new();
        html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        html.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        html.push_str("<title>indoorsim report</title>\n<style>");
        html.push_str(STYLE);
        html.push_str("</style>\n</head>\n<body>\n<h1>indoorsim report</h1>\n");
        let runs: usize = inputs.iter().map(|i| i.runs.len()).sum();
        let _ = writeln!(
            html,
            "<p>{runs} runs from {} file{}; paired comparisons against <b>{}</b> (Holm–Bonferroni over all \
             comparisons; * p&lt;0.05, ** p&lt;0.01, *** p&lt;0.001 after adjustment).</p>",
            inputs.len(),
            if inputs.len() == 1 { "" } else { "s" },
            escape(baseline)
        );
        if let Some(command) = &spec.command {
            let _ = writeln!(html, "<p>Command: <code>{}</code></p>", escape(command));
        }
        html.push_str("<h2>Provenance</h2>\n");
        for input in inputs {
            Self::provenance(&mut html, input);
        }
        Self { html }
    }

    fn provenance(html: &mut String, input: &ReportInput) {
        let _ = writeln!(html, "<h3>{}</h3>", escape(&input.file));
        let Some(meta) = &input.meta else {
            html.push_str("<p class=\"note\">No meta line.</p>\n");
            return;
        };
        html.push_str("<table class=\"meta\">\n");
        for key in ["version", "git_commit", "base_seed", "threads", "cpu"] {
            let value = match &meta[key] {
                serde_json::Value::Null => "–".to_string(),
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            let _ = writeln!(html, "<tr><td>{key}</td><td>{}</td></tr>", escape(&value));
        }
        html.push_str("</table>\n");
        if let Some(scenarios) = meta["scenarios"].as_array() {
            html.push_str("<table class=\"meta\"><tr><th>scenario</th><th>file</th><th>digest</th><th>optimum (cells)</th></tr>\n");
            for s in scenarios {
                let text = |k: &str| s[k].as_str().map_or_else(|| "–".to_string(), escape);
                let _ = writeln!(
                    html,
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    text("name"),
                    text("file"),
                    text("hash"),
                    number(s["optimal_length"].as_f64(), 2)
                );
            }
            html.push_str("</table>\n");
        }
    }

    /// The planners' parameter overrides, when any.
    pub(super) fn overrides(&mut self, overrides: &[(String, Vec<(String, String)>)]) {
        if overrides.is_empty() {
            return;
        }
        self.html.push_str(
            "<h3>Planner parameters</h3>\n<table class=\"meta\"><tr><th>planner</th><th>overrides</th></tr>\n",
        );
        for (planner, params) in overrides {
            let text: Vec<String> = params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            let _ = writeln!(self.html, "<tr><td>{}</td><td>{}</td></tr>", escape(planner), escape(&text.join(", ")));
        }
        self.html.push_str("</table>\n");
    }

    /// One scenario's section; `parameters` is its effective TOML.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn scenario(
        &mut self,
        scenario: &str,
        parameters: Option<&str>,
        summaries: &[BenchSummary],
        comparisons: &[&Comparison],
        bars_svg: &str,
        distributions_svg: &str,
        animations: &[(&RunMetrics, Result<Vec<u8>, String>)],
    ) {
        let html = &mut self.html;
        let _ = writeln!(html, "<h2 id=\"scenario-{0}\">Scenario {0}</h2>", escape(scenario));
        if let Some(toml) = parameters {
            let _ = writeln!(
                html,
                "<details><summary>Scenario parameters (every default filled in)</summary><pre>{}</pre></details>",
                escape(toml)
            );
        }
        Self::summary_table(html, scenario, summaries);
        Self::comparison_table(html, comparisons);
        let _ = writeln!(
            html,
            "<figure>{}<figcaption>Means with 95 % confidence intervals over the successful runs; success rate over \
             all runs.</figcaption></figure>",
            inline_svg(bars_svg)
        );
        let _ = writeln!(
            html,
            "<figure>{}<figcaption>Per-run distributions over the successful runs: box from the first to the third \
             quartile, line at the median, whiskers to the farthest run within 1.5 interquartile ranges, dots \
             beyond.</figcaption></figure>",
            inline_svg(distributions_svg)
        );
        if !animations.is_empty() {
            html.push_str("<h3>Worst runs</h3>\n");
        }
        for (run, gif) in animations {
            let what = format!(
                "{} run {} (seed {}): {}, {:.1} cells",
                run.group(),
                run.run_index,
                run.seed,
                run.status.as_str(),
                run.distance
            );
            match gif {
                Ok(bytes) => {
                    let _ = writeln!(
                        html,
                        "<figure><img alt=\"{0}\" src=\"data:image/gif;base64,{1}\"><figcaption>{0}</figcaption></figure>",
                        escape(&what),
                        base64_encode(bytes)
                    );
                }
                Err(why) => {
                    let _ = writeln!(html, "<p class=\"note\">{}: no animation ({}).</p>", escape(&what), escape(why));
                }
            }
        }
    }

    fn summary_table(html: &mut String, scenario: &str, summaries: &[BenchSummary]) {
        let with_spl = summaries.iter().any(|s| s.spl.is_some());
        let columns: Vec<_> =
            SUMMARY_COLUMNS.iter().filter(|(key, _, _)| summaries.iter().any(|s| s.metric(key).is_some())).collect();
        let _ = write!(
            html,
            "<table class=\"summary\" data-scenario=\"{}\">\n<tr><th>planner</th><th>runs</th><th>success</th>",
            escape(scenario)
        );
        if with_spl {
            html.push_str("<th>SPL</th>");
        }
        for (_, header, _) in &columns {
            let _ = write!(html, "<th>{header}</th>");
        }
        html.push_str("</tr>\n");
        for s in summaries {
            let _ = write!(
                html,
                "<tr><td>{}</td><td>{}</td><td>{:.0} %</td>",
                escape(s.label()),
                s.runs,
                s.success_rate * 100.0
            );
            if with_spl {
                let _ = write!(html, "<td>{}</td>", number(s.spl, 3));
            }
            for (key, _, factor) in &columns {
                let _ = write!(html, "<td>{}</td>", mean_ci(s.metric(key), *factor));
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</table>\n");
    }

    fn comparison_table(html: &mut String, comparisons: &[&Comparison]) {
        if comparisons.is_empty() {
            html.push_str("<p class=\"note\">One planner only: no paired comparison.</p>\n");
            return;
        }
        html.push_str(
            "<h3>Paired comparisons</h3>\n<table class=\"comparisons\">\n<tr><th>metric</th><th>planner vs \
             baseline</th><th>test</th><th>pairs</th><th>baseline</th><th>planner</th><th>median difference [95 % \
             CI]</th><th>effect size</th><th>p</th><th>Holm p</th><th></th></tr>\n",
        );
        for c in comparisons {
            let value_digits = c.baseline_value.map_or(3, digits_for);
            let difference = match (c.difference, c.ci95) {
                (Some(d), Some([lo, hi])) => {
                    let k = digits_for(d.abs().max(lo.abs()).max(hi.abs()));
                    format!("{d:.k$} [{lo:.k$}, {hi:.k$}]")
                }
                (Some(d), None) => format!("{d:.3}"),
                _ => "–".into(),
            };
            let test = match c.test {
                CompareTest::Wilcoxon => "Wilcoxon",
                CompareTest::Mcnemar => "McNemar",
            };
            let significance = mark(c.p_holm);
            let class = if c.significant { "sig" } else { "ns" };
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td>{} vs {}</td><td>{test}</td><td>{}</td><td>{}</td><td>{}</td><td>{difference}</td>\
                 <td>{}</td><td>{:.3e}</td><td>{:.3e}</td><td class=\"{class}\">{significance}</td></tr>",
                c.metric.key(),
                escape(&c.planner),
                escape(&c.baseline),
                c.n,
                number(c.baseline_value, value_digits),
                number(c.planner_value, value_digits),
                number(c.effect_size, 3),
                c.p_value,
                c.p_holm
            );
        }
        html.push_str("</table>\n");
    }

    /// The finished document.
    pub(super) fn finish(mut self) -> String {
        self.html.push_str(
            "<p class=\"note\">Made by indoorsim; the file is self-contained (no script, no external \
             resource).</p>\n</body>\n</html>\n",
        );
        self.html
    }
}

/// Standard base64 (RFC 4648, with padding) of `bytes`, for `data:` URIs.
fn base64_encode(bytes: &[u8]) -> String {
    use base64::Engine;
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_covers_the_html_specials() {
        assert_eq!(escape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
    }

    #[test]
    fn marks_follow_the_adjusted_p_value() {
        assert_eq!([mark(0.0005), mark(0.005), mark(0.03), mark(0.2)], ["***", "**", "*", "n.s."]);
    }

    #[test]
    fn inline_svg_drops_the_prologue_and_namespaces() {
        let svg = "<?xml version=\"1.0\"?>\n<svg width=\"2\" xmlns=\"http://www.w3.org/2000/svg\"><g/></svg>";
        assert_eq!(inline_svg(svg), "<svg width=\"2\"><g/></svg>");
    }
}
