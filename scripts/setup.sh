#!/usr/bin/env bash
# Installs the Debian 12 packages handsim needs (idempotent: only what is missing),
# plus any packages given as arguments (e.g. the fuzzing toolchain). libjs-three,
# chromium, ffmpeg: `handsim view` (three.js inlined into view.html; PNGs and the browser
# test; --mp4). pybind11-dev, python3-pybind11, python3-pytest: the Python module and its tests.
set -euo pipefail
pkgs=(cmake g++ make libsimbody-dev libeigen3-dev libsundials-dev liburdfdom-dev
      libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libqhull-dev libbenchmark-dev
      python3-matplotlib bc libjs-three chromium ffmpeg
      pybind11-dev python3-pybind11 python3-pytest "$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
