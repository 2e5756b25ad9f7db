#!/usr/bin/env bash
# Soak: 2000 short runs in one `handsim sweep --jobs 2`. Samples the process's
# resident memory (VmRSS) and open file descriptors once the first runs are done
# and again near the end (both should be flat: no leak per run), and the runs/s.
# Usage: bench/soak.sh [HANDSIM_CLI] [RUNS]    (default build/handsim_cli, 2000)
# Prints one line per figure and writes bench/results/soak.txt.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
CLI="${1:-$ROOT/build/handsim_cli}"
RUNS="${2:-2000}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$HERE/results"

# a 20 ms planar-finger run, one per controller gain
cat > "$TMP/soak.yaml" <<YAML
hand:
  urdf: $ROOT/model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 45, j2: 60}
controller:
  kind: joint_ct
  omega_n_rad_per_s: 20
  time_constant_s: 0.02
  targets_deg: {j1: 15, j2: 30}
integrator: {name: rk-merson, accuracy: 1.0e-6}
duration_s: 0.02
sample_interval_s: 0.001
output: {plots: false}
sweep:
  parameters:
    - path: controller.omega_n_rad_per_s
      range: {from: 10, to: 60, num: $RUNS}
YAML

finished() { find "$TMP/out/runs" -mindepth 1 -maxdepth 1 -type d ! -name '*.tmp.*' 2> /dev/null | wc -l; }
rss_kB() { awk '/^VmRSS/ {print $2}' "/proc/$1/status"; }
fds() { ls "/proc/$1/fd" | wc -l; }

start=$(date +%s.%N)
"$CLI" sweep "$TMP/soak.yaml" --out "$TMP/out" --jobs 2 > "$TMP/log" 2>&1 &
pid=$!
# "start": 5% of the runs done (the model cache, thread pool and allocator warmed up)
while [ "$(finished)" -lt $((RUNS / 20)) ] && kill -0 "$pid" 2> /dev/null; do sleep 0.05; done
t_first=$(date +%s.%N)
n_first=$(finished)
rss0=$(rss_kB "$pid")
fd0=$(fds "$pid")
# "end": 95% of the runs done
while [ "$(finished)" -lt $((RUNS * 19 / 20)) ] && kill -0 "$pid" 2> /dev/null; do sleep 0.05; done
t_last=$(date +%s.%N)
n_last=$(finished)
rss1=$(rss_kB "$pid")
fd1=$(fds "$pid")
hwm=$(awk '/^VmHWM/ {print $2}' "/proc/$pid/status")
wait "$pid"
end=$(date +%s.%N)
[ "$(finished)" = "$RUNS" ] || { echo "soak: only $(finished) of $RUNS runs finished" >&2; exit 1; }
[ "$(grep -c ',ok,' "$TMP/out/summary.csv")" = "$RUNS" ] || { echo "soak: not every run ok" >&2; exit 1; }

{
  echo "soak: $RUNS runs, --jobs 2, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ), git $(git -C "$ROOT" rev-parse --short HEAD)"
  echo "wall: $(echo "$end - $start" | bc) s in all (validation of every run included)"
  echo "runs/s while running: $(echo "scale=1; ($n_last - $n_first) / ($t_last - $t_first)" | bc) ($n_first -> $n_last runs)"
  echo "RSS: $rss0 kB at run $n_first, $rss1 kB at run $n_last (peak $hwm kB)"
  echo "open fds: $fd0 at run $n_first, $fd1 at run $n_last"
} | tee "$HERE/results/soak.txt"
