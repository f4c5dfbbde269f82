#!/usr/bin/env bash
# The main job: the step upset of section 6.2 with the base-case controller and the thesis
# engine (explicit Euler, the listing's Newton, the QuickBASIC random stream, seed 747).
# Writes out/run.csv (every 0.2 s pass) and out/run.json (the summary) and prints the IAE.
set -euo pipefail
build_dir=${1:-build}
mkdir -p out
"$build_dir/app/pmbc" run --scenario step --engine thesis --seed 747 \
  --out out/run.csv --summary out/run.json
echo "wrote out/run.csv and out/run.json"
