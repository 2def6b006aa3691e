#!/bin/bash
# RESULTS section 6 (issue 27 part 1), after the runs: the value bias and the policy diagnostics from the checkpoints,
# then the figures and tables beside OMNet, SAC-20 and REDQ (rebuilt from section 5f's committed tables).
#   bash docs/results/hopper_single_critic/after.sh RUNS sinsac-s0 sinsac-s1 sindroq-s0
# RUNS: the folder holding the run folders (sb3-omnet train --run-folder RUNS/<algo>-s<seed>); run from the repository
set -eu
RUNS=$1; shift
OUT=docs/results/hopper_single_critic
STEPS="10000 15000 20000 25000 30000"
for run in "$@"; do
  [ -f "$RUNS/$run/value_bias.npz" ] || sb3-omnet value-bias "$RUNS/$run" --algo "${run%-s*}" --steps $STEPS -o "$RUNS/vb_$run"
done
folders=(); algos=()
for run in "$@"; do folders+=("$RUNS/$run"); algos+=("${run%-s*}"); done
sb3-omnet diagnose "${folders[@]}" --algo "${algos[@]}" --labels "$@" --steps 10000 20000 30000 -o $OUT
PLOT="$(dirname "$RUNS")/p27_plot"
rm -rf "$PLOT"
python $OUT/rebuild_runs.py docs/results/hopper_decisive_30k/summary.md "$PLOT" > /dev/null
bash docs/results/zoo_layout.sh "$PLOT" Hopper-v4 "$RUNS" "$@"
sb3-omnet plot "$PLOT" -o $OUT --last-steps 10000 -max 30000
# rliable needs two runs or more per label: the statistics again without the labels that have fewer
sb3-omnet plot "$PLOT" -o $OUT/stats --last-steps 10000 -max 30000 --no-flops --labels omnet sac20 redq sinsac
rm -f $OUT/stats/*.pdf
rm -f $OUT/*.pdf  # the docs keep the PNGs
