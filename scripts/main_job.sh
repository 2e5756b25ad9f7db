#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the Barrett paper
# reproduction. Output folder: $1 (default: out/).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target handsim_cli
mkdir -p "$out"
./build/handsim model model/hands/barrett_bh8.urdf | tee "$out/barrett_bh8_model.json"
echo "main job: outputs in $out/"
