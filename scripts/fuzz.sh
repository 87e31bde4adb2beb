#!/usr/bin/env bash
# Runs each libFuzzer target of tests/fuzz/ for a bounded time from seed corpora made from
# scenarios/ (docs/robustness.md). Needs the sanitize build (clang, ASan + UBSan, libFuzzer):
#
#   cmake --preset sanitize && cmake --build --preset sanitize -j2 \
#       --target fuzz_scenario_loader fuzz_server_requests fuzz_dds_samples make_seeds
#   bash scripts/fuzz.sh [--seconds N] [--build DIR] [--out DIR] [TARGET...]
#
# Defaults: 60 s per target, build/sanitize, findings and logs in build/sanitize/fuzz/, every
# target (scenario_loader server_requests dds_samples). Each target runs at nice 19 with a 30 s
# per-input timeout; a crash, sanitizer report, timeout or out-of-memory leaves the input in
# OUT/<target>/ and makes the exit status 1. Prints one line per target: executions, seconds,
# executions per second, corpus size, findings.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
build=build/sanitize
out=""
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -gt 0 ]] || targets=(scenario_loader server_requests dds_samples)
out=${out:-$build/fuzz}
bin=$build/tests/fuzz
for t in "${targets[@]}"; do
  [[ -x $bin/fuzz_$t ]] || {
    echo "fuzz.sh: $bin/fuzz_$t is missing: build it (see the header of $0)" >&2; exit 2; }
done
[[ -x $bin/make_seeds ]] || { echo "fuzz.sh: $bin/make_seeds is missing" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/dtmpc-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
"$bin/make_seeds" "$work/seeds"

status=0
report=()
for t in "${targets[@]}"; do
  mkdir -p "$out/$t" "$work/corpus/$t"
  log="$out/$t.log"
  rc=0
  # The server target's temporary user scenarios go below $work (removed on exit).
  TMPDIR="$work" nice -n 19 "$bin/fuzz_$t" -max_total_time="$seconds" -timeout=30 \
    -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/$t/" \
    "$work/corpus/$t" "$work/seeds/$t" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  corpus=$(find "$work/corpus/$t" -type f | wc -l)
  findings=$(find "$out/$t" -type f | wc -l)
  line="$t: ${execs:-?} executions in ${seconds} s (${rate:-?}/s), corpus ${corpus} new inputs, ${findings} findings, exit ${rc}"
  echo "fuzz.sh: $line"
  report+=("$line")
  if [[ $rc -ne 0 || $findings -ne 0 ]]; then
    status=1
    echo "fuzz.sh: $t failed; the log is $log:" >&2
    grep -m 20 -E "ERROR|SUMMARY|fuzz_[a-z_]+: |runtime error" "$log" >&2 || tail -20 "$log" >&2
  fi
done
printf '%s\n' "${report[@]}" >"$out/summary.txt"
exit $status
