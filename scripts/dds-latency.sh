#!/usr/bin/env bash
# The DDS loop's added latency over the in-process loop (the target: p99 <= 2 ms per
# replan on loopback), pooled over RUNS lockstep runs of `dtmpc node` + `dtmpc sim --dds` so the
# p99 rests on hundreds of replans (docs/ros2.md, "Measured").
#
#   bash scripts/dds-latency.sh [RUNS] [SCENARIO]      defaults: 7 runs of s_shape_two_groups
#
# Each run pairs a node and a sim on their own domain (190 + run); the sim writes the round trip,
# the node's Planner::replan time and their difference for every answered replan
# (`dtmpc sim --latency-out`). Prints per-run and pooled median / p99 / max of the difference
# (nearest rank) and the machine's load average. The pooled figure is given twice: over every
# replan, and in steady state, without each run's first exchange (the warm-up: first samples on
# new readers and writers, 2-4 ms, one replan per run; a node running for an hour at 10 Hz has
# one in 36,000, these runs one in 80). Needs a built tree (build/ci). Results land in
# build/ci/dds-latency/. The figure is only meaningful on a quiet machine: with other jobs
# running it measures their scheduling delay.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-7}"
scenario="${2:-s_shape_two_groups}"
dtmpc=build/ci/src/dtmpc
[[ -x "$dtmpc" ]] || { echo "dds-latency: $dtmpc is not built (cmake --build --preset ci)" >&2; exit 2; }
out=build/ci/dds-latency
mkdir -p "$out"
rm -f "$out"/run_*.csv

node_pid=""
trap '[[ -n "$node_pid" ]] && kill -INT "$node_pid" 2>/dev/null; true' EXIT

# Nearest-rank quantiles of the added_ms column of the given CSVs: "n median p99 max";
# with SKIP=1 in the environment, without each file's first replan.
stats() {
  tail -q -n "+$((2 + ${SKIP:-0}))" "$@" | cut -d, -f4 | sort -g | awk '
    { v[NR] = $1 }
    END {
      if (NR == 0) { print "0 nan nan nan"; exit }
      m = int(0.5 * NR + 0.999999); p = int(0.99 * NR + 0.999999)
      printf "%d %.3f %.3f %.3f\n", NR, v[m], v[p], v[NR]
    }'
}

echo "dds-latency: $runs lockstep runs of $scenario, load average $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 1; i <= runs; ++i)); do
  domain=$((190 + i))
  "$dtmpc" node "$scenario" --domain "$domain" >"$out/node_$i.log" 2>&1 &
  node_pid=$!
  "$dtmpc" sim --dds "$scenario" --domain "$domain" --quiet --wait-for-node 30 \
    --latency-out "$out/run_$i.csv" >"$out/sim_$i.log" 2>&1 ||
    { echo "dds-latency: run $i failed (see $out/sim_$i.log)" >&2; exit 1; }
  kill -INT "$node_pid"
  wait "$node_pid" || true
  node_pid=""
  read -r n med p99 max < <(stats "$out/run_$i.csv")
  echo "  run $i: $n replans, added latency median $med ms, p99 $p99 ms, max $max ms"
done
read -r n med p99 max < <(stats "$out"/run_*.csv)
echo "pooled, every replan: $n replans, added latency median $med ms, p99 $p99 ms, max $max ms"
read -r n med p99 max < <(SKIP=1 stats "$out"/run_*.csv)
echo "pooled, steady state (each run's first exchange left out): $n replans, median $med ms," \
  "p99 $p99 ms, max $max ms (target p99 <= 2 ms)"
read -r n med max < <(for f in "$out"/run_*.csv; do sed -n 2p "$f"; done | cut -d, -f4 |
  sort -g | awk '{ v[NR] = $1 } END { printf "%d %.3f %.3f\n", NR, v[int(0.5 * NR + 0.999999)], v[NR] }')
echo "first exchanges (warm-up): $n, median $med ms, max $max ms;" \
  "load average $(cut -d' ' -f1-3 /proc/loadavg)"
