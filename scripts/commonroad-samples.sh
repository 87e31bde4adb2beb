#!/usr/bin/env bash
# Runs every CommonRoad sample in scenarios/commonroad/ in closed loop and
# prints each run's summary (goal reached, CommonRoad collision verdict, min
# true gap, max deceleration, solve times) — the per-sample report of
# docs/commonroad.md. Usage, from the repository root, after a build:
#   bash scripts/commonroad-samples.sh [path/to/dtmpc] [extra run options...]
set -euo pipefail
dtmpc=${1:-build/release/src/dtmpc}
shift || true
if [[ ! -x $dtmpc ]]; then
  echo "no dtmpc executable at $dtmpc (build first: bash scripts/run.sh)" >&2
  exit 2
fi
for file in scenarios/commonroad/*.xml; do
  echo "== $file"
  "$dtmpc" run "$file" --quiet "$@"
done
