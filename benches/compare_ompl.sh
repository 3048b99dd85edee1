#!/usr/bin/env bash
# Side-by-side speed check against OMPL (C++) on one start/goal pair of one map.
# Not part of CI. Needs libompl-dev, g++, eigen3 and python3:
#   apt-get update && apt-get install -y libompl-dev
#
# Usage: benches/compare_ompl.sh MAP X0,Y0 X1,Y1 [SEEDS] [REPEATS]
#
# Both sides do the same work (see benches/ompl/README.md): the map as a
# 0/255 ground-truth grid (unknown = blocked), a point robot, range 50 cells,
# goal bias 0.05, stop at the first exact solution, a fresh planner per seed,
# one thread; RRT* runs in first-solution mode (refine_samples=0). Each seed is
# solved REPEATS times (default 5) on both sides and the fastest time is kept
# (the harness's `reps`, our `plan --repeats`); the table shows medians over
# the seeds. Only the planner call is timed on both sides (OMPL: `solve()`;
# ours: `Planner::plan`); map loading and checker building are not.
#
# RRT* neighbours: SPEC §12 fixes the radius rule min(γ (log n / n)^½, λ), so
# the harness is compiled from a copy that calls `setKNearest(false)` on
# OMPL's RRTstar (its default is k-nearest).
#
# Checks are not the same unit: OMPL counts state validity calls (one per
# ≤ 1 px along every motion), indoorsim counts checker calls (one per segment).
set -euo pipefail

if [[ $# -lt 3 ]]; then
    echo "usage: $0 MAP X0,Y0 X1,Y1 [SEEDS] [REPEATS]" >&2
    exit 2
fi
map=$1 start=$2 goal=$3 seeds=${4:-100} repeats=${5:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
harness=${OMPL_BENCH_DIR:-$root/benches/ompl}
[[ -f $harness/grid_bench.cpp ]] || { echo "error: no grid_bench.cpp in $harness (set OMPL_BENCH_DIR)" >&2; exit 2; }
ompl_include=$(ls -d /usr/include/ompl-* 2>/dev/null | tail -n1)
[[ -n $ompl_include ]] || { echo "error: OMPL headers not found; apt-get install -y libompl-dev" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin indoorsim
indoorsim=${CARGO_TARGET_DIR:-$root/target}/release/indoorsim

"$indoorsim" map convert "$map" "$work/map.pgm" --format pgm >&2
printf '{"start":[%s],"goal":[%s]}\n' "$start" "$goal" > "$work/pair.json"
sed 's/auto q = std::make_shared<og::RRTstar>(si);/&\n        q->setKNearest(false);/' \
    "$harness/grid_bench.cpp" > "$work/grid_bench.cpp"
grep -q 'setKNearest(false)' "$work/grid_bench.cpp" || { echo "error: could not patch RRTstar" >&2; exit 1; }
g++ -O2 -std=c++17 -I"$ompl_include" -I/usr/include/eigen3 "$work/grid_bench.cpp" -o "$work/grid_bench" -lompl

for planner in rrt rrt-connect rrt-star; do
    "$work/grid_bench" "$work/map.pgm" "$work/pair.json" "$seeds" \
        "$(case $planner in rrt) echo RRT;; rrt-connect) echo RRTConnect;; rrt-star) echo RRTstar;; esac)" \
        3 "$repeats" > "$work/ompl-$planner.csv"
    "$indoorsim" plan --map "$work/map.pgm" --start "$start" --goal "$goal" --planner "$planner" \
        --runs "$seeds" --repeats "$repeats" --radius 0 --param rrt-star.refine_samples=0 --json \
        > "$work/$planner.jsonl"
done

python3 - "$work" <<'PY'
import csv, json, statistics, sys
work = sys.argv[1]
ompl_names = {"rrt": "RRT", "rrt-connect": "RRTConnect", "rrt-star": "RRTstar"}
med = lambda v: statistics.median(v) if v else float("nan")
mean = lambda v: statistics.fmean(v) if v else float("nan")
print("| planner | ours median (µs) | OMPL median (µs) | OMPL / ours | solved (ours / OMPL) "
      "| mean length (ours / OMPL) | mean vertices (ours / OMPL) | mean checks (ours segments / OMPL states) |")
print("|---|---|---|---|---|---|---|---|")
for ours, theirs in ompl_names.items():
    plans = [json.loads(l) for l in open(f"{work}/{ours}.jsonl")]
    solved = [p for p in plans if p["type"] == "plan" and p["status"] == "solved"]
    rows = [r for r in csv.DictReader(open(f"{work}/ompl-{ours}.csv"))
            if r["planner"] == theirs and r["mode"] == "first" and r["pair"] == "far"]
    exact = [r for r in rows if r["exact"] == "1"]
    a, b = med([p["time_s"] * 1e6 for p in solved]), med([float(r["us"]) for r in exact])
    print(f"| {ours} | {a:.0f} | {b:.0f} | {b / a:.2f} | {len(solved)} / {len(exact)} "
          f"| {mean([p['length'] for p in solved]):.1f} / {mean([float(r['len']) for r in exact]):.1f} "
          f"| {mean([p['tree_size'] for p in solved]):.0f} / {mean([float(r['vertices']) for r in exact]):.0f} "
          f"| {mean([p['checks'] for p in solved]):.0f} / {mean([float(r['checks']) for r in exact]):.0f} |")
PY
