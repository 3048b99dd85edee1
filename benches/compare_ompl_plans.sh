#!/usr/bin/env bash
# benches/compare_ompl.sh on the far pair of each of COUNT seeded multi-room
# floor plans that no scenario uses (examples/floor_plans.rs: the test kit's
# offices layout, 640 x 480 cells, seeds 1000, 1001, ...), then one summary
# line per planner: the smallest and the median OMPL / ours ratio over the
# plans. Not part of CI; needs what compare_ompl.sh needs.
#
# Usage: benches/compare_ompl_plans.sh [COUNT] [SEEDS] [REPEATS]
# (defaults 10 plans, 100 seeds, 5 repeats; INFORMED=1 adds compare_ompl.sh's
# Informed RRT* and BIT* part, which is slow; COUNT=instructions runs
# compare_ompl_instructions.sh instead, with SEEDS seeds, REPEATS unused)
set -euo pipefail
count=${1:-10} seeds=${2:-100} repeats=${3:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo run --release --quiet --manifest-path "$root/Cargo.toml" --example floor_plans -- "$work" "$count" >&2
for pair in "$work"/plan-*.pair; do
    plan=${pair%.pair}
    read -r start goal < "$pair"
    echo "## $(basename "$plan"): $start -> $goal"
    if [[ ${COUNT:-time} == instructions ]]; then
        "$root/benches/compare_ompl_instructions.sh" "$plan.pgm" "$start" "$goal" "$seeds" 2> "$plan.log" |
            tee "$plan.table"
    else
        INFORMED=${INFORMED:-0} "$root/benches/compare_ompl.sh" "$plan.pgm" "$start" "$goal" "$seeds" "$repeats" \
            2> "$plan.log" | tee "$plan.table"
    fi
    echo
done

python3 - "$work" <<'PY'
import glob, statistics, sys
ratios = {}
for table in sorted(glob.glob(f"{sys.argv[1]}/plan-*.table")):
    for line in open(table):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and cells[0] and cells[0][0].isalpha() and cells[0] != "planner":
            ratios.setdefault(cells[0], []).append(float(cells[3]))
print("| planner | plans | smallest OMPL / ours | median OMPL / ours |")
print("|---|---|---|---|")
for planner, r in ratios.items():
    print(f"| {planner} | {len(r)} | {min(r):.2f} | {statistics.median(r):.2f} |")
PY
