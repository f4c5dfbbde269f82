#!/usr/bin/env bash
# The peak memory of long runs: `pmbc run --duration D --out FILE` for each D given (default
# 1e5 and 1e6 s), measured with GNU time's -v (maximum resident set size), with the wall time;
# then `pmbc replay IN --out FILE` of the inputs such a run records (`--record-inputs IN`, in an
# unmeasured run of its own). The run CSV is streamed to its file row by row, and replay reads
# its inputs row by row and streams its states, so neither peak grows with D.
#   scripts/peak-memory.sh [PMBC] [DURATION ...]     e.g. scripts/peak-memory.sh build/app/pmbc 1e5 1e6
# Extra flags for every run in $PMBC_RUN_FLAGS (e.g. PMBC_RUN_FLAGS="--engine exact": the thesis
# engine's default run fails numerically near t = 342,000 s, exit 1, writing the passes before it).
# Needs GNU time (/usr/bin/time; Debian package `time`). Writes into a temporary folder, removed
# at the end. Not a timed test: a 1e6 s run takes minutes.
set -euo pipefail
pmbc=${1:-build/app/pmbc}
shift || true
durations=("$@")
[ ${#durations[@]} -gt 0 ] || durations=(1e5 1e6)
[ -x /usr/bin/time ] || { echo "peak-memory.sh: needs GNU time: apt-get install time" >&2; exit 2; }
pmbc=$(realpath "$pmbc")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-7s %-10s %14s %10s %14s %14s %5s\n' command duration_s max_rss_kb wall in_bytes out_bytes exit
read -r -a extra <<< "${PMBC_RUN_FLAGS:-}"
# measure NAME D IN OUT ARGS...: runs "$pmbc ARGS" under GNU time and prints one row.
measure() {
  local name=$1 d=$2 in=$3 out=$4 code=0
  shift 4
  /usr/bin/time -v "$pmbc" "$@" >/dev/null 2>"$work/time.txt" || code=$?
  rss=$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$work/time.txt")
  wall=$(sed -n 's/^[[:space:]]*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time.txt")
  printf '%-7s %-10s %14s %10s %14s %14s %5s\n' "$name" "$d" "$rss" "$wall" \
    "$( [ -n "$in" ] && stat -c %s "$in" 2>/dev/null || echo -)" \
    "$(stat -c %s "$out" 2>/dev/null || echo -)" "$code"
}
for d in "${durations[@]}"; do
  measure run "$d" "" "$work/run.csv" run "${extra[@]}" --duration "$d" --out "$work/run.csv"
  rm -f "$work/run.csv"
  # The recording run (not measured) may fail numerically (exit 1) and still write its passes.
  "$pmbc" run "${extra[@]}" --duration "$d" --out /dev/null --record-inputs "$work/in.csv" \
    >/dev/null 2>&1 || true
  if [ -f "$work/in.csv" ]; then
    measure replay "$d" "$work/in.csv" "$work/states.csv" replay "$work/in.csv" --out "$work/states.csv"
  fi
  rm -f "$work/in.csv" "$work/states.csv"
done
