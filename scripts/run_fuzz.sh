#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, build-fuzz/) and fuzzes each loader for
# SECONDS (default 60) from the seed corpus in tests/fuzz/corpus/ (new inputs go
# to build-fuzz/corpus-*, the repo corpus stays small). A crash leaves
# build-fuzz/crash-*: turn it into a regression test, then fix the loader.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
bash scripts/setup.sh clang-14 libclang-rt-14-dev   # libFuzzer's runtime is in libclang-rt
start=$(date +%s)
cmake -S . -B build-fuzz -DHANDSIM_FUZZ=ON -DHANDSIM_BUILD_TESTS=OFF -DHANDSIM_BUILD_BENCH=OFF \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" > /dev/null
cmake --build build-fuzz --target fuzz_urdf fuzz_config -j"$(nproc)"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$(pwd)/scripts/sanitizer/lsan.supp:print_suppressions=0
for t in urdf config; do
  mkdir -p build-fuzz/corpus-$t
  (cd build-fuzz && tests/fuzz/fuzz_$t -max_total_time="$secs" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
     -print_final_stats=1 corpus-$t ../tests/fuzz/corpus/$t)
done
echo "run_fuzz: $(( $(date +%s) - start )) s (build and ${secs} s per target)"
