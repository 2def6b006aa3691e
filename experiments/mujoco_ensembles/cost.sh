#!/bin/bash
# RESULTS section 10 (issue 39): ALGO's cost per 1000 env steps on each ENV before its 30K runs are planned: short runs
# with section 8's flags (experiments/mujoco_tasks/run.sh), N env steps (default 7500: 2.5K of training after the 5K
# warm-up), no evaluations and no checkpoints, every ENV at once (one torch thread each: give two for 2 cores).
#   bash experiments/mujoco_ensembles/cost.sh RUNS ALGO ENV...   -> docs/results/mujoco_ensembles/cost_<ALGO>.md
set -eu
RUNS=$1; ALGO=$2; shift 2
here=$(dirname "$0")
folders=()
for env in "$@"; do
  mkdir -p "$RUNS/$env"
  LABEL="cost_$ALGO" N=${N:-7500} EVAL_FREQ=-1 SAVE_FREQ=-1 bash "$here/../mujoco_tasks/run.sh" "$RUNS" "$ALGO" "$env" 0 \
    > "$RUNS/$env/cost_$ALGO-s0.log" 2>&1 &
  folders+=("$RUNS/$env/cost_$ALGO-s0")
done
wait
mkdir -p docs/results/mujoco_ensembles
sb3-omnet run-cost "${folders[@]}" > "docs/results/mujoco_ensembles/cost_$ALGO.md"
cat "docs/results/mujoco_ensembles/cost_$ALGO.md"
