#!/usr/bin/env bash
# Runs the libFuzzer targets (CARMEN/DP-SLAM text, maps, ROS bags) for a
# bounded time each. Usage: toolkit/io/fuzz/run.sh [SECONDS_PER_TARGET=60] [BUILD_DIR=build-fuzz]
# Builds them first (clang, -DTAGALONG_FUZZ=ON). Exit status non-zero when a
# target finds a crash, leak, timeout or an exception that is not InputError;
# the reproducer is left in BUILD_DIR/fuzz/artifacts/.
set -euo pipefail
secs=${1:-60}
build=${2:-build-fuzz}
root=$(cd "$(dirname "$0")/../../.." && pwd)
cd "$root"
if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DTAGALONG_FUZZ=ON -DTAGALONG_BUILD_TESTS=OFF >/dev/null
fi
ninja -C "$build" -j2 fuzz_carmen fuzz_map fuzz_bag >/dev/null

corpus="$build/fuzz/corpus"
art="$build/fuzz/artifacts"
mkdir -p "$corpus/carmen" "$corpus/map" "$corpus/bag" "$art"
# Small seeds made here, so the fuzzers start from valid structure.
printf 'PARAM robot_frontlaser_offset 0.1 h 0\nFLASER 3 1.0 2.0 50 0 0 0 0 0 0 1.5 h 1.5\nODOM 0 0 0 0 0 0 0 h 0\nODOM 0.1 0 0.1 0.2 0 0 1.6 h 1.6\nROBOTLASER1 0 -1 2 0.5 20 0.01 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 0 1.7 h 1.7\n' >"$corpus/carmen/seed.log"
gzip -c "$corpus/carmen/seed.log" >"$corpus/carmen/seed.log.gz"
printf 'Odometry 1 2 0.5\nLaser 3 1 2 8.191\n' >"$corpus/carmen/seed.dpslam"
printf '\x00type octile\nheight 2\nwidth 3\nmap\n.@T\nGSW\n' >"$corpus/map/seed.map"
printf '\x01version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\t2.41\n' >"$corpus/map/seed.scen"
printf '\x02image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n---\nP5\n2 2\n255\n\x00\xfe\xcd\x10' >"$corpus/map/seed.yaml"
if [[ -n "${TAGALONG_FUZZ_BAG_SEED:-}" && -f "$TAGALONG_FUZZ_BAG_SEED" ]]; then cp "$TAGALONG_FUZZ_BAG_SEED" "$corpus/bag/"; fi
printf '#ROSBAG V2.0\n' >"$corpus/bag/seed-header"

status=0
for t in carmen map bag; do
  echo "fuzz_$t: ${secs} s" >&2
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$art/$t-" -print_final_stats=1 "$corpus/$t" 2>"$build/fuzz/$t.log"; then
    echo "fuzz_$t FOUND A PROBLEM: see $build/fuzz/$t.log and $art/" >&2
    tail -30 "$build/fuzz/$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$build/fuzz/$t.log" | tail -2 >&2
  fi
done
exit $status
