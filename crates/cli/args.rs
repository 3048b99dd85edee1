//! Command-line arguments. The `///` comments are the `--help` text.

use std::path::PathBuf;

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use indoorsim_sim::Preset;
use indoorsim_sim::compare::CompareMetric;
use indoorsim_sim::plot::PlotMetric;

/// Simulate indoor missions of a differential-drive robot in an unknown building
/// and benchmark sampling-based planners on them.
#[derive(Debug, Parser)]
#[command(name = "indoorsim", version, about, long_about = None, propagate_version = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Run N missions per planner on one or more scenarios and summarise them.
    ///
    /// Example: indoorsim bench --scenario A --scenario B --runs 100 --planner rrt,rrt-connect
    Bench(BenchArgs),
    /// Run one mission and print its metrics.
    ///
    /// Example: indoorsim run --scenario A --planner rrt-star --seed 42 --trace trace.json
    Run(RunArgs),
    /// Draw one mission: a PNG of the final state, or a GIF with a frame per motion command.
    ///
    /// Example: indoorsim render --scenario A --planner rrt-star --seed 42 -o mission.png --scale 2
    Render(RenderArgs),
    /// Draw bar charts (PNG or SVG) of `bench --json` results: x = planner, a colour per scenario.
    ///
    /// Example: indoorsim plot results.jsonl -o chart.png --metric all
    Plot(PlotArgs),
    /// Paired significance tests of `bench --json` results: each planner against a baseline, run by run.
    ///
    /// Example: indoorsim compare results.jsonl --baseline rrt --metric success --metric distance_ratio
    Compare(CompareArgs),
    /// Write one self-contained HTML report of `bench --json` results: summaries, paired comparisons, charts.
    ///
    /// Example: indoorsim report results.jsonl -o report.html --gifs 1
    Report(ReportArgs),
    /// Plan on a fully known map (no simulation): a planner-only comparison.
    ///
    /// Example: indoorsim plan --map maps/scenario_a.png --start 60.5,200.5 --goal 400.5,480.5 --planner rrt --runs 100
    Plan(PlanArgs),
    /// List the planners, or show one planner's parameters.
    ///
    /// Example: indoorsim planners --show rrt-star
    Planners(ShowArgs),
    /// List the built-in scenarios, or print one with every default filled in.
    ///
    /// Example: indoorsim scenarios --show A
    Scenarios(ShowArgs),
    /// Join the JSON Lines of `bench --shard K/N` for every K into one unsharded run's output.
    ///
    /// Example: indoorsim merge shard0.jsonl shard1.jsonl shard2.jsonl -o results.jsonl
    Merge(MergeArgs),
    /// Inspect or convert a map file.
    ///
    /// Example: indoorsim map info tests/data/real/nav2_depot/depot.yaml
    #[command(subcommand)]
    Map(MapCommand),
}

/// Options shared by the commands that simulate missions.
#[derive(Debug, Args)]
pub(crate) struct PlannerParams {
    /// Override a planner parameter: PLANNER.KEY=VALUE (e.g. rrt-star.refine_samples=0); repeatable. A comma-separated
    /// VALUE list sweeps it: one labelled variant per value, several lists give their product (bench).
    #[arg(long = "param", value_name = "PLANNER.KEY=VALUE")]
    pub(crate) params: Vec<String>,
}

