#!/usr/bin/env bash
# Grasp planning throughput (kind plan): annealing steps per second (energy
# evaluations / wall time) and distinct force-closure grasps per 1e4 steps,
# on the shipped mug (BarrettHand) and handset (parallel-jaw) plans, three
# seeds each, 10000 steps per restart x 2 restarts, no dynamic execution.
# GraspIt!'s default budget is 70000 steps per plan ([GraspIt]).
# Usage: bench/plan_bench.sh [BUILD_DIR] [OUT_CSV]   (~2 min on 2 cores)
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
BUILD="${1:-$ROOT/build}"
OUT="${2:-$HERE/results/plan.csv}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
STEPS=10000
RESTARTS=2
echo "config,seed,steps,restarts,wall_s,energy_evaluations,steps_per_s,illegal_fraction,grasps,force_closure_grasps,fc_grasps_per_1e4_steps,best_epsilon" > "$OUT"
for name in barrett_plan_mug gripper_plan_phone; do
  for seed in 1 2 3; do
    cfg="$TMP/${name}_$seed.yaml"
    # the shipped config with this seed and budget, paths made absolute, no execution
    sed -e "s|\.\./\.\./model|$ROOT/model|" -e "s|^  seed: .*|  seed: $seed|" -e "s|^  steps: .*|  steps: $STEPS|" \
        -e "s|^  restarts: .*|  restarts: $RESTARTS|" -e "s|^    grasps: .*|    grasps: 0|" \
        -e "s|^    config: \(.*\.yaml\)|    config: $ROOT/experiments/configs/\1|" \
        "$ROOT/experiments/configs/$name.yaml" > "$cfg"
    "$BUILD/handsim" run "$cfg" --out "$TMP/${name}_$seed" >/dev/null
    /usr/bin/python3 - "$TMP/${name}_$seed/meta.json" "$name" "$seed" "$STEPS" "$RESTARTS" >> "$OUT" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
name, seed, steps, restarts = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
ev, wall, mt = m["energy_evaluations"], m["wall_time_s"], m["metrics"]
total = steps * restarts
print(f"{name},{seed},{steps},{restarts},{wall:.3f},{ev},{ev / wall:.0f},{m['illegal_states'] / ev:.3f},"
      f"{mt['grasps']},{mt['force_closure_grasps']},{mt['force_closure_grasps'] * 1e4 / total:.2f},{mt['best_epsilon']:.4g}")
PY
  done
done
cat "$OUT"
