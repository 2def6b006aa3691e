#!/bin/bash
# RESULTS section 8 (issue 30): one run of ALGO on ENV with SEED, 30K env steps, the flags of the Hopper part-4 runs
# (evaluations of 10 deterministic episodes every 2.5K, checkpoints every 5K, one torch thread); a folder that holds a
# checkpoint is resumed from its newest one. N, EVAL_FREQ and SAVE_FREQ override the budget and the frequencies,
# THREADS the torch threads (2 for a REDQ run alone on the machine: not bit-identical to a one-thread run); LABEL names
# the folder instead of ALGO, and any further arguments go to `sb3-omnet train` (e.g. -params ...).
#   bash experiments/mujoco_tasks/run.sh RUNS ALGO ENV SEED [TRAIN_ARGS...]   (writes RUNS/<ENV>/<LABEL or ALGO>-s<SEED>)
set -eu
RUNS=$1; ALGO=$2; ENV=$3; SEED=$4; shift 4
folder="$RUNS/$ENV/${LABEL:-$ALGO}-s$SEED"
resume=()
if compgen -G "$folder/rl_model_*_steps.zip" > /dev/null; then resume=(--resume "$folder"); fi
export OMP_NUM_THREADS=${THREADS:-1}
exec sb3-omnet train --algo "$ALGO" --env "$ENV" -n "${N:-30000}" --eval-freq "${EVAL_FREQ:-2500}" --eval-episodes 10 \
  --save-freq "${SAVE_FREQ:-5000}" --num-threads "${THREADS:-1}" --seed "$SEED" --run-folder "$folder" "${resume[@]}" "$@"
