//! Pairing runs (SPEC §13 "Paired comparisons"): the runs of the baseline
//! and of another group with the same scenario and `run_index` ran the
//! same mission (the same seed), so their difference is the planners'.

use std::collections::HashMap;

use super::CompareError;
use crate::metrics::RunMetrics;

/// The group a run is compared as: its parameter-sweep variant, else its
/// planner ([`RunMetrics::group`]).
pub(crate) fn group_key(run: &RunMetrics) -> &str {
    run.group()
}

/// Two runs of one mission: the baseline's and the other group's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pair<'a> {
    /// The baseline's run.
    pub(crate) baseline: &'a RunMetrics,
    /// The other group's run.
    pub(crate) other: &'a RunMetrics,
}

/// The pairs of the baseline with one other group on one scenario, in
/// `run_index` order.
#[derive(Debug, Clone)]
pub(crate) struct PairSet<'a> {
    /// Scenario name.
    pub(crate) scenario: &'a str,
    /// The other group.
    pub(crate) group: &'a str,
    /// At least one pair.
    pub(crate) pairs: Vec<Pair<'a>>,
}

/// Every pair set of a call and the baseline they share.
#[derive(Debug, Clone)]
pub(crate) struct Paired<'a> {
    /// The baseline group.
    pub(crate) baseline: &'a str,
    /// Per scenario (in record order), per other group (in record order).
    pub(crate) sets: Vec<PairSet<'a>>,
}

/// Names in order of first appearance, with their index.
#[derive(Default)]
struct Names<'a> {
    names: Vec<&'a str>,
    index: HashMap<&'a str, usize>,
}

impl<'a> Names<'a> {
    fn id(&mut self, name: &'a str) -> usize {
        *self.index.entry(name).or_insert_with(|| {
            self.names.push(name);
            self.names.len() - 1
        })
    }
}