#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// Scenario: a built-in name (A, B, …) or a path to a .toml file; repeatable.
    #[arg(long = "scenario", required = true, value_name = "NAME|FILE")]
    pub(crate) scenarios: Vec<String>,
    /// Impose a preset on the scenario: `realistic` (sensing at 10 Hz, range noise σ = 0.5 cell, 1 % dropouts, log-odds
    /// map, actuator noise; see docs/model.md) or `seed` (every round-2 behaviour off). Keys the scenario sets keep
    /// their values.
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    pub(crate) preset: Option<Preset>,
    /// Missions per planner and scenario: 1 to 1e9 (records stream out), 1 to 100000 with --report.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) runs: u64,
    /// Planners, comma-separated, or `all` (the four of the source study; variants such as rrt+shortcut and the
    /// grid planners a-star, theta-star, d-star-lite by name).
    #[arg(long, default_value = "all", value_delimiter = ',')]
    pub(crate) planner: Vec<String>,
    /// Base seed; run i uses run_seed(seed, i).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) threads: Option<u64>,
    /// Also measure the path metrics: clearance_min, clearance_mean, path_irregularity per run, spl per summary.
    #[arg(long)]
    pub(crate) path_metrics: bool,
    #[command(flatten)]
    pub(crate) params: PlannerParams,
    /// Print JSON Lines (meta, run and summary records; see docs/json-schema.md) instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write the JSON Lines to this file (written whole or not at all).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Also chart every metric (as `plot --metric all`) into this .png or .svg file.
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Also write the HTML report (as `indoorsim report`) of the results to this file.
    #[arg(long, value_name = "FILE")]
    pub(crate) report: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) report_options: ReportOptions,
    /// Run only shard K of N: the runs with run_index % N == K (e.g. 0/3); the meta line records
    /// the shard, and `indoorsim merge` joins the N outputs.
    #[arg(long, value_name = "K/N")]
    pub(crate) shard: Option<String>,
}

#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The shards: `bench --shard K/N --json` outputs, one per K, in any order.
    #[arg(value_name = "SHARD.jsonl", required = true)]
    pub(crate) shards: Vec<PathBuf>,
    /// Write the merged JSON Lines to this file (written whole or not at all) instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
}

/// What selects one mission: scenario, planner, seed and parameter overrides.
#[derive(Debug, Args)]
pub(crate) struct MissionArgs {
    /// Scenario: a built-in name or a path to a .toml file.
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) scenario: String,
    /// Impose a preset on the scenario: `realistic` (sensing at 10 Hz, range noise σ = 0.5 cell, 1 % dropouts, log-odds
    /// map, actuator noise; see docs/model.md) or `seed` (every round-2 behaviour off). Keys the scenario sets keep
    /// their values.
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    pub(crate) preset: Option<Preset>,
    /// Planner name (see `indoorsim planners`).
    #[arg(long, default_value = "rrt")]
    pub(crate) planner: String,
    /// Mission seed (a bench record's `seed` reproduces that record).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    #[command(flatten)]
    pub(crate) params: PlannerParams,
}

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    pub(crate) mission: MissionArgs,
    /// Print JSON Lines: the meta line, then the run record (docs/json-schema.md).
    #[arg(long)]
    pub(crate) json: bool,
    /// Also measure the path metrics: clearance_min, clearance_mean, path_irregularity per run, spl per summary.
    #[arg(long)]
    pub(crate) path_metrics: bool,
    /// Write a JSON trace (timed poses, routes, sensing points, outcome) to this file.
    #[arg(long, value_name = "FILE")]
    pub(crate) trace: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct RenderArgs {
    #[command(flatten)]
    pub(crate) mission: MissionArgs,
    /// Output picture: a .png (final state) or a .gif (animation), written whole or not at all.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub(crate) output: PathBuf,
    /// Pixels per map cell (map area = map size × scale, rounded; a caption and legend go below).
    #[arg(long, default_value_t = 1.0)]
    pub(crate) scale: f64,
    /// GIF only: one frame every K motion commands (the last command always gets one;
    /// K is raised when a mission would exceed 250 frames).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) every: Option<u64>,
}

#[derive(Debug, Args)]
pub(crate) struct PlotArgs {
    /// Results to chart: the JSON Lines of `bench --json` (its `run` records are summarised).
    #[arg(value_name = "RESULTS.jsonl")]
    pub(crate) results: PathBuf,
    /// Output chart: a .png or .svg file (written whole or not at all).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub(crate) output: PathBuf,
    /// Metric to chart: a record key (plans, control_points, distance_ratio, planning_time_s in ms,
    /// optimality_ratio, success_rate in %), or `all` for a 2×3 grid of the six.
    #[arg(long, default_value = "all", value_parser = PossibleValuesParser::new(PlotMetric::CHOICES))]
    pub(crate) metric: String,
}

