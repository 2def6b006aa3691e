#!/bin/bash
# RESULTS section 6 (issue 27 part 1), after the runs: the value bias and the policy diagnostics from the checkpoints,
# then the figures and tables beside the earlier runs, whose folders are gone: OMNet, SAC-20 and REDQ (section 5f),
# Sin-SAC seeds 0-2 and Sin-DroQ seed 0, rebuilt by sb3-omnet plot from earlier_runs.md (their diagnostics stay in
# diagnostics.json).
#   bash experiments/hopper_single_critic/after.sh RUNS sindroq-s1 sindroq-s2
# RUNS: the folder holding the new run folders (sb3-omnet train --run-folder RUNS/<algo>-s<seed>); run from the repository
set -eu
RUNS=$1; shift
OUT=docs/results/hopper_single_critic
STEPS="10000 15000 20000 25000 30000"
for run in "$@"; do
  [ -f "$RUNS/$run/value_bias.npz" ] || sb3-omnet value-bias "$RUNS/$run" --algo "${run%-s*}" --steps $STEPS -o "$RUNS/vb_$run"
done
folders=(); algos=()
for run in "$@"; do folders+=("$RUNS/$run"); algos+=("${run%-s*}"); done
sb3-omnet diagnose "${folders[@]}" --algo "${algos[@]}" --labels "$@" --steps 10000 20000 30000 -o $OUT --append
sb3-omnet plot $OUT/earlier_runs.md "${folders[@]}" -o $OUT --last-steps 10000 -max 30000
rm -f $OUT/*.pdf  # the docs keep the PNGs
