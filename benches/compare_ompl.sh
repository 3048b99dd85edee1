#!/usr/bin/env bash
# Side-by-side speed check against OMPL (C++) on one start/goal pair of one map.
# Not part of CI. Needs libompl-dev, g++, eigen3 and python3:
#   apt-get update && apt-get install -y libompl-dev
#
# Usage: benches/compare_ompl.sh MAP X0,Y0 X1,Y1 [SEEDS] [REPEATS]
# (RRT, RRT-Connect and RRT* first; then Informed RRT* and BIT*, see below;
# INFORMED=0 skips the second part)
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
# Informed RRT* and BIT* (after the table above): the time to reach a route
# shorter than 1.05 x the exact optimum (a point robot's, from a one-run bench
# of a scenario on the converted map). OMPL's InformedRRTstar and BITstar
# (radius rule, BITstar 100 samples per batch) stop at the first solution under
# that cost (the harness's `target` mode, 5 s cap). Ours have a sample budget,
# not a cost target, and a seed's search is the same whatever the budget up to
# where it stops, so each seed is planned with refine_samples = 0, STEP, 2 STEP,
# ... (a `--param` sweep; STEP 250 for informed-rrt-star, 200 = two batches for
# bit-star, up to 10,000): our time to the target is the time of the smallest
# budget whose route is under it (an upper bound). Both first-solution times
# are shown too. This part is slow (about 45 budgets per seed): SEEDS=20 is a
# quick look.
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
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin indoorsim
indoorsim=${CARGO_TARGET_DIR:-$root/target}/release/indoorsim

"$indoorsim" map convert "$map" "$work/map.pgm" --format pgm >&2
printf '{"start":[%s],"goal":[%s]}\n' "$start" "$goal" > "$work/pair.json"
grid_bench=$("$root/benches/ompl/build.sh" "$work")

for planner in rrt rrt-connect rrt-star; do
    "$grid_bench" "$work/map.pgm" "$work/pair.json" "$seeds" \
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

# INFORMED=0 stops here (the informed part takes about 45 budgets per seed).
[[ ${INFORMED:-1} == 0 ]] && exit 0

bench_toml="$work/pair.toml"
printf 'map = "map.pgm"\nstart = [%s]\ngoal = [%s]\n' "$start" "$goal" > "$bench_toml"
optimum=$("$indoorsim" bench --scenario "$bench_toml" --runs 1 --planner rrt-connect --json |
    python3 -c 'import json, sys; r = [json.loads(l) for l in sys.stdin if "\"type\":\"run\"" in l][0]; print(r["distance"] / r["optimality_ratio"])')
target=$(python3 -c "print(1.05 * $optimum)")
"$grid_bench" "$work/map.pgm" "$work/pair.json" "$seeds" InformedRRTstar,BITstar 3 "$repeats" "$target" \
    > "$work/ompl-informed.csv"
for planner in informed-rrt-star bit-star; do
    step=$([[ $planner == bit-star ]] && echo 200 || echo 250)
    "$indoorsim" plan --map "$work/map.pgm" --start "$start" --goal "$goal" --planner "$planner" \
        --runs "$seeds" --repeats "$repeats" --radius 0 --json \
        --param "$planner.refine_samples=$(seq -s, 0 "$step" 10000)" > "$work/$planner.jsonl"
done

python3 - "$work" "$seeds" "$target" <<'PY'
import csv, json, statistics, sys
work, seeds, target = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
med = lambda v: statistics.median(v) if v else float("nan")
print()
print(f"time to a route < {target:.1f} (1.05 x the exact optimum), and to the first solution:")
print("| planner | ours median (µs) | OMPL median (µs) | OMPL / ours | reached (ours / OMPL) "
      "| first solution: ours / OMPL median (µs) |")
print("|---|---|---|---|---|---|")
for ours, theirs in {"informed-rrt-star": "InformedRRTstar", "bit-star": "BITstar"}.items():
    plans = [r for r in map(json.loads, open(f"{work}/{ours}.jsonl")) if r["type"] == "plan"]
    # One block of `seeds` records per budget of the sweep, in increasing budget.
    blocks = [plans[i:i + seeds] for i in range(0, len(plans), seeds)]
    reached = []
    for seed in range(seeds):
        hit = next((b[seed] for b in blocks if b[seed]["status"] == "solved" and b[seed]["length"] < target), None)
        if hit is not None:
            reached.append(hit["time_s"] * 1e6)
    first = [r["time_s"] * 1e6 for r in blocks[0] if r["status"] == "solved"]
    rows = [r for r in csv.DictReader(open(f"{work}/ompl-informed.csv")) if r["planner"] == theirs]
    target_rows = [float(r["us"]) for r in rows if r["mode"] == "target" and r["exact"] == "1"]
    first_rows = [float(r["us"]) for r in rows if r["mode"] == "first" and r["exact"] == "1"]
    a, b = med(reached), med(target_rows)
    print(f"| {ours} | {a:.0f} | {b:.0f} | {b / a:.2f} | {len(reached)} / {len(target_rows)} "
          f"| {med(first):.0f} / {med(first_rows):.0f} |")
PY
