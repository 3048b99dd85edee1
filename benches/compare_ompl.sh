#!/usr/bin/env bash
# Side-by-side speed check against OMPL (C++) on one start/goal pair of one map.
# Not part of CI. Needs libompl-dev, g++, eigen3 and python3:
#   apt-get update && apt-get install -y libompl-dev
#
# Usage: benches/compare_ompl.sh MAP X0,Y0 X1,Y1 [SEEDS]
#
# Both sides do the same work (see ../shared/ompl-bench/README.md): the map as a
# 0/255 ground-truth grid (unknown = blocked), a point robot, range 50 cells,
# stop at the first exact solution, a fresh planner per seed; RRT* runs in
# first-solution mode (refine_samples=0). Prints the median planning time per
# planner on each side and the ratio indoorsim / OMPL.
set -euo pipefail

if [[ $# -lt 3 ]]; then
    echo "usage: $0 MAP X0,Y0 X1,Y1 [SEEDS]" >&2
    exit 2
fi
map=$1 start=$2 goal=$3 seeds=${4:-100}
root=$(cd "$(dirname "$0")/.." && pwd)
harness=${OMPL_BENCH_DIR:-$root/../shared/ompl-bench}
[[ -f $harness/grid_bench.cpp ]] || { echo "error: no grid_bench.cpp in $harness (set OMPL_BENCH_DIR)" >&2; exit 2; }
ompl_include=$(ls -d /usr/include/ompl-* 2>/dev/null | tail -n1)
[[ -n $ompl_include ]] || { echo "error: OMPL headers not found; apt-get install -y libompl-dev" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin indoorsim
indoorsim=$root/target/release/indoorsim

"$indoorsim" map convert "$map" "$work/map.pgm" --format pgm
printf '{"start":[%s],"goal":[%s]}\n' "$start" "$goal" > "$work/pair.json"
g++ -O2 -std=c++17 -I"$ompl_include" -I/usr/include/eigen3 "$harness/grid_bench.cpp" -o "$work/grid_bench" -lompl
"$work/grid_bench" "$work/map.pgm" "$work/pair.json" "$seeds" RRT,RRTConnect,RRTstar 3 1 > "$work/ompl.csv"

for planner in rrt rrt-connect rrt-star; do
    "$indoorsim" plan --map "$work/map.pgm" --start "$start" --goal "$goal" --planner "$planner" \
        --runs "$seeds" --radius 0 --param rrt-star.refine_samples=0 --json > "$work/$planner.jsonl"
done

python3 - "$work" <<'PY'
import csv, json, statistics, sys
work = sys.argv[1]
ompl_names = {"rrt": "RRT", "rrt-connect": "RRTConnect", "rrt-star": "RRTstar"}
rows = list(csv.DictReader(open(f"{work}/ompl.csv")))
print(f"{'planner':<12} {'indoorsim median (us)':>22} {'OMPL median (us)':>17} {'ratio':>7} {'solved (ours/OMPL)':>19}")
for ours, theirs in ompl_names.items():
    plans = [json.loads(l) for l in open(f"{work}/{ours}.jsonl")]
    plans = [p for p in plans if p["type"] == "plan"]
    solved = [p["time_s"] * 1e6 for p in plans if p["status"] == "solved"]
    ompl = [r for r in rows if r["planner"] == theirs and r["mode"] == "first" and r["pair"] == "far"]
    ompl_us = [float(r["us"]) for r in ompl if r["exact"] == "1"]
    a = statistics.median(solved) if solved else float("nan")
    b = statistics.median(ompl_us) if ompl_us else float("nan")
    print(f"{ours:<12} {a:>22.1f} {b:>17.1f} {a / b:>7.2f} {len(solved):>9}/{len(ompl_us):<9}")
PY
