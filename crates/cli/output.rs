//! Output helpers: error classification, JSON Lines records, terminal tables.

use std::path::Path;

use indoorsim_sim::{MetricStats, QueryError, SimError};

/// Marks an error as bad input (exit code 2).
#[derive(Debug)]
pub(crate) struct BadInput(pub(crate) String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// A bad-input error with `message`.
pub(crate) fn bad_input(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(BadInput(message.into()))
}

/// 2 for bad input (library input errors, [`BadInput`]), 1 otherwise.
pub(crate) fn exit_code(err: &anyhow::Error) -> u8 {
    let bad = err.chain().any(|cause| {
        cause.is::<BadInput>()
            || cause.downcast_ref::<SimError>().is_some_and(SimError::is_bad_input)
            || cause.is::<indoorsim_sim::ScenarioError>()
            || cause.is::<indoorsim_sim::MapError>()
            || cause.is::<indoorsim_sim::RecordsError>()
            || cause.is::<indoorsim_sim::CoreError>()
            || cause.is::<indoorsim_sim::PlanError>()
            || cause.downcast_ref::<QueryError>().is_some_and(|e| !matches!(e, QueryError::Sim(s) if !s.is_bad_input()))
    });
    if bad { 2 } else { 1 }
}

/// Whether the error is a closed stdout pipe (`indoorsim … | head`).
pub(crate) fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain()
        .any(|cause| cause.downcast_ref::<std::io::Error>().is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe))
}

/// The error and its causes on one line, through [`indoorsim_sim::one_line`]
/// (the same text Python raises), so no raw NUL or escape sequence reaches
/// the terminal.
pub(crate) fn one_line(err: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if !parts.iter().any(|p| p.contains(&text)) {
            parts.push(text);
        }
    }
    indoorsim_sim::one_line(&parts.join(": "))
}

/// Writes `text` to `path` whole or not at all ([`crate::atomic`]).
pub(crate) fn write_atomically(path: &Path, text: &str) -> anyhow::Result<()> {
    crate::atomic::write_whole(path, text.as_bytes())
}

/// Writes `bytes` to `path` whole or not at all ([`crate::atomic`]).
pub(crate) fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    crate::atomic::write_whole(path, bytes)
}

/// `mean ± ci95` with `digits` decimals, `–` when missing.
pub(crate) fn mean_ci(stats: Option<&MetricStats>, digits: usize) -> String {
    match stats {
        Some(s) => match s.ci95 {
            Some(ci) => format!("{:.digits$} ± {:.digits$}", s.mean, ci),
            None => format!("{:.digits$}", s.mean),
        },
        None => "–".into(),
    }
}

/// [`mean_ci`] of the statistics multiplied by `factor` (e.g. s → ms).
pub(crate) fn mean_ci_scaled(stats: Option<&MetricStats>, factor: f64, digits: usize) -> String {
    let scaled = stats.map(|s| MetricStats {
        mean: s.mean * factor,
        median: s.median * factor,
        std: s.std.map(|v| v * factor),
        p90: s.p90 * factor,
        ci95: s.ci95.map(|v| v * factor),
    });
    mean_ci(scaled.as_ref(), digits)
}

/// A plain text table: header row, then rows, columns padded to width;
/// the first column left-aligned, the others (numbers) right-aligned.
pub(crate) fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    aligned_table(header, rows, false)
}

/// A plain text table with every column left-aligned (for text columns).
pub(crate) fn text_table(header: &[&str], rows: &[Vec<String>]) -> String {
    aligned_table(header, rows, true)
}

fn aligned_table(header: &[&str], rows: &[Vec<String>], all_left: bool) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, w))| {
                let pad = w - c.chars().count();
                if i == 0 || all_left { format!("{c}{}", " ".repeat(pad)) } else { format!("{}{c}", " ".repeat(pad)) }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    let mut out = line(header.iter().map(|s| s.to_string()).collect());
    out.push('\n');
    out.push_str(&widths.iter().map(|w| "-".repeat(*w)).collect::<Vec<_>>().join("  "));
    out.push('\n');
    for row in rows {
        out.push_str(&line(row.clone()));
        out.push('\n');
    }
    out
}
