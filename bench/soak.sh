#!/usr/bin/env bash
# Soak: 2000 short runs in one `handsim sweep --jobs 2`. Samples the process's
# resident memory (VmRSS) and open file descriptors once the first runs are done
# and again near the end (both should be flat: no leak per run), and the runs/s.
# Usage: bench/soak.sh [HANDSIM_CLI] [RUNS]    (default build/handsim, 2000)
# Prints one line per figure and writes bench/results/soak.txt (and every sample,
# "time_s runs_done rss_kB fds", to bench/results/soak_samples.txt).
# The peak memory against the sweep's size (500 to 100,000 of these runs): bench/sweep_memory.sh.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
. "$HERE/planar_sweep.sh"
CLI="${1:-$ROOT/build/handsim}"
RUNS="${2:-2000}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$HERE/results"

# a 20 ms planar-finger run, one per controller gain
planar_sweep_yaml "$ROOT" "$RUNS" 0.02 > "$TMP/soak.yaml"

finished() { ls -f "$TMP/out/runs" 2> /dev/null | grep -cv '^\.\|\.tmp\.' || true; }

start=$(date +%s.%N)
"$CLI" sweep "$TMP/soak.yaml" --out "$TMP/out" --jobs 2 > "$TMP/log" 2>&1 &
pid=$!
# every 0.2 s while it runs: time, finished runs, VmRSS (kB), open fds
while kill -0 "$pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2> /dev/null) || break
  fd=$(ls "/proc/$pid/fd" 2> /dev/null | wc -l) || break
  [ -n "$rss" ] && echo "$(date +%s.%N) $(finished) $rss $fd" >> "$TMP/samples"
  sleep 0.2
done
wait "$pid"
end=$(date +%s.%N)
[ "$(finished)" = "$RUNS" ] || { echo "soak: only $(finished) of $RUNS runs finished" >&2; exit 1; }
[ "$(grep -c ',ok,' "$TMP/out/summary.csv")" = "$RUNS" ] || { echo "soak: not every run ok" >&2; exit 1; }

# "start": the first sample with 5% of the runs done (caches and allocator warm); "end": the
# last one before 95% (after that the process reads every meta.json for summary.csv)
read -r t_first n_first rss0 fd0 < <(awk -v n="$RUNS" '$2 >= n / 20' "$TMP/samples" | head -1)
read -r t_last n_last rss1 fd1 < <(awk -v n="$RUNS" '$2 < n * 19 / 20' "$TMP/samples" | tail -1)
cp "$TMP/samples" "$HERE/results/soak_samples.txt"
{
  echo "soak: $RUNS runs, --jobs 2, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ), git $(git -C "$ROOT" rev-parse --short HEAD)"
  echo "wall: $(echo "$end - $start" | bc) s in all (validation of every run included)"
  echo "runs/s while running: $(echo "scale=1; ($n_last - $n_first) / ($t_last - $t_first)" | bc) ($n_first -> $n_last runs)"
  echo "RSS: $rss0 kB at run $n_first, $rss1 kB at run $n_last"
  echo "open fds: $fd0 at run $n_first, $fd1 at run $n_last"
} | tee "$HERE/results/soak.txt"
