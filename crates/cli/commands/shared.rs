//! Pieces several commands share: scenario loading, planner lists,
//! `--param` parsing, the JSON meta line.

use indoorsim_planners::{all_planner_names, planner_names};
use indoorsim_sim::{PlannerChoice, PreparedScenario};

use crate::args::MissionArgs;
use crate::output::{bad_input, tagged_line};

/// The scenario and the (validated) planner choice of a one-mission command
/// (`run`, `render`); `command` names it in errors.
pub(crate) fn one_mission(args: &MissionArgs, command: &str) -> anyhow::Result<(PreparedScenario, PlannerChoice)> {
    let planner = planner_list(std::slice::from_ref(&args.planner))?;
    if planner.len() != 1 {
        return Err(bad_input(format!("--planner {:?}: {command} takes exactly one planner", args.planner)));
    }
    let prepared = load_scenario(&args.scenario)?;
    let choice = planner_choice(&planner[0], &args.params.params)?;
    prepared.planner(&choice)?;
    Ok((prepared, choice))
}

/// Loads a scenario by built-in name or path, as bad input on failure;
/// its non-fatal warnings go to stderr.
pub(crate) fn load_scenario(name: &str) -> anyhow::Result<PreparedScenario> {
    let prepared = PreparedScenario::load(name).map_err(anyhow::Error::new)?;
    for warning in prepared.scenario().warnings() {
        eprintln!("warning: {warning}");
    }
    Ok(prepared)
}

/// Expands `all` (the source study's four planners, not the named variants
/// such as `rrt+shortcut`) and checks each name against the registry.
pub(crate) fn planner_list(names: &[String]) -> anyhow::Result<Vec<String>> {
    let mut out = Vec::new();
    for name in names.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        if name == "all" {
            out.extend(planner_names().iter().map(|s| s.to_string()));
        } else if all_planner_names().any(|known| known == name) {
            out.push(name.to_string());
        } else {
            let known: Vec<_> = all_planner_names().collect();
            return Err(bad_input(format!("unknown planner {name:?}; known planners: {}", known.join(", "))));
        }
    }
    if out.is_empty() {
        return Err(bad_input("--planner names no planner"));
    }
    out.dedup();
    Ok(out)
}

/// Parses `PLANNER.KEY=VALUE` overrides and returns the choice for `planner`
/// (overrides for other planners are skipped; `all.KEY=VALUE` applies to
/// every planner that has KEY — unknown keys are reported when applied).
pub(crate) fn planner_choice(planner: &str, params: &[String]) -> anyhow::Result<PlannerChoice> {
    let mut choice = PlannerChoice::named(planner);
    for param in params {
        let (target, value) =
            param.split_once('=').ok_or_else(|| bad_input(format!("--param {param:?}: expected PLANNER.KEY=VALUE")))?;
        let (who, key) = target
            .split_once('.')
            .ok_or_else(|| bad_input(format!("--param {param:?}: expected PLANNER.KEY=VALUE")))?;
        if who != "all" && !all_planner_names().any(|known| known == who) {
            return Err(bad_input(format!("--param {param:?}: unknown planner {who:?}")));
        }
        if who == planner {
            choice.params.push((key.to_string(), value.to_string()));
        }
    }
    Ok(choice)
}

/// The `{"type":"meta", …}` first line of every JSON Lines output.
pub(crate) fn meta_line(scenarios: &[&PreparedScenario], base_seed: u64, threads: usize) -> anyhow::Result<String> {
    let scenario_info: Vec<serde_json::Value> = scenarios
        .iter()
        .map(|p| {
            serde_json::json!({
                "name": p.scenario().name,
                "file": p.scenario().file,
                "hash": p.scenario().hash_hex(),
                "optimal_length": p.optimal_length(),
            })
        })
        .collect();
    tagged_line(
        "meta",
        serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "git_commit": option_env!("INDOORSIM_GIT_COMMIT"),
            "scenarios": scenario_info,
            "base_seed": base_seed,
            "threads": threads,
            "cpu": cpu_model(),
        }),
    )
}

/// The CPU model from /proc/cpuinfo, when there is one.
pub(crate) fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}
