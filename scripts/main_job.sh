#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reproduces the Barrett paper:
# the three paper configs and the stiffness sweep, force control of the contact run and
# its sweep over Ke, then the GraspIt! mug grasp and its sweep over offset and
# friction, then the planned mug grasps; CSV + PNG figures in one folder.
# Usage: bash scripts/main_job.sh [OUT_DIR]   (default: out/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target handsim_cli
cfg=experiments/configs
mkdir -p "$out"
for c in joint cartesian contact; do
  ./build/handsim run "$cfg/barrett_paper_$c.yaml" --out "$out/paper_$c"
done
./build/handsim sweep "$cfg/stiffness_sweep.yaml" --out "$out/stiffness_sweep"
py=/usr/bin/python3
$py plots/paper_figures.py --joint "$out/paper_joint" --cartesian "$out/paper_cartesian" \
    --contact "$out/paper_contact" --out "$out/figures"
$py plots/sweep_figures.py "$out/stiffness_sweep" --out "$out/figures"
# force control of the same finger and wall (5 N target), and force tracking over an unknown Ke
./build/handsim run "$cfg/barrett_paper_force.yaml" --out "$out/paper_force"
./build/handsim sweep "$cfg/force_stiffness_sweep.yaml" --out "$out/force_sweep"
$py plots/force_figures.py --position "$out/paper_contact" --force "$out/paper_force" \
    --sweep "$out/force_sweep" --out "$out/figures"
# kind grasp: the mug wrap grasp, and epsilon / force closure over offset x mu
./build/handsim run "$cfg/barrett_grasp_cylinder.yaml" --out "$out/mug_grasp" --plot
./build/handsim sweep "$cfg/grasp_sweep.yaml" --out "$out/grasp_sweep"
$py plots/sweep_figures.py "$out/grasp_sweep" --out "$out/figures"
# kind plan: grasps of the mug found by simulated annealing, the top 3 run in the dynamics
./build/handsim run "$cfg/barrett_plan_mug.yaml" --out "$out/mug_plan" --plot
cp "$out/mug_plan/plan_energy.png" "$out/mug_plan/plan_grasps.png" "$out/figures/"
# the GraspIt!+vision loop: see, estimate, plan, grasp with the Puma, servo, monitor
./build/handsim run "$cfg/vision_arm_mug.yaml" --out "$out/vision_arm_mug" --plot
for f in camera_view arm_camera_view servo_error; do cp "$out/vision_arm_mug/$f.png" "$out/figures/vision_$f.png"; done
echo "main job: CSV in $out/paper_*/, $out/stiffness_sweep/, $out/force_sweep/, $out/mug_grasp/, $out/grasp_sweep/, $out/mug_plan/, $out/vision_arm_mug/; figures in $out/figures/"
