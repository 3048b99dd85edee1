//! Pieces several commands share: scenario loading with its warnings on
//! stderr, planner choices from `--planner` and `--param`.

use indoorsim_sim::{PlannerChoice, PreparedScenario, Preset, selection};

use crate::args::MissionArgs;
use crate::output::bad_input;

/// The scenario and the (validated) planner choice of a one-mission command
/// (`run`, `render`); `command` names it in errors.
pub(crate) fn one_mission(args: &MissionArgs, command: &str) -> anyhow::Result<(PreparedScenario, PlannerChoice)> {
    let mut choices = planner_choices(std::slice::from_ref(&args.planner), &args.params.params)?;
    if choices.len() != 1 {
        return Err(bad_input(format!("--planner {:?}: {command} takes exactly one planner", args.planner)));
    }
    let choice = choices.remove(0);
    let prepared = load_scenario(&args.scenario, args.preset)?;
    prepared.planner(&choice)?;
    Ok((prepared, choice))
}

/// Loads a scenario by built-in name or path (with `--preset`, when given,
/// imposed), as bad input on failure; its non-fatal warnings go to stderr.
pub(crate) fn load_scenario(name: &str, preset: Option<Preset>) -> anyhow::Result<PreparedScenario> {
    let prepared = PreparedScenario::load_with_preset(name, preset).map_err(anyhow::Error::new)?;
    for warning in prepared.scenario().warnings() {
        eprintln!("warning: {warning}");
    }
    Ok(prepared)
}

/// The planner choices of `--planner` names (comma-separated, `all`) and
/// `--param PLANNER.KEY=VALUE` overrides, as bad input when they are wrong.
pub(crate) fn planner_choices(names: &[String], params: &[String]) -> anyhow::Result<Vec<PlannerChoice>> {
    Ok(selection::planner_choices(names, params)?)
}
