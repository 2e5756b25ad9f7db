#!/usr/bin/env bash
# Crash safety of `handsim sweep`: SIGKILL a real sweep process at seeded random
# moments, resume with --resume each time, and check that
#  - after every kill, each runs/<id>/ (not a *.tmp.* dir) holds a complete run:
#    meta.json parses, and its trajectory file has exactly meta.samples data rows;
#  - summary.csv, whenever present, has only whole rows and no duplicate run ids;
#  - the final summary.csv equals an uninterrupted sweep's byte for byte, and no
#    temp dir is left.
# Usage: crash_safety_test.sh HANDSIM_CLI [SEED]
set -euo pipefail
cli=$1
RANDOM=${2:-9}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$(cd "$(dirname "$0")/.." && pwd)

cat > "$work/sweep.yaml" <<YAML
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
duration_s: 1.0
sample_interval_s: 0.0005
output: {plots: false}
sweep:
  parameters:
    - path: controller.omega_n_rad_per_s
      values: [5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60]
YAML

py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
fail() { echo "crash_safety: FAIL: $*" >&2; exit 1; }

check_dir() {  # $1: sweep dir; what a reader may take for finished must be finished
  local d=$1
  "$py" - "$d" <<'PY' || fail "inconsistent state in $d"
import json, os, sys
d = sys.argv[1]
runs = os.path.join(d, "runs")
ids = set()
if os.path.isdir(runs):
    for name in os.listdir(runs):
        if ".tmp." in name:
            continue
        p = os.path.join(runs, name)
        meta = json.load(open(os.path.join(p, "meta.json")))
        traj = os.path.join(p, meta["trajectory"])
        text = open(traj).read()
        assert text.endswith("\n"), traj
        assert text.count("\n") - 1 == meta["samples"], traj
        assert meta["run_id"] == name, p
        ids.add(name)
s = os.path.join(d, "summary.csv")
if os.path.exists(s):
    text = open(s).read()
    assert text.endswith("\n"), "summary.csv truncated"
    lines = text.splitlines()
    ncol = lines[0].count(",")
    seen = set()
    for l in lines[1:]:
        assert l.count(",") == ncol, "summary.csv: short row " + l
        rid = l.split(",")[1] if lines[0].startswith("run_index") else l.split(",")[0]
        assert rid not in seen, "summary.csv: duplicate " + rid
        seen.add(rid)
PY
}

start=$(date +%s.%N)
"$cli" sweep "$work/sweep.yaml" --out "$work/ref" --jobs 2 > /dev/null 2>&1
ref_s=$(echo "$(date +%s.%N) - $start" | bc)
check_dir "$work/ref"

resume=""
kills=0
torn=0  # kills that left a half-built run (a temp dir) behind
for i in 1 2 3 4; do
  # a random moment within what is left of the sweep (finished runs are skipped)
  left=$((12 - $(ls "$work/k/runs" 2> /dev/null | grep -cv '\.tmp\.' || true)))
  delay=$(echo "scale=3; $ref_s * $left / 12 * $((RANDOM % 800)) / 1000" | bc)
  "$cli" sweep "$work/sweep.yaml" --out "$work/k" --jobs 2 $resume > /dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -KILL "$pid" 2> /dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2> /dev/null || true
  check_dir "$work/k"
  if ls "$work/k/runs" 2> /dev/null | grep -q '\.tmp\.'; then torn=$((torn + 1)); fi
  resume=--resume
done
"$cli" sweep "$work/sweep.yaml" --out "$work/k" --jobs 2 --resume > /dev/null 2>&1
check_dir "$work/k"
cmp "$work/ref/summary.csv" "$work/k/summary.csv" || fail "summary.csv differs from the uninterrupted sweep"
if ls "$work/k/runs" | grep -q '\.tmp\.'; then fail "temp dirs left: $(ls "$work/k/runs")"; fi
[ "$(ls "$work/k/runs" | wc -l)" = 12 ] || fail "expected 12 run dirs"
[ "$kills" -ge 2 ] || fail "only $kills kills landed before the sweep finished"
echo "crash_safety: ok ($kills kills of 4 landed, $torn mid-run; uninterrupted sweep ${ref_s} s)"
