#!/usr/bin/env bash
# The benchmark suite, in one run (~25 min on 2 cores):
#   micro (Google Benchmark), macro (paper configs, real-time factor),
#   work-precision (handsim integrators) + MuJoCo peer, sweeps (throughput,
#   time outside integration via callgrind), grasp planning (plan_bench.sh),
#   real assets (real_assets.sh: LEAP + decomposed mug), then the plots and the table.
# Usage: bench/run.sh [BUILD_DIR] [--quick]
# Writes bench/results/*.csv, *.png, table.md, machine.txt.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
BUILD="${1:-$ROOT/build}"
QUICK="${2:-}"
OUT="$HERE/results"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
PY=/usr/bin/python3

cmake --build "$BUILD" -j2 --target handsim_cli handsim_work_precision micro_bench computed_torque_bench grasp_bench \
  $(grep -q 'HANDSIM_BENCH_MUJOCO:BOOL=ON' "$BUILD/CMakeCache.txt" && echo handsim_mujoco_peer handsim_mujoco_grasp_peer) >/dev/null

{
  echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "cores: $(nproc)"
  echo "kernel: $(uname -r)"
  echo "simbody: $(dpkg-query -W -f='${Version}' libsimbody-dev 2>/dev/null || echo ?)"
  echo "mujoco: $(dpkg-query -W -f='${Version}' libmujoco-dev 2>/dev/null || echo not installed)"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$OUT/machine.txt"

echo "== micro"
for b in computed_torque_bench micro_bench grasp_bench; do
  "$BUILD/bench/$b" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_min_time=0.2 --benchmark_out="$TMP/$b.json" --benchmark_out_format=json >/dev/null
done
$PY "$HERE/plot_results.py" micro "$TMP"/*_bench.json > "$OUT/micro.csv"

echo "== macro (paper configs)"
echo "config,repeat,status,duration_s,wall_s,real_time_factor,integrator,accuracy,steps,rhs_evaluations,jacobian_evaluations,error_test_failures,root_events,samples,peak_fn_N" > "$OUT/macro.csv"
# the paper contact config again at 1 ms samples (the peak is located between samples),
# and the mug grasp (hand scale)
sed -e 's/^sample_interval_s: .*/sample_interval_s: 1.0e-3/' -e "s|\.\./\.\./model|$ROOT/model|" \
  "$ROOT/experiments/configs/barrett_paper_contact.yaml" > "$TMP/barrett_paper_contact_1ms.yaml"
for cfg in "$ROOT"/experiments/configs/barrett_paper_*.yaml "$TMP/barrett_paper_contact_1ms.yaml" \
           "$ROOT/experiments/configs/barrett_grasp_cylinder.yaml"; do
  name=$(basename "$cfg" .yaml)
  for rep in 1 2 3; do
    "$BUILD/handsim" run "$cfg" --out "$TMP/macro_$name" >/dev/null
    $PY "$HERE/plot_results.py" meta "$TMP/macro_$name/meta.json" "$name" "$rep" >> "$OUT/macro.csv"
  done
done

echo "== work-precision (handsim)"
"$BUILD/bench/handsim_work_precision" "$OUT" $QUICK
if [ -x "$BUILD/bench/handsim_mujoco_peer" ]; then
  echo "== MuJoCo peer"
  "$BUILD/bench/handsim_mujoco_peer" "$OUT/reference.csv" "$OUT/mujoco.csv" $QUICK
  rm -f "$OUT/mujoco.csv.mjcf.xml"
  echo "== MuJoCo peer of the mug grasp (side by side with handsim's simulate)"
  "$BUILD/bench/handsim_mujoco_grasp_peer" "$ROOT/experiments/configs/barrett_grasp_cylinder.yaml" --handsim \
    --csv "$OUT/mujoco_grasp.csv" >/dev/null
  "$BUILD/bench/handsim_mujoco_grasp_peer" "$ROOT/experiments/configs/barrett_grasp_cylinder.yaml" --dt 1e-4 \
    --csv "$OUT/mujoco_grasp_dt1e-4.csv" >/dev/null
fi

echo "== sweeps"
SWEEP="$ROOT/experiments/configs/stiffness_sweep.yaml"
echo "jobs,runs,wall_s,runs_per_s,load_before" > "$OUT/sweep.csv"
for jobs in 1 2; do
  load=$(cut -d' ' -f1 /proc/loadavg)
  t0=$(date +%s.%N)
  "$BUILD/handsim" sweep "$SWEEP" --jobs $jobs --out "$TMP/sweep_j$jobs" >/dev/null
  t1=$(date +%s.%N)
  runs=$(ls -d "$TMP/sweep_j$jobs"/runs/*/ | wc -l)
  $PY -c "w=$t1-$t0; print(f'$jobs,$runs,{w:.3f},{$runs/w:.3f},$load')" >> "$OUT/sweep.csv"
done
# where a sweep run spends its time: callgrind (instructions) on one run of the sweep
if command -v valgrind >/dev/null; then
  valgrind --tool=callgrind --callgrind-out-file="$TMP/cg.out" \
    "$BUILD/handsim" sweep "$SWEEP" --shard 7/15 --jobs 1 --out "$TMP/sweep_cg" >/dev/null 2>&1
  callgrind_annotate --inclusive=yes --threshold=100 "$TMP/cg.out" 2>/dev/null > "$TMP/cg.txt"
  $PY "$HERE/plot_results.py" callgrind "$TMP/cg.txt" > "$OUT/sweep_profile.csv"
fi

echo "== grasp planning (kind plan)"
bash "$HERE/plan_bench.sh" "$BUILD" "$OUT/plan.csv" >/dev/null

echo "== real assets (LEAP + decomposed mug: bench/real_assets.sh)"
bash "$HERE/real_assets.sh" "$BUILD" >/dev/null

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
echo "== plots and table"
$PY "$HERE/plot_results.py" report "$OUT"
echo "results in $OUT"
