#!/usr/bin/env bash
# make bench-throughput: runs per hour of the batch runners on the 2,000 thesis-engine closed
# loops of benchmarks/throughput.toml, and where a case's time goes.
#   bash scripts/bench-throughput.sh [BUILD_DIR] [MPI_BUILD_DIR] [REPEATS]
# Each run is repeated REPEATS times (default 2) and the fastest kept (the machine is shared):
#   batch-1, batch-2        pmbc batch --jobs 1 / 2, results db in a file (tmpfs when /dev/shm exists)
#   batch-1-memory          pmbc batch --jobs 1 without --db (the db's cost: batch-1 minus this)
#   mpi-1, mpi-2, mpi-3     mpirun -np 1/2/3 pmbc-mpi batch (--oversubscribe), db in a file
# Efficiency = runs per hour / (workers x runs per hour of batch-1); the workers are the threads,
# or the ranks running cases (rank 0 runs cases only alone: -np N has N - 1 workers for N > 1).
# Every run's results table must dump to the same bytes (checked here; exit 1 if not).
# Writes benchmarks/results/throughput.csv (one row per run, with the 1-minute load average
# before and after it) and benchmarks/results/bm_batch.json (build/benchmarks/bm_batch: one
# case's pieces), which scripts/bench_report.py reports in RESULTS.md. MPI_BUILD_DIR without
# pmbc-mpi (or no mpirun): the mpi rows are left out, with a note on standard error.
set -euo pipefail

BUILD_DIR=${1:-build}
MPI_BUILD_DIR=${2:-build-mpi}
REPEATS=${3:-2}
JOBS=2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$ROOT/benchmarks/results"
STUDY="$ROOT/benchmarks/throughput.toml"
PYTHON=${PMBC_PYTHON:-/usr/bin/python3}

if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  echo "bench-throughput.sh: $BUILD_DIR is not a configured build directory (make build)" >&2
  exit 2
fi
if ! [[ $REPEATS =~ ^[1-9][0-9]*$ ]]; then
  echo "bench-throughput.sh: REPEATS '$REPEATS' must be a whole number >= 1" >&2
  exit 2
fi
cmake --build "$BUILD_DIR" -j"$JOBS" --target pmbc bm_batch
PMBC="$BUILD_DIR/app/pmbc"
MPI_PMBC="$MPI_BUILD_DIR/app/pmbc-mpi"
have_mpi=1
if [[ ! -x $MPI_PMBC ]] || ! command -v mpirun > /dev/null; then
  echo "bench-throughput.sh: no $MPI_PMBC or no mpirun (make mpi): the mpi rows are left out" >&2
  have_mpi=0
else
  cmake --build "$MPI_BUILD_DIR" -j"$JOBS" --target pmbc-mpi
fi
MPIRUN=(mpirun --oversubscribe)
[[ $(id -u) -eq 0 ]] && MPIRUN+=(--allow-run-as-root)

TMP_PARENT=/tmp
[[ -d /dev/shm && -w /dev/shm ]] && TMP_PARENT=/dev/shm
WORK=$(mktemp -d "$TMP_PARENT/pmbc-throughput.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT"
cases=$("$PMBC" batch "$STUDY" --list | tail -n +2 | wc -l)

load1() { cut -d' ' -f1 /proc/loadavg; }
# dump DB: the ordered results table (every column), as the tests compare it.
dump() {
  "$PYTHON" - "$1" << 'EOF'
import hashlib, sqlite3, sys
rows = sqlite3.connect(sys.argv[1]).execute("SELECT * FROM results ORDER BY case_index").fetchall()
print(hashlib.sha256(repr(rows).encode()).hexdigest(), len(rows))
EOF
}

CSV="$OUT/throughput.csv.tmp"
echo "run,runner,workers,db,cases,wall_s,runs_per_hour,efficiency,load_1m_before,load_1m_after,repeats" > "$CSV"
reference=""
base_rph=""
# measure NAME RUNNER WORKERS DB COMMAND...: the fastest of REPEATS runs ("@DB" in COMMAND is
# replaced by a fresh db path; DB = memory: none).
measure() {
  local name=$1 runner=$2 workers=$3 db=$4
  shift 4
  local best="" best_l0="" best_l1=""
  for ((r = 1; r <= REPEATS; ++r)); do
    local path="$WORK/$name-$r.sqlite"
    local cmd=()
    for a in "$@"; do cmd+=("${a//@DB/$path}"); done
    echo "== $name ($r of $REPEATS): ${cmd[*]}" >&2
    local l0 t0 t1 l1
    l0=$(load1)
    t0=$(date +%s.%N)
    "${cmd[@]}" > "$WORK/$name.out"
    t1=$(date +%s.%N)
    l1=$(load1)
    local wall
    wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    echo "   $wall s (load $l0 -> $l1)" >&2
    if [[ $db == file ]]; then
      local d
      d=$(dump "$path")
      if [[ -z $reference ]]; then
        reference=$d
      elif [[ $d != "$reference" ]]; then
        echo "bench-throughput.sh: $name's results table differs from the first run's ($d, not $reference)" >&2
        exit 1
      fi
      rm -f "$path" "$path-wal" "$path-shm"
    fi
    if [[ -z $best ]] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then
      best=$wall best_l0=$l0 best_l1=$l1
    fi
  done
  local rph
  rph=$(awk -v n="$cases" -v w="$best" 'BEGIN { printf "%.0f", 3600 * n / w }')
  [[ -z $base_rph ]] && base_rph=$rph
  local eff
  eff=$(awk -v r="$rph" -v b="$base_rph" -v k="$workers" 'BEGIN { printf "%.3f", r / (k * b) }')
  echo "$name,$runner,$workers,$db,$cases,$best,$rph,$eff,$best_l0,$best_l1,$REPEATS" >> "$CSV"
}

measure batch-1 "pmbc batch --jobs 1" 1 file "$PMBC" batch "$STUDY" --jobs 1 --progress none --db @DB
measure batch-2 "pmbc batch --jobs 2" 2 file "$PMBC" batch "$STUDY" --jobs 2 --progress none --db @DB
measure batch-1-memory "pmbc batch --jobs 1 (no --db)" 1 memory "$PMBC" batch "$STUDY" --jobs 1 --progress none
if [[ $have_mpi -eq 1 ]]; then
  measure mpi-1 "mpirun -np 1 pmbc-mpi" 1 file "${MPIRUN[@]}" -np 1 "$MPI_PMBC" batch "$STUDY" --progress none --db @DB
  measure mpi-2 "mpirun -np 2 pmbc-mpi" 1 file "${MPIRUN[@]}" -np 2 "$MPI_PMBC" batch "$STUDY" --progress none --db @DB
  measure mpi-3 "mpirun -np 3 pmbc-mpi" 2 file "${MPIRUN[@]}" -np 3 "$MPI_PMBC" batch "$STUDY" --progress none --db @DB
fi
mv "$CSV" "$OUT/throughput.csv"

echo "== bm_batch (one case's pieces)" >&2
"$BUILD_DIR/benchmarks/bm_batch" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out_format=json --benchmark_out="$OUT/bm_batch.json" > /dev/null
column -s, -t < "$OUT/throughput.csv" >&2 || cat "$OUT/throughput.csv" >&2
echo "bench-throughput.sh: wrote benchmarks/results/throughput.csv and bm_batch.json (make bench writes RESULTS.md)" >&2
