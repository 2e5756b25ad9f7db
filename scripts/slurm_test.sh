#!/usr/bin/env bash
# Real Slurm test of `handsim sweep --slurm` on a throw-away single-node cluster.
#
#   sudo bash scripts/slurm_test.sh      (after a build; HANDSIM=path overrides build/handsim)
#
# Installs Debian's slurm-wlm and munge if missing, creates the munge key if
# missing, starts munged (unless one already answers), writes
# /etc/slurm/slurm.conf for this host (refuses to replace one it did not write),
# starts slurmctld and slurmd with state, spool and logs in a temp dir, then:
#   1. a 15-run sweep as an array of 4 tasks (--submit: array + afterok merge job):
#      the merged summary.csv must equal a local `--jobs 2` sweep byte for byte;
#   2. the same sweep in a new DIR: one array task is scancel'ed while it runs
#      (after its first finished run), the merge job can then never start and is
#      cancelled; the task is resubmitted (sbatch --array=I) with a new merge job:
#      it must skip the runs it finished, and the summary must again be equal,
#      with every run present once and no temp dirs left.
# Every wait is bounded (SLURM_TEST_TIMEOUT_S, default 300 s in all). The daemons
# this script started are stopped by their pids on exit, and the slurm.conf it
# wrote is removed. Exit 0: passed; 1: failed; 2: Slurm cannot run here (why is
# printed, with the daemon logs).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
HANDSIM="${HANDSIM:-$ROOT/build/handsim}"
TIMEOUT_S="${SLURM_TEST_TIMEOUT_S:-300}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
MARKER="# written by handsim scripts/slurm_test.sh"
CONF=/etc/slurm/slurm.conf
T0=$(date +%s)

