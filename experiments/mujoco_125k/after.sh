#!/bin/bash
# Issue 73: one env's 125K runs' figures and tables, from their folders: evaluations every 5K, the value bias the
# callback measured every 5K, rliable's statistics and the verdict rule's inputs with OMNet against the others (scored
# over the last quarter, 95K-125K). The value bias is read from 10K on (--bias-from 10000, the rule's text, settled in
# the README); with_5k/ holds the second reading with the measurement at 5K, before any gradient step. Runs that have
# not reached 125K are named in the summary's first line ("ended before"): their curves are partial, and no verdict is
# read before every run of a test is complete.
#   bash experiments/mujoco_125k/after.sh RUNS ENV [RUN...]   (default: every <algo>-s<seed> folder under RUNS/ENV)
# OUT overrides the folder written (default docs/results/mujoco_125k/<ENV>).
set -eu
RUNS=$1; ENV=$2; shift 2
OUT=${OUT:-docs/results/mujoco_125k/$ENV}
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then mapfile -t runs < <(ls "$RUNS/$ENV" | grep -E -- '-s[0-9]+$'); fi
folders=(); for run in "${runs[@]}"; do folders+=("$RUNS/$ENV/$run"); done
common=(--of omnet --last-steps 31250 -max 125000 --no-flops --verdicts --steps $(seq -s ' ' 5000 5000 125000))
sb3-omnet plot "${folders[@]}" -o "$OUT" "${common[@]}" --bias-from 10000
sb3-omnet plot "${folders[@]}" -o "$OUT/with_5k" "${common[@]}"
rm -f "$OUT"/*.pdf "$OUT"/with_5k/*.pdf  # the docs keep the PNGs