/// Pairs the runs of `baseline` (default: the first group in record order)
/// with those of every other group, per scenario.
///
/// Errors: no runs, a single group, an unknown baseline, two runs of one
/// group with the same scenario and `run_index`, a pair whose seeds differ
/// (runs of benchmarks with different base seeds), a group without any pair.
pub(crate) fn pair_runs<'a>(runs: &'a [RunMetrics], baseline: Option<&str>) -> Result<Paired<'a>, CompareError> {
    let (mut scenarios, mut groups) = (Names::default(), Names::default());
    let mut cells: HashMap<(usize, usize), Vec<&'a RunMetrics>> = HashMap::new();
    for run in runs {
        let key = (scenarios.id(&run.scenario), groups.id(group_key(run)));
        cells.entry(key).or_default().push(run);
    }
    let Some(first) = groups.names.first() else { return Err(CompareError::NoRuns) };
    let baseline_id = match baseline {
        None => 0,
        Some(name) => *groups.index.get(name).ok_or_else(|| CompareError::UnknownBaseline {
            baseline: name.to_string(),
            groups: groups.names.join(", "),
        })?,
    };
    if groups.names.len() == 1 {
        return Err(CompareError::OnlyOneGroup { group: first.to_string() });
    }
    for list in cells.values_mut() {
        list.sort_by_key(|run| run.run_index);
        if let Some(twice) = list.windows(2).find(|w| w[0].run_index == w[1].run_index) {
            let run = twice[0];
            return Err(CompareError::DuplicateRun {
                scenario: run.scenario.clone(),
                group: group_key(run).to_string(),
                run_index: run.run_index,
            });
        }
    }
    let mut sets = Vec::new();
    for scenario in 0..scenarios.names.len() {
        let Some(base_runs) = cells.get(&(scenario, baseline_id)) else { continue };
        let by_index: HashMap<u64, &RunMetrics> = base_runs.iter().map(|r| (r.run_index, *r)).collect();
        for group in (0..groups.names.len()).filter(|g| *g != baseline_id) {
            let Some(other_runs) = cells.get(&(scenario, group)) else { continue };
            let mut pairs = Vec::new();
            for other in other_runs {
                let Some(base) = by_index.get(&other.run_index) else { continue };
                if base.seed != other.seed {
                    return Err(CompareError::SeedMismatch {
                        scenario: other.scenario.clone(),
                        run_index: other.run_index,
                        baseline: groups.names[baseline_id].to_string(),
                        baseline_seed: base.seed,
                        group: groups.names[group].to_string(),
                        seed: other.seed,
                    });
                }
                pairs.push(Pair { baseline: base, other });
            }
            if !pairs.is_empty() {
                sets.push(PairSet { scenario: scenarios.names[scenario], group: groups.names[group], pairs });
            }
        }
    }
    let baseline = groups.names[baseline_id];
    if let Some(lonely) = groups.names.iter().find(|g| **g != baseline && !sets.iter().any(|s| s.group == **g)) {
        return Err(CompareError::NoPairs { group: lonely.to_string(), baseline: baseline.to_string() });
    }
    Ok(Paired { baseline, sets })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::run_seed;

    fn run(scenario: &str, planner: &str, i: u64) -> RunMetrics {
        RunMetrics::new(scenario, planner, i, run_seed(0, i))
    }

    #[test]
    fn pair_runs_pairs_by_scenario_and_run_index_in_order() {
        let runs = vec![
            run("A", "rrt", 1),
            run("A", "rrt", 0),
            run("A", "rrt-star", 0),
            run("A", "rrt-star", 1),
            run("A", "rrt-star", 2),
            run("B", "rrt-connect", 0),
            run("B", "rrt", 0),
        ];
        let paired = pair_runs(&runs, None).unwrap();
        assert_eq!(paired.baseline, "rrt");
        let shape: Vec<(&str, &str, Vec<u64>)> = paired
            .sets
            .iter()
            .map(|s| (s.scenario, s.group, s.pairs.iter().map(|p| p.other.run_index).collect()))
            .collect();
        assert_eq!(shape, vec![("A", "rrt-star", vec![0, 1]), ("B", "rrt-connect", vec![0])]);
        for set in &paired.sets {
            for pair in &set.pairs {
                assert_eq!((pair.baseline.planner.as_str(), pair.baseline.run_index), ("rrt", pair.other.run_index));
            }
        }
        let paired = pair_runs(&runs[..5], Some("rrt-star")).unwrap();
        assert_eq!((paired.baseline, paired.sets[0].group), ("rrt-star", "rrt"));
    }

    #[test]
    fn pair_runs_bad_input_is_a_typed_error() {
        assert_eq!(pair_runs(&[], None).unwrap_err(), CompareError::NoRuns);
        let one = vec![run("A", "rrt", 0)];
        assert_eq!(pair_runs(&one, None).unwrap_err(), CompareError::OnlyOneGroup { group: "rrt".into() });
        let two = vec![run("A", "rrt", 0), run("A", "rrt-star", 0)];
        let err = pair_runs(&two, Some("bit-star")).unwrap_err();
        assert_eq!(err.to_string(), "baseline \"bit-star\" is not a planner of the records (rrt, rrt-star)");
        let twice = vec![run("A", "rrt", 0), run("A", "rrt-star", 0), run("A", "rrt", 0)];
        assert!(matches!(pair_runs(&twice, None).unwrap_err(), CompareError::DuplicateRun { run_index: 0, .. }));
        let mut other_seed = run("A", "rrt-star", 0);
        other_seed.seed = 5;
        let err = pair_runs(&[run("A", "rrt", 0), other_seed], None).unwrap_err();
        assert!(matches!(err, CompareError::SeedMismatch { seed: 5, .. }), "{err}");
        let apart = vec![run("A", "rrt", 0), run("A", "rrt-star", 0), run("B", "rrt-connect", 0)];
        let err = pair_runs(&apart, None).unwrap_err();
        assert_eq!(err, CompareError::NoPairs { group: "rrt-connect".into(), baseline: "rrt".into() });
    }
}
