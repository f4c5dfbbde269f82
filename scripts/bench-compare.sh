#!/usr/bin/env bash
# make bench-compare A=<rev> B=<rev>: the Google Benchmarks of two commits, compared by Debian's
# libbenchmark-tools (/usr/share/benchmark/compare.py, run with /usr/bin/python3 + python3-scipy).
#   bash scripts/bench-compare.sh A B [BENCHMARKS] [REPETITIONS]
# Each revision is checked out in a temporary git worktree and built there (Release, benchmarks
# only: the targets named, default bm_closed_loop bm_equilibrium bm_estimator bm_batch; a target
# a revision does not have is skipped), each benchmark run with --benchmark_repetitions (default
# 5) into JSON, and compare.py prints, per benchmark, the relative change from A to B (negative:
# B faster) and, with repetitions, the Mann-Whitney U test's p-value. The JSON stays in
# build-compare/<rev>/ (the worktrees are removed); nothing in the working tree changes.
set -euo pipefail

if [[ $# -lt 2 || -z $1 || -z $2 ]]; then
  echo "bench-compare.sh: usage: bench-compare.sh A B [BENCHMARKS] [REPETITIONS] (make bench-compare A=<rev> B=<rev>)" >&2
  exit 2
fi
A=$1
B=$2
BENCHMARKS=${3:-bm_closed_loop bm_equilibrium bm_estimator bm_batch}
REPS=${4:-5}
JOBS=${JOBS:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PYTHON=${PMBC_PYTHON:-/usr/bin/python3}
COMPARE=${PMBC_COMPARE_PY:-/usr/share/benchmark/compare.py}
OUT="$ROOT/build-compare"

if [[ ! -f $COMPARE ]]; then
  echo "bench-compare.sh: no $COMPARE (Debian: apt-get install libbenchmark-tools; bash scripts/install-deps.sh bench)" >&2
  exit 2
fi
if ! "$PYTHON" -c 'import scipy' 2> /dev/null; then
  echo "bench-compare.sh: $PYTHON cannot import scipy, which compare.py needs (apt-get install python3-scipy)" >&2
  exit 2
fi
if ! [[ $REPS =~ ^[1-9][0-9]*$ ]]; then
  echo "bench-compare.sh: REPETITIONS '$REPS' must be a whole number >= 1" >&2
  exit 2
fi
declare -A SHA
for rev in "$A" "$B"; do
  if ! SHA[$rev]=$(git -C "$ROOT" rev-parse --verify --quiet "$rev^{commit}"); then
    echo "bench-compare.sh: '$rev' is not a commit of $ROOT (A=/B= take a branch, tag or hash)" >&2
    exit 2
  fi
done
if [[ ${SHA[$A]} == "${SHA[$B]}" ]]; then
  echo "bench-compare.sh: A ($A) and B ($B) are the same commit ${SHA[$A]:0:7}: nothing to compare" >&2
  exit 2
fi

WT_PARENT=$(mktemp -d /tmp/pmbc-bench-compare.XXXXXX)
cleanup() {
  for d in "$WT_PARENT"/*; do
    [[ -d $d ]] && git -C "$ROOT" worktree remove --force "$d" > /dev/null 2>&1
  done
  rm -rf "$WT_PARENT"
}
trap cleanup EXIT

# build_and_run REV: builds REV's benchmarks and writes build-compare/<sha>/<bm>.json.
build_and_run() {
  local rev=$1 sha=${SHA[$1]}
  local wt="$WT_PARENT/${sha:0:12}" dest="$OUT/${sha:0:12}"
  echo "== $rev ($sha): worktree $wt" >&2
  git -C "$ROOT" worktree add --detach --quiet "$wt" "$sha"
  # The build folder is kept across calls (build-compare/<sha>/build), so a rerun rebuilds nothing.
  mkdir -p "$dest"
  local launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$wt" -B "$dest/build" -DCMAKE_BUILD_TYPE=Release -DPMBC_BUILD_TESTS=OFF \
    -DPMBC_BUILD_BENCHMARKS=ON "${launcher[@]}" > "$dest/configure.log"
  local targets=()
  for bm in $BENCHMARKS; do
    if [[ -f $wt/benchmarks/$bm.cpp ]]; then
      targets+=("$bm")
    else
      echo "   $rev has no benchmarks/$bm.cpp: skipped" >&2
    fi
  done
  [[ ${#targets[@]} -gt 0 ]] && cmake --build "$dest/build" -j"$JOBS" --target "${targets[@]}" > "$dest/build.log"
  for bm in "${targets[@]}"; do
    echo "   running $bm ($REPS repetitions)" >&2
    "$dest/build/benchmarks/$bm" --benchmark_repetitions="$REPS" --benchmark_out_format=json \
      --benchmark_out="$dest/$bm.json" > /dev/null
  done
}

build_and_run "$A"
build_and_run "$B"
status=0
for bm in $BENCHMARKS; do
  a="$OUT/${SHA[$A]:0:12}/$bm.json"
  b="$OUT/${SHA[$B]:0:12}/$bm.json"
  if [[ ! -f $a || ! -f $b ]]; then
    echo "== $bm: not in both revisions, not compared" >&2
    continue
  fi
  echo "== $bm: $A (${SHA[$A]:0:12}) -> $B (${SHA[$B]:0:12})"
  "$PYTHON" "$COMPARE" benchmarks "$a" "$b" || status=1
done
exit $status
