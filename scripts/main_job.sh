#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reproduces the Barrett paper:
# the three paper configs and the stiffness sweep, CSV + PNG figures in one folder.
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
echo "main job: CSV in $out/paper_*/ and $out/stiffness_sweep/, figures in $out/figures/"
