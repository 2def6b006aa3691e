#!/bin/bash
# Issue 73, step 2: one run of ALGO (omnet, sac20 or sac) on ENV (Walker2d-v4 or Ant-v4) with SEED to 125K env steps,
# the paper's preset, evaluated every 5K (10 deterministic episodes), the value bias measured every 5K by
# ValueBiasCallback during training, a checkpoint with the replay buffer every 5K, one torch thread: the flags of
# issue 58's Hopper-v4 runs. A folder that holds a checkpoint is resumed from its newest one; unstash.sh first
# rebuilds a stashed run's checkpoint and replay buffer.
#   bash experiments/mujoco_125k/run.sh RUNS ALGO ENV SEED        (writes RUNS/<ENV>/<ALGO>-s<SEED>)
set -eu
RUNS=$1; ALGO=$2; ENV=$3; SEED=$4
N=125000 EVAL_FREQ=5000 SAVE_FREQ=5000 exec bash "$(dirname "$0")/../mujoco_tasks/run.sh" "$RUNS" "$ALGO" "$ENV" "$SEED" \
  -params "callback:[{'sb3_omnet.callbacks.ValueBiasCallback': {'eval_freq': 5000}}]"
