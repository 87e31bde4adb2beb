#!/usr/bin/env bash
# An independent DDS peer against dtmpc's transport settings: Cyclone's ddsperf (cyclonedds-tools)
# runs ping/pong between two processes with the project's loopback configuration
# (src/dds/cyclonedds-loopback.xml), once with minimal samples and once with 32 KiB samples (a
# plan's size: fragmented over UDP). Fails unless both processes match and at least 50
# round trips complete each time. Both processes stop by themselves (-D); the pong is killed by
# its pid should the ping fail. A discovery tag of this script's pid (as the C++ tests'
# use_loopback_config()) keeps it apart from the same test run at the same time from another
# checkout on the same domain id.
#
#   tests/dds/ddsperf_pingpong.sh CONFIG.xml DOMAIN OUT_DIR
set -uo pipefail
config="$1"
domain="$2"
out="$3"
mkdir -p "$out"
export CYCLONEDDS_URI="file://$config,<CycloneDDS><Domain id=\"any\"><Discovery><Tag>dtmpc-test-$$</Tag></Discovery></Domain></CycloneDDS>"

round() {
  local name="$1"; shift
  ddsperf -i "$domain" -D 8 -Qminmatch:1 -Qinitwait:30 pong > "$out/pong_$name.log" 2>&1 &
  local pong=$!
  ddsperf -i "$domain" -D 5 -Qminmatch:1 -Qinitwait:30 -Qroundtrips:50 ping "$@" \
    > "$out/ping_$name.log" 2>&1
  local ping_rc=$?
  if [ "$ping_rc" -ne 0 ]; then kill "$pong" 2>/dev/null; fi
  wait "$pong"
  local pong_rc=$?
  echo "ddsperf $name: ping exit $ping_rc, pong exit $pong_rc"
  grep ' cnt ' "$out/ping_$name.log" | tail -1
  [ "$ping_rc" -eq 0 ] && [ "$pong_rc" -eq 0 ]
}

round small 50Hz || exit 1
round plan_sized 20Hz size 32KiB || exit 1
