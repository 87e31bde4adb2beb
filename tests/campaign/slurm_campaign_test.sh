#!/usr/bin/env bash
# dtmpc campaign on a real one-node Slurm cluster that this test starts and
# stops: munged, slurmctld and slurmd from Debian's munge and slurm-wlm, with
# a generated slurm.conf in a temporary directory (SlurmUser root,
# proctrack/linuxproc, task/none, select/cons_tres, free ports on 127.0.0.1,
# one node with this machine's cores). Asserts that
#   1. a campaign through --slurm (sbatch --array, chunked) gives the same
#      outcome table as through --jobs 2;
#   2. killing an array task mid-run leaves its unfinished episodes missing,
#      and the same --slurm command then completes the campaign with the same
#      table.
# Daemons are stopped by pid, also on failure.
#
#   tests/campaign/slurm_campaign_test.sh DTMPC_EXECUTABLE
set -euo pipefail

DTMPC=$1
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"; exit 1; }
done
if [ "$(id -u)" -ne 0 ]; then echo "FAIL: the test cluster runs its daemons as root (SlurmUser root)"; exit 1; fi

W=$(mktemp -d /tmp/dtmpc_slurm_test.XXXXXX)
chmod 755 "$W"
daemons=()
ok=0
cleanup() {
  for pid in "${daemons[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${daemons[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "$ok" = 1 ]; then rm -rf "$W"; else echo "logs kept in $W"; tail -n 20 "$W"/*.log 2>/dev/null || true; fi
}
trap cleanup EXIT

fail() { echo "FAIL: $*"; exit 1; }

free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    if ! (echo >/dev/tcp/127.0.0.1/$p) 2>/dev/null; then echo $p; return; fi
  done
}

wait_for() {  # wait_for SECONDS COMMAND...: until COMMAND succeeds
  local deadline=$((SECONDS + $1)); shift
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

# munge with its own key and socket.
mkdir -p "$W/munge" "$W/state" "$W/spool"
chmod 711 "$W/munge"
head -c 1024 /dev/urandom > "$W/munge/munge.key"
chmod 400 "$W/munge/munge.key"
munged -F -f --key-file="$W/munge/munge.key" --socket="$W/munge/munge.socket" \
  --log-file="$W/munged.log" --pid-file="$W/munge/munged.pid" --seed-file="$W/munge/seed" \
  >"$W/munged.out.log" 2>&1 &
daemons+=($!)
wait_for 10 test -S "$W/munge/munge.socket" || fail "munged did not start"

HOST=$(hostname -s)
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
[ "$CTLD_PORT" != "$SLURMD_PORT" ] || SLURMD_PORT=$((CTLD_PORT + 1))
cat > "$W/slurm.conf" <<CONF
ClusterName=dtmpctest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$W/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$W/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$W/slurmctld.log" 2>&1 &
daemons+=($!)
wait_for 30 scontrol ping || fail "slurmctld did not answer"
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$W/slurmd.log" 2>&1 &
daemons+=($!)
wait_for 60 sh -c "sinfo -h -o %t | grep -qx idle" || fail "the node did not come up idle"
echo "cluster up: $HOST, $(nproc) CPUs, slurmctld :$CTLD_PORT, slurmd :$SLURMD_PORT"

# Two scenarios, 12 short episodes each.
cat > "$W/spec.json" <<'SPEC'
{
  "name": "slurmtest",
  "seed": 31,
  "episodes": 12,
  "set": {"/duration_s": 1.0, "/config/solver/time_budget_s": 2.0},
  "factors": [{"path": "/config/sensor/seed", "seed": true},
              {"path": "/ego/speed_mps", "uniform": [8.0, 10.0]}],
  "scenarios": [{"scenario": "phantom_cleared"}, {"scenario": "phantom_persistent"}]
}
SPEC

outcome() { sed '/^Solve time/,$d' "$1/summary.md"; }

"$DTMPC" campaign "$W/spec.json" --out "$W/local" --jobs 2 --quiet >"$W/local.log" 2>&1 ||
  fail "--jobs 2 campaign failed: $(tail -5 "$W/local.log")"
"$DTMPC" campaign "$W/spec.json" --out "$W/slurm" --slurm --chunk-size 5 --quiet >"$W/slurm.log" 2>&1 ||
  fail "--slurm campaign failed: $(tail -5 "$W/slurm.log")"
grep -q "24 episodes in 5 array tasks" "$W/slurm.log" || fail "expected 5 array tasks: $(head -3 "$W/slurm.log")"
[ "$(ls "$W"/slurm/slurm/*.out | wc -l)" = 5 ] || fail "expected 5 task logs"
diff <(outcome "$W/local") <(outcome "$W/slurm") || fail "--slurm and --jobs 2 tables differ"
echo "PASS: --slurm (5 array tasks) gives the --jobs 2 table"
outcome "$W/slurm"

# Kill array task 0 (episodes 0-11) once its first episode is written.
"$DTMPC" campaign "$W/spec.json" --out "$W/kill" --emit-slurm --chunk-size 12 >/dev/null
job=$(sbatch --parsable "$W/kill/campaign.sbatch")
job=${job%%;*}
wait_for 120 test -f "$W/kill/episodes/phantom_cleared/000000.json" || fail "task 0 wrote nothing"
scancel "${job}_0"
wait_for 120 sh -c "[ -z \"\$(squeue -h -j $job)\" ]" || fail "the array did not end"
status=$("$DTMPC" campaign --status "$W/kill")
echo "$status"
echo "$status" | grep -q "missing" || fail "killing task 0 left nothing missing"
"$DTMPC" campaign "$W/spec.json" --out "$W/kill" --slurm --chunk-size 12 --quiet >"$W/resume.log" 2>&1 ||
  fail "resume failed: $(tail -5 "$W/resume.log")"
"$DTMPC" campaign --status "$W/kill" | grep -q "complete: 24 / 24" || fail "resume did not complete"
diff <(outcome "$W/local") <(outcome "$W/kill") || fail "the resumed table differs"
echo "PASS: a killed task resumes with the same --slurm command, same table"
ok=1
