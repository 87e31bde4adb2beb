#!/usr/bin/env bash
# Builds the sanitize preset (clang, AddressSanitizer + UndefinedBehaviorSanitizer at -O1, with
# the libFuzzer targets) and runs the whole test suite under it (docs/robustness.md). Any ASan
# or UBSan report aborts its test (ASAN_OPTIONS abort_on_error, UBSAN_OPTIONS halt_on_error,
# set by the test preset), so "100% tests passed" means the suite ran clean.
#
#   bash scripts/sanitize.sh [-j N] [CTEST_ARGS...]      e.g. bash scripts/sanitize.sh -R scenario
#
# The build is heavy (every file compiled again with instrumentation): it runs at nice 10 with
# -j2 unless -j says otherwise; ccache is used when installed. Exit status: ctest's.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=2
if [[ "${1:-}" == "-j" ]]; then jobs="$2"; shift 2; fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake --preset sanitize "${launcher[@]}"
nice -n 10 cmake --build --preset sanitize -j "$jobs"
nice -n 10 ctest --preset sanitize -j "$jobs" "$@"