log() { echo "slurm_test [$(( $(date +%s) - T0 )) s]: $*"; }
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }
logs_tail() {
  for f in "$T"/log/*; do [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done >&2 || true
}
cannot_run() { echo "slurm_test: CANNOT RUN SLURM HERE: $*" >&2; logs_tail; exit 2; }

[ "$(id -u)" -eq 0 ] || cannot_run "needs root (installs packages, starts munged/slurmctld/slurmd as root); run with sudo"
[ -x "$HANDSIM" ] || fail "no handsim binary at $HANDSIM (build first: cmake --build build --target handsim_cli)"
HANDSIM="$(readlink -f "$HANDSIM")"

# --- packages -----------------------------------------------------------------
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing ${missing[*]}"
  apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

T="$(mktemp -d /tmp/handsim_slurm_test.XXXXXX)"
chmod 755 "$T"
mkdir -p "$T/log" "$T/state" "$T/spool"
STARTED_PIDS=()
WROTE_CONF=0
cleanup() {
  local rc=$?
  for pid in "${STARTED_PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${STARTED_PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  [ "$WROTE_CONF" -eq 1 ] && rm -f "$CONF"
  if [ "$rc" -eq 0 ]; then rm -rf "$T"; else echo "slurm_test: logs and outputs kept in $T" >&2; fi
}
trap cleanup EXIT

# --- munge ----------------------------------------------------------------------
if [ ! -s /etc/munge/munge.key ]; then
  log "creating /etc/munge/munge.key"
  mkdir -p /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
fi
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  log "munged already running: using it"
else
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  chmod 755 /run/munge
  touch "$T/log/munged.log" && chown munge:munge "$T/log/munged.log"
  runuser -u munge -- /usr/sbin/munged --log-file="$T/log/munged.log" \
    || cannot_run "munged did not start (see $T/log/munged.log)"
  for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
  STARTED_PIDS+=("$(cat /run/munge/munged.pid)")
  munge -n | unmunge >/dev/null || cannot_run "munge credentials do not round-trip"
  log "munged started (pid ${STARTED_PIDS[-1]})"
fi

# --- slurm.conf and daemons -----------------------------------------------------------
if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null; then
  cannot_run "a slurmctld or slurmd is already running on this machine; not touching it"
fi
if [ -e "$CONF" ] && ! grep -qF "$MARKER" "$CONF"; then
  cannot_run "$CONF exists and was not written by this script; not replacing it"
fi
HOST="$(hostname -s)"
CPUS="$(nproc)"
MEM_MB="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
mkdir -p /etc/slurm
cat > "$CONF" <<EOF
$MARKER ($T); removed when it ends.
ClusterName=handsimtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
KillWait=5
SchedulerParameters=sched_min_interval=100000
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=handsim Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
WROTE_CONF=1
slurmctld -D -c > "$T/log/slurmctld.out" 2>&1 &
STARTED_PIDS+=($!)
CTLD_PID=$!
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
scontrol ping 2>/dev/null | grep -q UP || cannot_run "slurmctld does not answer (see $T/log/slurmctld.log)"
slurmd -D > "$T/log/slurmd.out" 2>&1 &
STARTED_PIDS+=($!)
SLURMD_PID=$!
for _ in $(seq 150); do
  state="$(sinfo -h -n "$HOST" -o %T 2>/dev/null || true)"
  [ "$state" = idle ] && break
  kill -0 "$SLURMD_PID" 2>/dev/null || cannot_run "slurmd exited (see $T/log/slurmd.log)"
  sleep 0.2
done
[ "$state" = idle ] || cannot_run "node $HOST is '$state', not idle (see $T/log/slurmd.log)"
log "slurmctld (pid $CTLD_PID) and slurmd (pid $SLURMD_PID) up: node $HOST, $CPUS CPUs, $MEM_MB MB"

# --- helpers --------------------------------------------------------------------
remaining() { echo $(( TIMEOUT_S - ($(date +%s) - T0) )); }
# Waits until none of the given jobs is pending or running (bounded).
wait_jobs() {
  while [ -n "$(squeue -h -j "$(IFS=,; echo "$*")" -o %i 2>/dev/null)" ]; do
    [ "$(remaining)" -gt 0 ] || fail "timeout (${TIMEOUT_S} s) waiting for jobs $*; squeue: $(squeue -h)"
    sleep 0.5
  done
}
# Every task of job $1 finished in state $2.
expect_state() {
  local states
  states="$(scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ')"
  [ "$states" = "JobState=$2 " ] || fail "job $1: expected every task $2, got: ${states:-nothing}"
}
# Finished runs of shard $2/$3 in sweep dir $1.
finished_in_shard() {
  "$PY" - "$1" "$2" "$3" <<'EOF'
import json, os, sys
d, i, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
runs = json.load(open(os.path.join(d, "sweep.json")))["runs"]
print(sum(1 for r in runs if r["index"] % n == i and os.path.exists(os.path.join(d, "runs", r["id"], "meta.json"))))
EOF
}
submitted_id() { sed -n "s/^submitted $1 job \([0-9]*\).*/\1/p"; }

# --- the sweep --------------------------------------------------------------------
CFG="$T/slurm_sweep.yaml"
sed -e "s#urdf: .*#urdf: $ROOT/model/hands/planar_finger.urdf#" \
    -e "s#^duration_s: .*#duration_s: 6.0#" \
    -e "s#^sample_interval_s: .*#sample_interval_s: 1.0e-3#" \
    "$ROOT/experiments/configs/stiffness_sweep.yaml" > "$CFG"
N_TASKS=4
"$HANDSIM" sweep "$CFG" --out "$T/local" --jobs 2 > "$T/log/local.out" 2>&1 || fail "local sweep failed: $(cat "$T/log/local.out")"
N_RUNS="$(($(wc -l < "$T/local/summary.csv") - 1))"
[ "$N_RUNS" -ge 8 ] || fail "the test sweep has only $N_RUNS runs"
log "local --jobs 2 sweep: $N_RUNS runs"

# 1. array + dependent merge, as a user submits it
"$HANDSIM" sweep "$CFG" --out "$T/cluster1" --slurm --array-size "$N_TASKS" --submit > "$T/log/submit1.out" 2>&1 ||
  fail "--slurm --submit failed: $(cat "$T/log/submit1.out")"
A1="$(submitted_id array < "$T/log/submit1.out")"
M1="$(submitted_id merge < "$T/log/submit1.out")"
[ -n "$A1" ] && [ -n "$M1" ] || fail "no job ids printed: $(cat "$T/log/submit1.out")"
log "submitted array $A1 ($N_TASKS tasks) and merge $M1"
wait_jobs "$A1" "$M1"
expect_state "$A1" COMPLETED
expect_state "$M1" COMPLETED
cmp "$T/cluster1/summary.csv" "$T/local/summary.csv" || fail "merged summary differs from the local one (phase 1)"
log "phase 1 passed: the merged summary equals the local --jobs 2 summary byte for byte"

# 2. one task scancel'ed while it runs, then resubmitted
K=0
"$HANDSIM" sweep "$CFG" --out "$T/cluster2" --slurm --array-size "$N_TASKS" --submit > "$T/log/submit2.out" 2>&1 ||
  fail "--slurm --submit failed: $(cat "$T/log/submit2.out")"
A2="$(submitted_id array < "$T/log/submit2.out")"
M2="$(submitted_id merge < "$T/log/submit2.out")"
SHARD_RUNS="$("$PY" -c "print(len(range($K, $N_RUNS, $N_TASKS)))")"
while [ "$(finished_in_shard "$T/cluster2" $K $N_TASKS)" -lt 1 ]; do
  [ "$(remaining)" -gt 0 ] || fail "timeout waiting for task ${A2}_$K to finish its first run"
  sleep 0.1
done
scancel "${A2}_$K"
wait_jobs "${A2}_$K"
DONE_K="$(finished_in_shard "$T/cluster2" $K $N_TASKS)"
expect_state "${A2}_$K" CANCELLED
[ "$DONE_K" -lt "$SHARD_RUNS" ] ||
  fail "task ${A2}_$K finished all $SHARD_RUNS runs before scancel took effect: make the test runs longer"
TMP_LEFT="$(find "$T/cluster2/runs" -mindepth 1 -maxdepth 1 -name '*.tmp.*' | wc -l)"
log "scancel ${A2}_$K after $DONE_K of its $SHARD_RUNS runs ($TMP_LEFT unfinished run dir(s) left behind)"
wait_jobs "$A2"
scontrol -o show job "$M2" | grep -q "JobState=PENDING" || fail "merge job $M2 should wait forever after a cancelled task"
scancel "$M2"
set +e
"$HANDSIM" merge "$T/cluster2" --out "$T/partial" > "$T/log/partial.out" 2>&1
rc=$?
set -e
[ "$rc" -eq 4 ] || fail "merge of the incomplete sweep should report missing runs (exit 4), got $rc"
A3="$(sbatch --parsable --array=$K "$T/cluster2/sweep.sbatch" | cut -d';' -f1)"
M3="$(sbatch --parsable --dependency=afterok:"$A3" "$T/cluster2/merge.sbatch" | cut -d';' -f1)"
log "resubmitted task $K as job $A3, merge $M3"
wait_jobs "$A3" "$M3"
expect_state "$A3" COMPLETED
expect_state "$M3" COMPLETED
OUT3="$T/cluster2/slurm/sweep-${A3}_$K.out"
grep -q "$SHARD_RUNS of $N_RUNS runs selected, $((SHARD_RUNS - DONE_K)) ran, $DONE_K skipped (complete)" "$OUT3" ||
  fail "the resubmitted task did not resume: $(cat "$OUT3")"
cmp "$T/cluster2/summary.csv" "$T/local/summary.csv" || fail "merged summary differs from the local one (phase 2)"
[ "$(find "$T/cluster2/runs" -mindepth 1 -maxdepth 1 -name '*.tmp.*' | wc -l)" -eq 0 ] || fail "temp dirs left in runs/"
[ "$(find "$T/cluster2/runs" -mindepth 1 -maxdepth 1 -type d | wc -l)" -eq "$N_RUNS" ] || fail "runs/ does not hold $N_RUNS runs"
log "phase 2 passed: killed task resumed ($DONE_K skipped, $((SHARD_RUNS - DONE_K)) ran), summary equal, no duplicates"
log "PASS"
