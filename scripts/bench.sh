#!/usr/bin/env bash
# make bench: builds the benchmark targets only, runs the work-precision study, the paired
# closed loops and the Google Benchmarks, then writes benchmarks/RESULTS.md and the PNG plots
# in benchmarks/img/ from their CSV and JSON output (scripts/bench_report.py).
#   bash scripts/bench.sh [BUILD_DIR] [JOBS]
# The raw output goes to benchmarks/results/ (committed with RESULTS.md). Every stage's wall
# time is recorded in benchmarks/results/stages.csv, which RESULTS.md reports.
set -euo pipefail

BUILD_DIR=${1:-build}
JOBS=${2:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$ROOT/benchmarks/results"
IMG="$ROOT/benchmarks/img"
# Debian's python3 has python3-matplotlib; another python3 may come first on PATH.
PYTHON=${PMBC_PYTHON:-/usr/bin/python3}

if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  echo "bench.sh: $BUILD_DIR is not a configured build directory (run: make build, or cmake -S . -B $BUILD_DIR)" >&2
  exit 2
fi
if ! "$PYTHON" -c 'import matplotlib' 2>/dev/null; then
  echo "bench.sh: $PYTHON cannot import matplotlib (Debian: apt-get install python3-matplotlib; scripts/install-deps.sh)" >&2
  exit 2
fi
mkdir -p "$OUT" "$IMG"

STAGES="$OUT/stages.csv.tmp"
echo "stage,wall_s" > "$STAGES"
stage() {  # stage NAME COMMAND...: runs the command, appends its wall time
  local name=$1
  shift
  echo "== $name" >&2
  local t0 t1
  t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N)
  awk -v n="$name" -v a="$t0" -v b="$t1" 'BEGIN { printf "%s,%.1f\n", n, b - a }' >> "$STAGES"
}

cat /proc/loadavg > "$OUT/loadavg_start.txt"
stage build cmake --build "$BUILD_DIR" -j"$JOBS" --target accuracy_work_precision \
  accuracy_paired_engines bm_equilibrium bm_estimator bm_closed_loop
stage work_precision "$BUILD_DIR/benchmarks/accuracy_work_precision" --out-dir "$OUT"
stage paired_engines "$BUILD_DIR/benchmarks/accuracy_paired_engines" --out-dir "$OUT" --seeds 50 --jobs "$JOBS"
BM_FLAGS=(--benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_out_format=json)
for bm in bm_equilibrium bm_estimator bm_closed_loop; do
  extra=()
  # The solves take 30 ns to 2 us: 0.1 s per repetition is ample, and keeps the 52 cases short.
  [[ $bm == bm_equilibrium ]] && extra=(--benchmark_min_time=0.1)
  stage "$bm" "$BUILD_DIR/benchmarks/$bm" "${BM_FLAGS[@]}" "${extra[@]}" --benchmark_out="$OUT/$bm.json"
done
cat /proc/loadavg > "$OUT/loadavg_end.txt"
mv "$STAGES" "$OUT/stages.csv"
"$PYTHON" "$ROOT/scripts/bench_report.py" --results "$OUT" --img "$IMG" \
  --build-dir "$BUILD_DIR" --out "$ROOT/benchmarks/RESULTS.md"
echo "bench.sh: wrote benchmarks/RESULTS.md and benchmarks/img/*.png" >&2
