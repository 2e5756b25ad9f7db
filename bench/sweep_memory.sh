#!/usr/bin/env bash
# A sweep's memory against its size: the soak's planar run (bench/soak.sh) swept over
# 500, 2,000, 6,000 and 100,000 controller gains, `handsim sweep --jobs 2 --yes`, each
# in a fresh output folder. Measures the process's maximum resident set size (GNU
# time's %M: validation, the runs, sweep.json and summary.csv included) and the wall
# time. The sweep keeps no per-run config, so the RSS should be flat in the run count
# (only sweep.json's and summary.csv's text grow, ~0.3 kB a run).
# Usage: bench/sweep_memory.sh [HANDSIM_CLI] [RUNS...]   (default build/handsim, 500 2000 6000 100000)
# Environment: DURATION_S (default 0.02, the soak's), LABEL (a column of the CSV, default "git <rev>").
# Appends one line per sweep to bench/results/sweep_memory.csv
# (label,runs,duration_s,jobs,max_rss_kB,wall_s,kB_per_run_above_first) and prints it.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
. "$HERE/planar_sweep.sh"
CLI="${1:-$ROOT/build/handsim}"
shift || true
COUNTS=("$@")
[ ${#COUNTS[@]} -gt 0 ] || COUNTS=(500 2000 6000 100000)
DURATION_S="${DURATION_S:-0.02}"
LABEL="${LABEL:-git $(git -C "$ROOT" rev-parse --short HEAD)}"
[ -x /usr/bin/time ] || { echo "sweep_memory: needs GNU time (/usr/bin/time)" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$HERE/results"
CSV="$HERE/results/sweep_memory.csv"
[ -s "$CSV" ] || echo "label,runs,duration_s,jobs,max_rss_kB,wall_s,kB_per_run_above_first" > "$CSV"

first_rss="" first_runs=""
for RUNS in "${COUNTS[@]}"; do
  # the soak's run (bench/soak.sh): a short planar-finger run, one per controller gain
  planar_sweep_yaml "$ROOT" "$RUNS" $DURATION_S > "$TMP/sweep.yaml"
  rm -rf "$TMP/out"
  /usr/bin/time -f "%M %e" -o "$TMP/time" "$CLI" sweep "$TMP/sweep.yaml" --out "$TMP/out" --jobs 2 --yes > "$TMP/log" 2>&1 ||
    { cat "$TMP/log" >&2; exit 1; }
  read -r rss wall < "$TMP/time"
  ok=$(grep -c ',ok,' "$TMP/out/summary.csv" || true)
  [ "$ok" = "$RUNS" ] || { echo "sweep_memory: $ok of $RUNS runs ok" >&2; exit 1; }
  per_run=""
  if [ -z "$first_rss" ]; then
    first_rss=$rss first_runs=$RUNS
  else
    per_run=$(echo "scale=3; ($rss - $first_rss) / ($RUNS - $first_runs)" | bc)
  fi
  line="$LABEL,$RUNS,$DURATION_S,2,$rss,$wall,$per_run"
  echo "$line" | tee -a "$CSV"
  rm -rf "$TMP/out"
done
