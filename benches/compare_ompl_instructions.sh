#!/usr/bin/env bash
# The planner calls of benches/compare_ompl.sh counted in instructions
# (valgrind's callgrind) instead of timed: RRT, RRT-Connect and RRT* to the
# first solution on one start/goal pair of one map, both sides doing the same
# work as there (benches/ompl/README.md). A count does not depend on the
# machine's load, so on a shared machine it shows what the timings' noise
# hides; it does not show memory stalls or instruction-level parallelism, so
# it is a second figure beside the timings, not a replacement.
# Not part of CI. Needs what compare_ompl.sh needs, plus valgrind.
#
# Usage: benches/compare_ompl_instructions.sh MAP X0,Y0 X1,Y1 [SEEDS]
# (default 20 seeds; each planner call is one callgrind dump, so the table
# shows medians over the seeds, like compare_ompl.sh's)
#
# Only the planner call is counted on both sides (OMPL: `solve()`, ours:
# `Planner::plan`), one call per seed, no warm-up; the harness is compiled
# without its RRTstar iteration-budget mode, whose `solve()` calls would be
# counted too, and with a 500 s time cap instead of 5 s (valgrind runs code
# about 50 times slower; a cap would cut off the slow seeds).
set -euo pipefail

if [[ $# -lt 3 ]]; then
    echo "usage: $0 MAP X0,Y0 X1,Y1 [SEEDS]" >&2
    exit 2
fi
map=$1 start=$2 goal=$3 seeds=${4:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
command -v valgrind > /dev/null || { echo "error: valgrind not found; apt-get install -y valgrind" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin indoorsim
indoorsim=${CARGO_TARGET_DIR:-$root/target}/release/indoorsim
grid_bench=$("$root/benches/ompl/build.sh" "$work" 's/modes\.push_back("iter2000");/{}/' 's/50\.0, 5\.0, 2000/50.0, 500.0, 2000/')

"$indoorsim" map convert "$map" "$work/map.pgm" --format pgm >&2
printf '{"start":[%s],"goal":[%s]}\n' "$start" "$goal" > "$work/pair.json"

# Runs "$@" under callgrind with one dump per call of function $2 (its exact
# demangled name: --dump-after takes no wildcard) into directory $1; the
# toggle keeps everything outside the calls uncounted.
count_calls() {
    local dir=$1 function=$2
    shift 2
    mkdir -p "$dir"
    valgrind --tool=callgrind --callgrind-out-file="$dir/out" --toggle-collect="$function" \
        --dump-after="$function" "$@" 2> "$dir/valgrind.log"
}

for planner in rrt rrt-connect rrt-star; do
    case $planner in
        rrt) ompl=RRT ours=rrt::Rrt ;;
        rrt-connect) ompl=RRTConnect ours=rrt_connect::RrtConnect ;;
        rrt-star) ompl=RRTstar ours=rrt_star::RrtStar ;;
    esac
    count_calls "$work/ompl-$planner" "ompl::geometric::$ompl::solve(ompl::base::PlannerTerminationCondition const&)" \
        "$grid_bench" "$work/map.pgm" "$work/pair.json" "$seeds" "$ompl" 0 1 > "$work/ompl-$planner.csv"
    count_calls "$work/ours-$planner" "<indoorsim_planners::$ours as indoorsim_planners::planner::Planner>::plan" \
        "$indoorsim" plan --map "$work/map.pgm" --start "$start" --goal "$goal" --planner "$planner" \
        --runs "$seeds" --radius 0 --param rrt-star.refine_samples=0 --json > "$work/$planner.jsonl"
done

python3 - "$work" <<'PY'
import csv, glob, json, statistics, sys
work = sys.argv[1]

def calls(directory):
    """Instructions of each dumped call, in call order (`out.1`, `out.2`, ...;
    `out` itself, written at exit, holds nothing: collection is off there)."""
    paths = sorted(glob.glob(f"{directory}/out.*"), key=lambda p: int(p.rsplit(".", 1)[1]))
    return [int(next(l for l in open(p) if l.startswith("totals:")).split()[1]) for p in paths]

print("| planner | ours median (instructions) | OMPL median (instructions) | OMPL / ours | solved (ours / OMPL) "
      "| mean checks (ours segments / OMPL states) |")
print("|---|---|---|---|---|---|")
for ours, theirs in {"rrt": "RRT", "rrt-connect": "RRTConnect", "rrt-star": "RRTstar"}.items():
    plans = [r for r in map(json.loads, open(f"{work}/{ours}.jsonl")) if r["type"] == "plan"]
    rows = [r for r in csv.DictReader(open(f"{work}/ompl-{ours}.csv")) if r["mode"] == "first" and r["pair"] == "far"]
    a, b = calls(f"{work}/ours-{ours}"), calls(f"{work}/ompl-{ours}")
    if len(a) != len(plans) or len(b) != len(rows):
        sys.exit(f"error: {ours}: {len(a)} / {len(b)} counted calls for {len(plans)} / {len(rows)} planner calls")
    # Solved calls only, as compare_ompl.sh's medians (under valgrind OMPL's
    # 5 s cap stops some slow seeds: those are not solutions).
    solved = [(n, p) for n, p in zip(a, plans) if p["status"] == "solved"]
    exact = [(n, r) for n, r in zip(b, rows) if r["exact"] == "1"]
    ma, mb = statistics.median(n for n, _ in solved), statistics.median(n for n, _ in exact)
    checks = statistics.fmean(p["checks"] for _, p in solved), statistics.fmean(float(r["checks"]) for _, r in exact)
    print(f"| {ours} | {ma:,.0f} | {mb:,.0f} | {mb / ma:.2f} | {len(solved)} / {len(exact)} "
          f"| {checks[0]:.0f} / {checks[1]:.0f} |")
PY
