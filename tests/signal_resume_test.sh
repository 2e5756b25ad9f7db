#!/usr/bin/env bash
# SIGINT / SIGTERM as Slurm and Ctrl-C send them, to real processes:
#  - `handsim run` on SIGINT mid-run exits 130: no trajectory.csv, no temp file,
#    trajectory.partial.csv kept, meta.json status "interrupted";
#  - `handsim sweep` on SIGTERM mid-sweep exits 143: no temp dir, every runs/<id>/
#    complete, summary.csv lists exactly those; `--resume` then exits 0 and its
#    summary.csv equals an uninterrupted sweep's byte for byte.
# Usage: signal_resume_test.sh HANDSIM_CLI
set -euo pipefail
cli=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$(cd "$(dirname "$0")/.." && pwd)
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
fail() { echo "signal_resume: FAIL: $*" >&2; exit 1; }

cat > "$work/base.yaml" <<YAML
hand:
  urdf: $src/model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 45, j2: 60}
controller:
  kind: joint_ct
  omega_n_rad_per_s: 20
  time_constant_s: 0.02
  targets_deg: {j1: 15, j2: 30}
integrator: {name: rk-merson, accuracy: 1.0e-7}
sample_interval_s: 0.0005
output: {plots: false}
YAML
{ cat "$work/base.yaml"; echo "duration_s: 200.0"; } > "$work/long.yaml"
{ cat "$work/base.yaml"; cat <<YAML; } > "$work/sweep.yaml"
duration_s: 0.5
sweep:
  parameters:
    - path: controller.omega_n_rad_per_s
      values: [5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60]
YAML

# waits (up to 20 s) until the command $2... succeeds, or fails the test naming $1
wait_for() {
  local what=$1
  shift
  for _ in $(seq 200); do
    if "$@"; then return 0; fi
    sleep 0.1
  done
  fail "timed out waiting for $what"
}
finished_runs() { ls "$work/k/runs" 2> /dev/null | grep -cv '\.tmp\.' || true; }
two_finished() { [ "$(finished_runs)" -ge 2 ]; }

# handsim run, SIGINT once samples are being written
"$cli" run "$work/long.yaml" --out "$work/run" > "$work/run.log" 2>&1 &
pid=$!
wait_for "the run's first rows" test -s "$work/run/trajectory.csv.partial"
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" = 130 ] || fail "run: exit $rc after SIGINT, expected 130: $(cat "$work/run.log")"
grep -q "handsim: interrupted by SIGINT at t = " "$work/run.log" || fail "run: no message: $(cat "$work/run.log")"
[ ! -e "$work/run/trajectory.csv" ] || fail "run: trajectory.csv exists after SIGINT"
[ ! -e "$work/run/trajectory.csv.partial" ] || fail "run: temp file left"
ls "$work/run" | grep -q '\.tmp\.' && fail "run: temp file left: $(ls "$work/run")"
"$py" - "$work/run" <<'PY' || fail "run: meta.json does not describe the interrupted run"
import json, sys
d = sys.argv[1]
m = json.load(open(d + "/meta.json"))
assert m["status"] == "interrupted", m["status"]
assert m["reason"].startswith("interrupted by SIGINT at t = "), m["reason"]
assert 0 < m["t_end_s"] < 200, m["t_end_s"]
text = open(d + "/" + m["trajectory"]).read()
assert m["trajectory"] == "trajectory.partial.csv"
assert text.count("\n") - 1 == m["samples"] > 0, (text.count("\n"), m["samples"])
PY

# handsim sweep: the uninterrupted reference, then SIGTERM after two runs and --resume
"$cli" sweep "$work/sweep.yaml" --out "$work/ref" --jobs 2 > /dev/null 2>&1 || fail "reference sweep failed"
"$cli" sweep "$work/sweep.yaml" --out "$work/k" --jobs 2 > "$work/k.log" 2>&1 &
pid=$!
wait_for "two finished runs" two_finished
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" = 143 ] || fail "sweep: exit $rc after SIGTERM, expected 143: $(cat "$work/k.log")"
grep -q "handsim: sweep interrupted by SIGTERM: [0-9]* runs not done (their temp folders removed); .*--resume. continues" \
  "$work/k.log" || fail "sweep: no message: $(cat "$work/k.log")"
ls "$work/k/runs" | grep -q '\.tmp\.' && fail "sweep: temp dirs left: $(ls "$work/k/runs")"
done_runs=$(finished_runs)
[ "$done_runs" -lt 12 ] || fail "the sweep finished before SIGTERM landed"
"$py" - "$work/k" "$done_runs" <<'PY' || fail "sweep: inconsistent state after SIGTERM"
import json, os, sys
d, n = sys.argv[1], int(sys.argv[2])
for name in os.listdir(d + "/runs"):
    m = json.load(open(os.path.join(d, "runs", name, "meta.json")))
    assert m["status"] == "ok", name
    text = open(os.path.join(d, "runs", name, m["trajectory"])).read()
    assert text.count("\n") - 1 == m["samples"], name
rows = open(d + "/summary.csv").read().splitlines()[1:]
assert len(rows) == n, (len(rows), n)
PY
"$cli" sweep "$work/sweep.yaml" --out "$work/k" --jobs 2 --resume > "$work/k2.log" 2>&1 || fail "resume failed: $(cat "$work/k2.log")"
cmp "$work/ref/summary.csv" "$work/k/summary.csv" || fail "summary.csv differs from the uninterrupted sweep"
ls "$work/k/runs" | grep -q '\.tmp\.' && fail "temp dirs left after resume"
echo "signal_resume: ok (run: exit 130; sweep: exit 143 with $done_runs of 12 runs done, resume equal byte for byte)"
