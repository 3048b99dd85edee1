"""A benchmark analysed in Python, notebook style: bench -> DataFrame -> compare -> charts.

Run from the repository root after ``pip install ./crates/py pandas``:

    python examples/analysis.py --out analysis --runs 30

Each ``# %%`` cell is one notebook step; ``scripts/test-all`` runs the whole
script (and ``mypy --strict`` checks it).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

import indoorsim


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("analysis"), help="directory for the files written")
    parser.add_argument("--runs", type=int, default=20, help="missions per planner and scenario")
    args = parser.parse_args()
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)

    # %% Two variants of scenario A: the built-in robot and one twice as wide.
    a = indoorsim.scenario("A")
    wide = indoorsim.scenario("A")
    wide.name = "A-wide"
    wide.robot_radius = 2 * a.robot_radius

    # %% Benchmark the source study's four planners on both (progress=True: a bar if tqdm is installed).
    records = indoorsim.bench([a, wide], runs=args.runs, seed=0, progress=True)
    indoorsim.save_jsonl(out / "results.jsonl", records)  # `indoorsim plot results.jsonl` reads it too

    # %% One row per mission.
    runs = indoorsim.to_pandas(records)
    reached = runs[runs["status"] == "reached"]
    ratio = reached.pivot_table(
        index="planner", columns="scenario", values="distance_ratio", aggfunc="median"
    )
    print("median distance ratio of the successful runs:")
    print(ratio.round(3).to_string())

    # %% One row per (scenario, planner): success rate, mean / median / std / p90 / ci95 per metric.
    summary = indoorsim.summary_frame(records.summaries)
    columns = ["scenario", "planner", "success_rate", "distance_ratio_mean", "distance_ratio_ci95"]
    print(summary[columns].round(3).to_string(index=False))
    summary.to_csv(out / "summary.csv", index=False)

    # %% Paired comparisons with RRT*: same seed, same mission; Holm-adjusted over the whole call.
    paired = indoorsim.compare(records, baseline="rrt-star", metrics=["success", "distance_ratio"])
    comparisons = pd.DataFrame(paired)
    shown = ["scenario", "metric", "planner", "n", "difference", "effect_size", "p_holm", "significant"]
    print(comparisons[shown].round(4).to_string(index=False))
    comparisons.to_csv(out / "comparisons.csv", index=False)

    # %% Charts and one mission, drawn by the same code as `indoorsim plot` and `indoorsim render`.
    (out / "chart.png").write_bytes(indoorsim.plot(records, metric="all"))
    worst = reached.sort_values("distance_ratio").iloc[-1]
    scenario = wide if worst["scenario"] == wide.name else a
    picture = indoorsim.render(scenario, planner=str(worst["planner"]), seed=int(worst["seed"]), scale=1.0)
    (out / "worst_run.png").write_bytes(picture)
    print(f"wrote {out}/results.jsonl, summary.csv, comparisons.csv, chart.png and worst_run.png")


if __name__ == "__main__":
    main()
