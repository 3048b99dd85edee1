//! `indoorsim compare`: paired significance tests of `bench --json`
//! results, a table or JSON Lines.

use std::io::Write;

use indoorsim_sim::compare::{
    ALPHA, CompareError, CompareMetric, CompareReport, CompareSpec, Comparison, bootstrap, compare_runs, load_results,
};

use crate::args::CompareArgs;
use crate::output::{bad_input, table};

pub(crate) fn run(args: CompareArgs) -> anyhow::Result<()> {
    let runs = load_results(&args.results).map_err(input_error)?;
    let metrics = if args.metrics.is_empty() { CompareMetric::DEFAULT.to_vec() } else { args.metrics };
    let spec = CompareSpec { baseline: args.baseline, metrics, seed: args.seed };
    let report = compare_runs(&runs, &spec).map_err(input_error)?;
    let mut stdout = std::io::stdout().lock();
    if args.json {
        let inputs: Vec<String> = args.results.iter().map(|p| p.display().to_string()).collect();
        stdout.write_all(report.to_jsonl(&inputs).as_bytes())?;
    } else {
        write!(stdout, "{}", render(&report))?;
    }
    stdout.flush()?;
    Ok(())
}

/// Every comparison error is bad input (exit 2).
fn input_error(err: CompareError) -> anyhow::Error {
    bad_input(err.to_string())
}

/// The table and its legend.
fn render(report: &CompareReport) -> String {
    let header =
        ["scenario", "metric", "planner vs baseline", "n", "difference [95 % CI]", "effect", "p", "Holm p", ""];
    let rows: Vec<Vec<String>> = report.comparisons.iter().map(row).collect();
    format!(
        "{}\ndifference: median of planner − baseline over the pairs (same scenario and run) where both reached the \
         goal,\n  with a 95 % bootstrap interval ({} resamples, seed {}); for success the difference of success \
         rates.\neffect: matched-pairs rank-biserial (−1 … 1). p: two-sided Wilcoxon signed-rank; for success exact \
         McNemar.\nHolm p: adjusted over all {} comparisons; * < {ALPHA}, ** < 0.01, *** < 0.001.\n",
        table(&header, &rows),
        bootstrap::RESAMPLES,
        report.seed,
        report.comparisons.len(),
    )
}

/// One table row.
fn row(c: &Comparison) -> Vec<String> {
    let difference = match (c.difference, c.ci95) {
        (Some(d), Some([low, high])) => format!("{} [{}, {}]", signed(d), number(low), number(high)),
        (Some(d), None) => signed(d),
        (None, _) => "–".into(),
    };
    let mark = match c.p_holm {
        p if p < 0.001 => "***",
        p if p < 0.01 => "**",
        p if p < ALPHA => "*",
        _ => "",
    };
    vec![
        c.scenario.clone(),
        c.metric.key().to_string(),
        format!("{} vs {}", c.planner, c.baseline),
        c.n.to_string(),
        difference,
        c.effect_size.map_or_else(|| "–".into(), |e| format!("{e:+.2}")),
        p_value(c.p_value),
        p_value(c.p_holm),
        mark.to_string(),
    ]
}

/// `value` with four significant digits, trailing zeros dropped
/// (scientific below 1e-3 or from 1e5).
fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&magnitude) {
        format!("{value:.2e}")
    } else {
        let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
    }
}

/// [`number`] with an explicit sign.
fn signed(value: f64) -> String {
    if value > 0.0 { format!("+{}", number(value)) } else { number(value) }
}

/// A p-value: three decimals, scientific below 0.001.
fn p_value(p: f64) -> String {
    if p < 0.001 { format!("{p:.1e}") } else { format!("{p:.3}") }
}
