#!/usr/bin/env bash
# The acceptance audits of the risk campaigns (docs/campaigns.md, "Measured"): 2,000 randomized episodes
# each of phantom_cleared, phantom_persistent and limited_fov_intersection, run one campaign after
# the other with local worker processes at the lowest CPU priority (nice 19: the machine may be
# shared). Resumable: run the same command again after an interruption and only the missing
# episodes run. Each campaign's wall time of this invocation is appended to OUT/<name>/wall_time.txt.
#
#   bash scripts/campaign-audit.sh [--dtmpc PROGRAM] [--out DIR] [--jobs N] [SPEC...]
#
# Defaults: PROGRAM build/ci/src/dtmpc, DIR campaigns/audit, N 2, the three audit specs in
# scenarios/campaigns/. Exit status: non-zero when a campaign is incomplete or has errors.
set -euo pipefail
cd "$(dirname "$0")/.."
dtmpc=build/ci/src/dtmpc
out=campaigns/audit
jobs=2
specs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --dtmpc) dtmpc="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "campaign-audit.sh: unknown option $1" >&2; exit 2 ;;
    *) specs+=("$1"); shift ;;
  esac
done
if [[ ${#specs[@]} -eq 0 ]]; then
  specs=(scenarios/campaigns/audit_phantom_cleared.json
         scenarios/campaigns/audit_phantom_persistent.json
         scenarios/campaigns/audit_limited_fov.json)
fi
[[ -x "$dtmpc" ]] || { echo "campaign-audit.sh: $dtmpc is not an executable (build it first)" >&2; exit 2; }
status=0
for spec in "${specs[@]}"; do
  name=$(basename "$spec" .json)
  mkdir -p "$out/$name"
  start=$(date +%s)
  rc=0
  nice -n 19 "$dtmpc" campaign "$spec" --out "$out/$name" --jobs "$jobs" || rc=$?
  end=$(date +%s)
  echo "$(date -u +%FT%TZ) $name: $((end - start)) s wall, exit $rc" | tee -a "$out/$name/wall_time.txt"
  [[ $rc -eq 0 ]] || status=$rc
done
exit $status
