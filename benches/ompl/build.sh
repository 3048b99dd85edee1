#!/usr/bin/env bash
# Compiles the OMPL harness (grid_bench.cpp) into OUT_DIR/grid_bench, from a
# copy patched so that RRTstar uses the radius rule of SPEC §12
# (`setKNearest(false)`; OMPL's default is k-nearest). Extra sed expressions
# given after OUT_DIR patch the copy further (compare_ompl_instructions.sh
# drops the RRTstar iteration mode with one). Prints the binary's path.
# Needs libompl-dev, g++ and eigen3: apt-get update && apt-get install -y libompl-dev
#
# Usage: benches/ompl/build.sh OUT_DIR [SED_EXPRESSION ...]
set -euo pipefail
out=${1:?usage: benches/ompl/build.sh OUT_DIR [SED_EXPRESSION ...]}
shift
harness=${OMPL_BENCH_DIR:-$(cd "$(dirname "$0")" && pwd)}
[[ -f $harness/grid_bench.cpp ]] || { echo "error: no grid_bench.cpp in $harness (set OMPL_BENCH_DIR)" >&2; exit 2; }
ompl_include=$(ls -d /usr/include/ompl-* 2>/dev/null | tail -n1)
[[ -n $ompl_include ]] || { echo "error: OMPL headers not found; apt-get install -y libompl-dev" >&2; exit 2; }

patches=(-e 's/auto q = std::make_shared<og::RRTstar>(si);/&\n        q->setKNearest(false);/')
for expression in "$@"; do
    patches+=(-e "$expression")
done
sed "${patches[@]}" "$harness/grid_bench.cpp" > "$out/grid_bench.cpp"
grep -q 'setKNearest(false)' "$out/grid_bench.cpp" || { echo "error: could not patch RRTstar" >&2; exit 1; }
g++ -O2 -std=c++17 -I"$ompl_include" -I/usr/include/eigen3 "$out/grid_bench.cpp" -o "$out/grid_bench" -lompl
echo "$out/grid_bench"
