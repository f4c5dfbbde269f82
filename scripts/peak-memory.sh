#!/usr/bin/env bash
# The peak memory of long runs: `pmbc run --duration D --out FILE` for each D given (default
# 1e5 and 1e6 s), measured with GNU time's -v (maximum resident set size), with the wall time.
# The run CSV is streamed to its file row by row, so the peak does not grow with D.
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
printf '%-10s %14s %10s %14s %5s\n' duration_s max_rss_kb wall csv_bytes exit
read -r -a extra <<< "${PMBC_RUN_FLAGS:-}"
for d in "${durations[@]}"; do
  code=0
  /usr/bin/time -v "$pmbc" run "${extra[@]}" --duration "$d" --out "$work/run.csv" >/dev/null \
    2>"$work/time.txt" || code=$?
  rss=$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$work/time.txt")
  wall=$(sed -n 's/^[[:space:]]*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time.txt")
  printf '%-10s %14s %10s %14s %5s\n' "$d" "$rss" "$wall" "$(stat -c %s "$work/run.csv" 2>/dev/null || echo -)" "$code"
  rm -f "$work/run.csv"
done
