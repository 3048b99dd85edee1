use super::*;
use crate::bench::BenchOptions;
use crate::benchmark::{BenchPlanner, BenchSpec, run_bench};
use crate::runner::{PlannerChoice, PreparedScenario};

/// A bench of B with two planners, as `bench --json` text.
fn bench_b(runs: u64) -> String {
    let b = PreparedScenario::load("B").unwrap();
    let planners = ["rrt", "rrt-connect"].map(|n| BenchPlanner::Registry(PlannerChoice::named(n))).into();
    let spec = BenchSpec { scenarios: vec![&b], planners, runs, base_seed: 5 };
    run_bench(&spec, &BenchOptions::new(1)).unwrap().to_jsonl()
}

#[test]
fn report_has_one_summary_row_per_planner_and_names_nothing_outside() {
    let input = ReportInput::parse(&bench_b(8), "b.jsonl").unwrap();
    let html = build_report(&[input], &ReportSpec::default(), None).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    let table = &html[html.find("<table class=\"summary\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr><td>").count(), 2, "{table}");
    assert!(table.contains("<td>rrt</td>") && table.contains("<td>rrt-connect</td>"));
    assert!(html.contains("<table class=\"comparisons\">") && html.contains("rrt-connect vs rrt"));
    assert_eq!(html.matches("<svg").count(), 2, "bar charts and box plots");
    assert!(!html.contains("http:") && !html.contains("https:") && !html.contains("<script"));
    assert!(html.contains("builtin:B"), "provenance from the meta line");
}

#[test]
fn report_animates_the_worst_runs_when_the_replay_reproduces_them() {
    let mut input = ReportInput::parse(&bench_b(3), "b.jsonl").unwrap();
    let spec = ReportSpec { gifs: 1, ..ReportSpec::default() };
    let mut replay = Replay::from_inputs(std::slice::from_ref(&input));
    let html = build_report(std::slice::from_ref(&input), &spec, Some(&mut replay)).unwrap();
    assert_eq!(html.matches("src=\"data:image/gif;base64,R0lGOD").count(), 2, "one GIF per planner");
    // A record the replay cannot reproduce gets a note, not a wrong picture.
    for run in &mut input.runs {
        run.distance += 1.0;
    }
    let mut replay = Replay::from_inputs(std::slice::from_ref(&input));
    let html = build_report(std::slice::from_ref(&input), &spec, Some(&mut replay)).unwrap();
    assert_eq!(html.matches("data:image/gif").count(), 0);
    assert_eq!(html.matches("did not reproduce the record").count(), 2);
}

#[test]
fn report_of_one_planner_has_no_comparison_and_escapes_names() {
    let mut input = ReportInput::parse(&bench_b(2), "<b>.jsonl").unwrap();
    input.runs.retain(|r| r.planner == "rrt");
    let html = build_report(&[input], &ReportSpec::default(), None).unwrap();
    assert!(html.contains("no paired comparison") && html.contains("&lt;b&gt;.jsonl"));
    assert_eq!(build_report(&[], &ReportSpec::default(), None).unwrap_err(), ReportError::NoInput);
}
