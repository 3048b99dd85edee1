#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 30) and fails on any crash,
# hang or out-of-memory: libFuzzer then exits non-zero and leaves the input in
# fuzz/artifacts/TARGET/ (turn it into a regression test).
#
# The seed corpus is the repository's own maps and scenarios (maps/,
# tests/data/), copied into fuzz/target/corpus/ on each run, so no corpus is
# committed. cargo-fuzz needs a nightly toolchain; without one the run is
# skipped with a message (the parsers' unit and end-to-end tests still run).
#
#   fuzz/run.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-30}
root=..

if ! rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    echo "fuzz: skipped, no nightly toolchain (rustup toolchain list)"
    exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install --locked cargo-fuzz
fi

corpus=target/corpus
rm -rf "$corpus"
mkdir -p "$corpus"/{scenario_toml,ros_yaml,image_bytes,movingai}
# Seeds: the shipped scenarios, the ROS headers, the small images, the MovingAI files
# (the movingai target reads its first byte as the parser choice: even = .map, odd = .scen).
cp "$root"/maps/*.toml "$corpus/scenario_toml/"
find "$root/tests/data" -name '*.toml' -exec cp {} "$corpus/scenario_toml/" \;
find "$root/tests/data" -name '*.yaml' -exec cp {} "$corpus/ros_yaml/" \;
find "$root/maps" "$root/tests/data" \( -name '*.png' -o -name '*.pgm' -o -name '*.bmp' \) -size -256k \
    -exec cp {} "$corpus/image_bytes/" \;
for f in "$root"/tests/data/real/movingai/*.map; do
    { printf '\0'; cat "$f"; } > "$corpus/movingai/$(basename "$f")"
done
for f in "$root"/tests/data/real/movingai/*.scen; do
    { printf '\1'; head -c 65536 "$f"; } > "$corpus/movingai/$(basename "$f")"
done

for target in scenario_toml ros_yaml image_bytes movingai; do
    log="target/$target.log"
    echo "fuzz: $target for ${seconds}s"
    if ! cargo +nightly fuzz run --release "$target" "$corpus/$target" -- \
        -max_total_time="$seconds" -max_len=262144 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
        > "$log" 2>&1; then
        tail -n 40 "$log"
        echo "fuzz: $target failed; the input is in fuzz/artifacts/$target/"
        exit 1
    fi
    grep -E '^stat::number_of_executed_units' "$log" || true
done
echo "fuzz: every target ran ${seconds}s without a crash"
