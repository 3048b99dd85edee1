//! The report's animations: which runs are the worst, and drawing them again
//! from their seeds. A replay is shown only when it reproduces the record
//! (status, plans, control points, and distance to 1e-12 relative, the text
//! round trip of a JSON number): a results file
//! does not carry every `--param` override of the bench that made it, and a
//! picture of another mission would mislead.

use std::cmp::Ordering;

use super::ReportInput;
use crate::metrics::{RunMetrics, RunStatus};
use crate::render::{PictureFormat, render_mission_picture};
use crate::runner::{PlannerChoice, PreparedScenario};

/// Pixels per cell of the animations (half scale keeps the file small).
const SCALE: f64 = 0.5;

/// Motion commands per animation frame.
const EVERY: usize = 4;

/// How bad an outcome is: collisions first, then runs out of steps, then
/// planner failures, then successes.
fn badness(status: RunStatus) -> u8 {
    match status {
        RunStatus::Collision => 0,
        RunStatus::StepLimit => 1,
        RunStatus::PlannerFailed => 2,
        RunStatus::Reached => 3,
    }
}

/// The `k` worst runs of each planner (or sweep variant) of `runs`, groups
/// in first-appearance order: worst outcome first, then the longest path
/// relative to the optimum (the distance where the optimum is unknown),
/// then the lower run index.
pub fn worst_runs<'a>(runs: &[&'a RunMetrics], k: usize) -> Vec<&'a RunMetrics> {
    let mut groups: Vec<&str> = Vec::new();
    for run in runs {
        if !groups.contains(&run.group()) {
            groups.push(run.group());
        }
    }
    let mut out = Vec::new();
    for group in groups {
        let mut members: Vec<&RunMetrics> = runs.iter().copied().filter(|r| r.group() == group).collect();
        members.sort_by(|a, b| {
            badness(a.status)
                .cmp(&badness(b.status))
                .then_with(|| {
                    let length = |r: &RunMetrics| r.optimality_ratio.unwrap_or(r.distance);
                    length(b).partial_cmp(&length(a)).unwrap_or(Ordering::Equal)
                })
                .then_with(|| a.run_index.cmp(&b.run_index))
        });
        out.extend(members.into_iter().take(k));
    }
    out
}

/// What replays runs: the prepared scenarios and the planner choices by
/// group (planner name or sweep variant label).
#[derive(Debug)]
pub struct Replay {
    scenarios: Vec<Result<PreparedScenario, String>>,
    names: Vec<String>,
    choices: Vec<PlannerChoice>,
}

impl Replay {
    /// Replays on `scenarios` with `choices` (a bench's own, so overrides
    /// are known).
    pub fn new(scenarios: Vec<PreparedScenario>, choices: Vec<PlannerChoice>) -> Self {
        let names = scenarios.iter().map(|s| s.scenario().name.clone()).collect();
        Self { scenarios: scenarios.into_iter().map(Ok).collect(), names, choices }
    }

    /// Replays the runs of results files: scenarios loaded from their meta
    /// lines' `file` (`builtin:NAME` or a path), planners with the records'
    /// `params` (sweep variants) or their defaults. A scenario that does not
    /// load is remembered as the reason its runs have no animation.
    pub fn from_inputs(inputs: &[ReportInput]) -> Self {
        let (mut names, mut scenarios) = (Vec::new(), Vec::new());
        for meta in inputs.iter().filter_map(|i| i.meta.as_ref()) {
            for s in meta["scenarios"].as_array().into_iter().flatten() {
                let (Some(name), Some(file)) = (s["name"].as_str(), s["file"].as_str()) else { continue };
                if names.iter().any(|n| n == name) {
                    continue;
                }
                let loaded = match file.strip_prefix("builtin:") {
                    Some(builtin) => PreparedScenario::load_builtin(builtin),
                    None => PreparedScenario::load_file(std::path::Path::new(file)),
                };
                names.push(name.to_string());
                scenarios.push(loaded.map_err(|err| format!("scenario {file} does not load: {err}")));
            }
        }
        let mut choices: Vec<PlannerChoice> = Vec::new();
        for run in inputs.iter().flat_map(|i| &i.runs) {
            if choices.iter().any(|c| c.variant.as_deref().unwrap_or(&c.name) == run.group()) {
                continue;
            }
            let params = run.params.iter().flatten().map(|(key, value)| {
                let text = value.as_str().map_or_else(|| value.to_string(), str::to_string);
                (key.clone(), text)
            });
            choices.push(PlannerChoice {
                name: run.planner.clone(),
                params: params.collect(),
                variant: run.variant.clone(),
            });
        }
        Self { scenarios, names, choices }
    }

    /// The effective parameters of scenario `name` (its canonical TOML),
    /// when it loaded.
    pub fn scenario_toml(&self, name: &str) -> Option<String> {
        let index = self.names.iter().position(|n| n == name)?;
        self.scenarios[index].as_ref().ok().map(|s| s.scenario().to_toml())
    }

    /// The planner choices that carry parameter overrides, as
    /// `(group, [(key, value)])`.
    pub fn overrides(&self) -> Vec<(String, Vec<(String, String)>)> {
        self.choices
            .iter()
            .filter(|c| !c.params.is_empty())
            .map(|c| (c.variant.clone().unwrap_or_else(|| c.name.clone()), c.params.clone()))
            .collect()
    }

    /// The GIF of `run` replayed, or why there is none.
    pub fn gif(&mut self, run: &RunMetrics) -> Result<Vec<u8>, String> {
        let index = self.names.iter().position(|n| *n == run.scenario).ok_or("its scenario is not in the meta line")?;
        let prepared = self.scenarios[index].as_mut().map_err(|why| why.clone())?;
        let choice = self
            .choices
            .iter()
            .find(|c| c.variant.as_deref().unwrap_or(&c.name) == run.group())
            .cloned()
            .unwrap_or_else(|| PlannerChoice::named(run.planner.clone()));
        let picture = render_mission_picture(prepared, &choice, run.seed, PictureFormat::Gif { every: EVERY }, SCALE)
            .map_err(|err| err.to_string())?;
        let replayed = &picture.record;
        let same = replayed.status == run.status
            && replayed.plans == run.plans
            && replayed.control_points == run.control_points
            && (replayed.distance - run.distance).abs() <= 1e-12 * run.distance.abs().max(1.0);
        if !same {
            return Err(
                "the replay did not reproduce the record (the bench used parameters the records do not carry)".into()
            );
        }
        Ok(picture.bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worst_runs_put_collisions_first_then_long_paths() {
        let mut runs = Vec::new();
        for (i, (status, ratio)) in [
            (RunStatus::Reached, 1.1),
            (RunStatus::Collision, 1.0),
            (RunStatus::Reached, 1.5),
            (RunStatus::Reached, 1.2),
        ]
        .into_iter()
        .enumerate()
        {
            let mut run = RunMetrics::new("A", "rrt", i as u64, i as u64);
            (run.status, run.optimality_ratio) = (status, Some(ratio));
            runs.push(run);
        }
        let mut other = RunMetrics::new("A", "rrt-star", 0, 0);
        other.status = RunStatus::Reached;
        runs.push(other);
        let refs: Vec<&RunMetrics> = runs.iter().collect();
        let worst: Vec<(&str, u64)> = worst_runs(&refs, 2).iter().map(|r| (r.planner.as_str(), r.run_index)).collect();
        assert_eq!(worst, [("rrt", 1), ("rrt", 2), ("rrt-star", 0)]);
    }
}
