#!/usr/bin/env bash
# The solution files of `dtmpc run FILE.xml --commonroad-solution OUT.xml`
# validate (xmllint, Debian libxml2-utils) against CommonRoad's solution schema
# (scenarios/commonroad/CommonRoadSolution_schema.xsd, from commonroad-io) and
# against tests/commonroad/commonroad_solution_strict.xsd, the part of the
# format dtmpc writes, stricter where CommonRoad's reader is (see its header);
# and the strict schema rejects solutions that break the format, so the check
# can fail.
#
#   tests/commonroad/solution_schema_test.sh DTMPC_EXECUTABLE
set -euo pipefail

DTMPC=$1
here=$(cd "$(dirname "$0")" && pwd)
samples=$here/../../scenarios/commonroad
official=$samples/CommonRoadSolution_schema.xsd
strict=$here/commonroad_solution_strict.xsd
command -v xmllint >/dev/null || { echo "FAIL: xmllint not found (scripts/install-deps.sh installs libxml2-utils)"; exit 1; }

W=$(mktemp -d /tmp/dtmpc_solution_schema.XXXXXX)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# ZAM_Tutorial-1_2 carries the benchmark id of ZAM_Tutorial-1_1 in its file: the
# solution names the scenario as the file does (as commonroad-io's writer would).
for sample in ZAM_Tutorial-1_1_T-1:SM1:ZAM_Tutorial-1_1_T-1:KS:ksState \
              ZAM_Tutorial-1_2_T-1:JB1:ZAM_Tutorial-1_1_T-1:ST:stState; do
  IFS=: read -r name cost id model state <<<"$sample"
  out=$W/$name.xml
  "$DTMPC" run "$samples/$name.xml" --deterministic --quiet --cost-function "$cost" \
    --vehicle-model "$model" --commonroad-solution "$out" >"$W/$name.log" 2>&1 ||
    { cat "$W/$name.log"; fail "dtmpc run $name"; }
  xmllint --noout --schema "$official" "$out" || fail "$name: invalid by CommonRoad's schema"
  xmllint --noout --schema "$strict" "$out" || fail "$name: invalid by the strict schema"
  grep -q "benchmark_id=\"${model}1:$cost:$id:2020a\"" "$out" ||
    fail "$name: benchmark id $(grep -o 'benchmark_id="[^"]*"' "$out")"
  states=$(grep -c "<$state>" "$out")
  [ "$states" -ge 2 ] || fail "$name: $states states"
  echo "ok: $name -> ${model}1:$cost:$id:2020a, $states states, valid"
done

# The strict schema refuses what CommonRoad's reader refuses.
good=$W/ZAM_Tutorial-1_2_T-1.xml
refuse() {
  local what=$1 expr=$2
  sed -E "$expr" "$good" >"$W/bad.xml"
  cmp -s "$good" "$W/bad.xml" && fail "the edit for '$what' changed nothing"
  if xmllint --noout --schema "$strict" "$W/bad.xml" 2>/dev/null; then fail "accepted: $what"; fi
  echo "ok: refused $what"
}
refuse "a state without slipAngle" '0,/<slipAngle>[^<]*<\/slipAngle>/s///'
refuse "an unknown vehicle type" 's/benchmark_id="ST1:/benchmark_id="ST4:/'
refuse "an unknown cost function" 's/:JB1:/:XX1:/'
refuse "a fractional time step" '0,/<time>0<\/time>/s//<time>0.5<\/time>/'
refuse "a non-numeric planning problem" 's/planningProblem="[0-9]+"/planningProblem="p1"/'
refuse "a state element of another model" '0,/<slipAngle>/s//<rollAngle>0<\/rollAngle><slipAngle>/'
echo "PASS"
