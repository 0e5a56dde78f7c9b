#!/usr/bin/env bash
# Record what the product computes, as JSON, into DIR: the assessment with the in-process
# seal and with the FMUs (no map, no Monte Carlo) and 12 `sealdrag solve` points (both signs
# of the velocity, 0..10 MPa, -20..120 degC; the steady limit marched from rest, and
# `--direct`, one of them through the continuation). Two runs of it before and after a change that must not alter the results are
# compared with `diff -r`.
#
#   cargo build --release && scripts/behaviour_snapshot.sh out/before
set -euo pipefail
dir=${1:?usage: scripts/behaviour_snapshot.sh DIR}
bin=${SEALDRAG_BIN:-target/release/sealdrag}
mkdir -p "$dir"
"$bin" assess --no-map --samples 0 --backend in-process --json > "$dir/assess_in_process.json"
"$bin" assess --no-map --samples 0 --backend fmu --json > "$dir/assess_fmu.json"
# velocity [m/s]  pressure [Pa]  temperature [degC]  mode (march | direct)  [--set NAME=VALUE]
# (the last point is the fold of tests/seal_history.rs: the direct solve needs continuation)
points=(
  "0 0 23 march"
  "1e-3 0 23 march"
  "-1e-3 1e6 23 march"
  "1e-2 2e6 60 march"
  "-1e-2 2e6 60 march"
  "5e-3 5e6 -20 march"
  "-2e-3 10e6 120 march"
  "0 10e6 80 march"
  "1e-3 5e6 23 direct"
  "-1e-3 3e6 40 direct"
  "1e-2 0 100 direct"
  "-9e-4 2664000 40 direct seal_squeeze=0.04"
)
i=0
for pt in "${points[@]}"; do
  read -r v p t mode set <<< "$pt"
  extra=()
  [ "$mode" = direct ] && extra+=(--direct)
  [ -n "${set:-}" ] && extra+=(--set "$set")
  i=$((i + 1))
  "$bin" solve --velocity="$v" --pressure="$p" --temperature="$t" --json "${extra[@]}" \
    > "$dir/solve_$(printf %02d $i)_${mode}.json"
done