#[derive(Debug, Args)]
pub(crate) struct CompareArgs {
    /// Results to compare: the JSON Lines of `bench --json` (their `run` records); several files are read as one.
    #[arg(value_name = "RESULTS.jsonl", required = true)]
    pub(crate) results: Vec<PathBuf>,
    /// The planner every other one is compared with (default: the first planner in the records).
    #[arg(long, value_name = "PLANNER")]
    pub(crate) baseline: Option<String>,
    /// Metric: `success` (exact McNemar) or a numeric run-record key such as plans, distance_ratio,
    /// planning_time_s, mission_time_s (Wilcoxon signed-rank); repeatable.
    /// Default: success, plans, control_points, distance_ratio, planning_time_s.
    #[arg(long = "metric", value_name = "M", value_parser = parse_compare_metric)]
    pub(crate) metrics: Vec<CompareMetric>,
    /// Seed of the bootstrap confidence intervals.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Print JSON Lines (a meta line, then one comparison line each; see docs/json-schema.md) instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Debug, Args)]
pub(crate) struct ReportArgs {
    /// Results to report: the JSON Lines of `bench --json`; several files are read as one.
    #[arg(value_name = "RESULTS.jsonl", required = true)]
    pub(crate) results: Vec<PathBuf>,
    /// The HTML file to write (whole or not at all).
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub(crate) out: PathBuf,
    #[command(flatten)]
    pub(crate) report: ReportOptions,
}

/// What a report shows, for `report` and `bench --report`.
#[derive(Debug, Args)]
pub(crate) struct ReportOptions {
    /// Animate the K worst runs of each planner per scenario (re-simulated from their seeds; 0 to 20).
    #[arg(long, value_name = "K", default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=20))]
    pub(crate) gifs: u64,
    /// The planner the report's comparisons use as baseline (default: the first planner in the records).
    #[arg(long, value_name = "PLANNER")]
    pub(crate) baseline: Option<String>,
}

/// `--metric` of `compare`, checked by the library (the message lists the choices).
fn parse_compare_metric(key: &str) -> Result<CompareMetric, String> {
    CompareMetric::from_key(key).map_err(|err| err.to_string())
}

#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    /// Map file: image, ROS .yaml or MovingAI .map.
    #[arg(long, value_name = "FILE")]
    pub(crate) map: PathBuf,
    /// Start X,Y in cells.
    #[arg(long, value_name = "X,Y")]
    pub(crate) start: String,
    /// Goal X,Y in cells.
    #[arg(long, value_name = "X,Y")]
    pub(crate) goal: String,
    /// Planner name, or several comma-separated (each gets the same seeds).
    #[arg(long, default_value = "rrt")]
    pub(crate) planner: String,
    /// Base seed.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Planning queries (fresh planner, seed run_seed(seed, i)), 1 to 100000.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) runs: u64,
    /// Solve each query this many times (a fresh planner each time, identical work) and report the
    /// fastest planner time, as the OMPL harness's `reps` does; filters out preemption on a busy machine (1 to 1000).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) repeats: u64,
    /// Robot radius in cells.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) radius: f64,
    #[command(flatten)]
    pub(crate) params: PlannerParams,
    /// Print JSON Lines.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Debug, Args)]
pub(crate) struct ShowArgs {
    /// Show this one in full.
    #[arg(long, value_name = "NAME")]
    pub(crate) show: Option<String>,
    /// Impose a preset on the scenario: `realistic` (sensing at 10 Hz, range noise σ = 0.5 cell, 1 % dropouts, log-odds
    /// map, actuator noise; see docs/model.md) or `seed` (every round-2 behaviour off). Keys the scenario sets keep
    /// their values.
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    pub(crate) preset: Option<Preset>,
}

#[derive(Debug, Subcommand)]
pub(crate) enum MapCommand {
    /// Size, resolution/origin and cell counts of a map.
    Info {
        /// The map file.
        file: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Convert a map to a 0/255 ground-truth image (the OMPL harness's input).
    Convert {
        /// Input map file.
        input: PathBuf,
        /// Output file.
        output: PathBuf,
        /// Output format (default: from OUTPUT's extension).
        #[arg(long)]
        format: Option<ImageFormat>,
    },
}

/// Image formats `map convert` writes.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub(crate) enum ImageFormat {
    /// PNG, 8-bit grey.
    Png,
    /// Binary PGM (P5), 8-bit grey.
    Pgm,
}

/// A `--preset` value.
fn parse_preset(name: &str) -> Result<Preset, String> {
    Preset::from_name(name).ok_or_else(|| format!("expected one of {}", Preset::choices()))
}
