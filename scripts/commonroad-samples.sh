#!/usr/bin/env bash
# Runs every CommonRoad sample in scenarios/commonroad/ in closed loop and
# prints the per-sample table of docs/commonroad.md (Markdown, on stdout):
# obstacles, CommonRoad collision verdict, goal verdict, min true gap, max
# deceleration and solve times (wall ms: median / p95 / max of the replans).
# Each run's full summary goes to stderr. Usage, from the repository root,
# after a build:
#   bash scripts/commonroad-samples.sh [path/to/dtmpc] [extra run options...]
# e.g. `bash scripts/commonroad-samples.sh build/ci/src/dtmpc --deterministic`
# (the iterations budget: verdicts independent of the machine's load).
set -euo pipefail
dtmpc=${1:-build/release/src/dtmpc}
shift || true
if [[ ! -x $dtmpc ]]; then
  echo "no dtmpc executable at $dtmpc (build first: bash scripts/run.sh)" >&2
  exit 2
fi

# The value of summary line `label` (the text after the label's column).
field() { sed -n "s/^  $2 *//p" "$1" | head -n 1; }

echo "| sample | obstacles | collision-free (CommonRoad) | goal reached | min true gap | max decel | solve ms median / p95 / max |"
echo "|---|---|---|---|---|---|---|"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for file in scenarios/commonroad/*.xml; do
  echo "== $file" >&2
  "$dtmpc" run "$file" --quiet "$@" >"$out" 2>&1 || { cat "$out" >&2; exit 1; }
  cat "$out" >&2
  dynamic=$(grep -c '<dynamicObstacle' "$file" || true)
  static=$(grep -c '<staticObstacle' "$file" || true)
  obstacles="$dynamic dynamic"
  ((static > 0)) && obstacles+=", $static static"
  # "yes (no overlap in 36 time steps with 3 obstacles)" / "no (overlaps obstacle 468 at ...)"
  collision=$(field "$out" "CommonRoad collision-free" | sed -E 's/^(yes|no) \((.*)\)$/\1: \2/')
  goal=$(field "$out" "goal reached" | sed -E 's/^(yes|no) \((not reached: )?(.*)\)$/\1: \3/')
  gap=$(field "$out" "min true gap" | sed -E 's/ \(.*//')
  decel=$(field "$out" "max deceleration")
  # "17 (solve ms median 178.6, p95 438.4, max 869.2; iterations median 14)"
  solve=$(field "$out" "replans" | sed -E 's/.*median ([0-9.]+), p95 ([0-9.]+), max ([0-9.]+);.*/\1 \/ \2 \/ \3/')
  echo "| $(basename "$file" .xml) | $obstacles | $collision | $goal | $gap | $decel | $solve |"
done
