#!/usr/bin/env bash
# Real assets (bench/run.sh calls it; ~15 min on 2 cores): the LEAP hand closing on the
# 30-part convex-decomposed mug (experiments/configs/leap_grasp_mug.yaml), brute force
# (contact_model.broad_phase: false) against the broad phase, the same files byte for byte;
# the scaling in the object's part count (1, 8, 30, 102 parts) and the sphere spacing
# (12, 6, 3 mm) over the first 0.3 s; the MuJoCo 2.2.2 twin with the same spheres
# (bench/mujoco_grasp_peer.cpp); the planner on the same hand and mug (leap_plan_mug.yaml
# without executions: process wall time, steps/s with the closings). Writes
# bench/results/real_assets.csv and real_assets.md.
# Usage: bench/real_assets.sh [BUILD_DIR]
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
BUILD="${1:-$ROOT/build}"
OUT="$HERE/results"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
PY=/usr/bin/python3
CFG="$ROOT/experiments/configs/leap_grasp_mug.yaml"

# a copy of the LEAP config with absolute paths: VARIANT SPACING_MM DURATION_S BROAD_PHASE MESH
variant() {
  sed -e "s|\.\./\.\./model/|$ROOT/model/|" -e "s|mesh_file: .*|mesh_file: $5|" \
      -e "s|^  spacing_mm: .*|  spacing_mm: $2|" -e "s|^duration_s: .*|duration_s: $3|" "$CFG" > "$TMP/$1.yaml"
  # the shipped config's contact_model section: broad_phase in, hand-hand contact out (the
  # brute force of its 116,580 sphere-link pairs would take hours; full_hand_hand has it)
  sed -i -e "s|^contact_model:.*|contact_model:\n  broad_phase: $4|" -e '/^  hand_hand:/,+1d' "$TMP/$1.yaml"
  grep -q "^  broad_phase: $4" "$TMP/$1.yaml" || printf 'contact_model:\n  broad_phase: %s\n' "$4" >> "$TMP/$1.yaml"
}
# one run: NAME -> a CSV row (wall s, CVODE work, contacts, epsilon)
run() {
  "$BUILD/handsim" run "$TMP/$1.yaml" --out "$TMP/out_$1" > /dev/null
  $PY - "$TMP/out_$1/meta.json" "$1" <<'PYEOF'
import json, sys
m = json.load(open(sys.argv[1])); i = m["integrator"]; k = m["metrics"]
print(",".join(str(x) for x in [sys.argv[2], round(m["wall_time_s"], 3), i["steps"], i["rhs_evaluations"],
                                i["jacobian_evaluations"], k.get("num_contacts"), k.get("epsilon")]))
PYEOF
}

# the object at other part counts: the first N groups of the shipped file, or a finer ring
MUG="$ROOT/experiments/data/mug_decomposed.obj"
for n in 1 8; do
  awk -v n="$n" '/^o /{k++} k<=n' "$MUG" > "$TMP/mug$n.obj"
done
"$PY" "$ROOT/scripts/make_decomposed_mug.py" --wall 92 --out "$TMP/mug102.obj" > /dev/null

echo "name,wall_s,steps,rhs,jacobians,contacts,epsilon" > "$OUT/real_assets.csv"
echo "== LEAP + mug, 1 s, brute force and broad phase"
variant full_brute 6 1.0 false "$MUG"; run full_brute >> "$OUT/real_assets.csv"
variant full_fast 6 1.0 true "$MUG"; run full_fast >> "$OUT/real_assets.csv"
sed -e "s|\.\./\.\./model/|$ROOT/model/|" -e "s|\.\./data/|$ROOT/experiments/data/|" "$CFG" > "$TMP/full_hand_hand.yaml"
run full_hand_hand >> "$OUT/real_assets.csv"   # as shipped: broad phase and hand-hand contact
for f in trajectory.csv grasp.csv contacts.csv quality.json; do
  cmp -s "$TMP/out_full_brute/$f" "$TMP/out_full_fast/$f" && echo "identical: $f" || echo "DIFFERENT: $f"
done | tee "$TMP/identical.txt"
echo "== scaling (first 0.3 s)"
for parts in 1 8 30 102; do
  mesh="$TMP/mug$parts.obj"; [ "$parts" = 30 ] && mesh="$MUG"
  for bp in false true; do variant "parts${parts}_$bp" 6 0.3 "$bp" "$mesh"; run "parts${parts}_$bp" >> "$OUT/real_assets.csv"; done
done
for sp in 12 3; do
  for bp in false true; do variant "spacing${sp}_$bp" "$sp" 0.3 "$bp" "$MUG"; run "spacing${sp}_$bp" >> "$OUT/real_assets.csv"; done
done
echo "== planner: LEAP + mug, 4 restarts x 5000 steps and the 20 closings, no executions"
sed -e "s|\.\./\.\./model/|$ROOT/model/|" -e "s|\.\./data/|$ROOT/experiments/data/|" \
    -e "s|^    grasps: .*|    grasps: 0|" -e "s|^    config: |    config: $ROOT/experiments/configs/|" \
    "$ROOT/experiments/configs/leap_plan_mug.yaml" > "$TMP/plan.yaml"
t0=$(date +%s.%N)
"$BUILD/handsim" run "$TMP/plan.yaml" --out "$TMP/out_plan" > /dev/null
t1=$(date +%s.%N)
$PY -c "import sys; w=float(sys.argv[2])-float(sys.argv[1]); print('plan_leap_4x5000,%.3f,20000 steps,%.0f steps/s (with closings),,' % (w, 20000 / w))" "$t0" "$t1" >> "$OUT/real_assets.csv"
if [ -x "$BUILD/bench/handsim_mujoco_grasp_peer" ]; then
  echo "== MuJoCo twin (the same 8530 spheres, mesh geoms for the 30 parts)"
  variant mj_short 6 0.05 true "$MUG"
  "$BUILD/bench/handsim_mujoco_grasp_peer" "$TMP/mj_short.yaml" --reps 1 --dt 1e-4 --handsim --handsim-reps 1 \
    --csv "$OUT/real_assets_mujoco_dt1e-4.csv" 2>/dev/null | tail -4 > "$TMP/mujoco.txt" || true
  "$BUILD/bench/handsim_mujoco_grasp_peer" "$CFG" --reps 1 --csv "$OUT/real_assets_mujoco_dt1e-3.csv" >/dev/null 2>&1 || true
  cat "$TMP/mujoco.txt"
fi
{
  echo "# Real assets: LEAP + 30-part mug ($(date -u +%Y-%m-%d), $(nproc) cores, git $(git -C "$ROOT" rev-parse --short HEAD))"
  echo
  echo '```'
  cat "$OUT/real_assets.csv"
  echo '```'
  echo
  cat "$TMP/identical.txt"
  [ -f "$TMP/mujoco.txt" ] && { echo; echo '```'; cat "$TMP/mujoco.txt"; echo '```'; }
} > "$OUT/real_assets.md"
cat "$OUT/real_assets.md"
