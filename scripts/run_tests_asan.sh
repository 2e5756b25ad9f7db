#!/usr/bin/env bash
# Builds the `asan` preset (ASan + UBSan, RelWithDebInfo, build-asan/) and runs the
# whole test suite under it. Any sanitizer finding fails the test that hit it
# (UBSan: -fno-sanitize-recover, halt_on_error). Suppressions: only third-party
# code, listed with the reason in scripts/sanitizer/*.supp.
# -O1 -g1 (preset): ASan's recommended level and line tables for its stack traces; about
# half the compile time of RelWithDebInfo's -O2 -g (the CI's 30-minute budget).
# -Wno-maybe-uninitialized (preset): GCC 12 false positives inside libstdc++'s
# <regex> under -fsanitize (std::function in _NFA::_M_insert_repeat).
# -Wno-array-bounds (preset): GCC 12 false positives inside Simbody's Vec.h/Row.h
# (strided diagonal/row views of a Mat33) under -fsanitize at -O2.
# Excluded: `plots` (Python/matplotlib only, no handsim code runs under the
# sanitizers there; the Release run covers it); the Python module (preset:
# HANDSIM_BUILD_PYTHON OFF: an instrumented extension cannot load into Debian's
# uninstrumented python3; the Release run tests it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
supp=$(pwd)/scripts/sanitizer
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0:suppressions=$supp/asan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
start=$(date +%s)
cmake --preset asan
cmake --build --preset asan -j"$(nproc)"
cd build-asan && ctest --output-on-failure -j"$(nproc)" -E '^plots$'
echo "run_tests_asan: $(( $(date +%s) - start )) s"
