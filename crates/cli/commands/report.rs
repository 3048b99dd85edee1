//! `indoorsim report`: one self-contained HTML file of `bench --json`
//! results (and the report of `bench --report`).

use indoorsim_sim::report::{Replay, ReportError, ReportInput, ReportSpec, build_report};

use crate::args::{ReportArgs, ReportOptions};
use crate::output::{bad_input, write_atomically};

pub(crate) fn run(args: ReportArgs) -> anyhow::Result<()> {
    let inputs =
        args.results.iter().map(|path| ReportInput::load(path)).collect::<Result<Vec<_>, _>>().map_err(input_error)?;
    // The scenarios and overrides the results name: shown as parameters, and replayed for --gifs.
    let mut replay = Replay::from_inputs(&inputs);
    write(&args.out, &inputs, &args.report, Some(&mut replay))
}

/// Builds the report of `inputs` and writes it to `out` whole.
pub(crate) fn write(
    out: &std::path::Path,
    inputs: &[ReportInput],
    options: &ReportOptions,
    replay: Option<&mut Replay>,
) -> anyhow::Result<()> {
    let spec = ReportSpec {
        baseline: options.baseline.clone(),
        seed: 0,
        command: Some(std::env::args().collect::<Vec<_>>().join(" ")),
        gifs: options.gifs as usize,
    };
    let html = build_report(inputs, &spec, replay).map_err(input_error)?;
    write_atomically(out, &html)
}

/// Unreadable or unusable results are bad input (exit 2); a drawing failure is not.
fn input_error(err: ReportError) -> anyhow::Error {
    match err {
        ReportError::Draw(_) => anyhow::Error::new(err),
        other => bad_input(other.to_string()),
    }
}
