#!/bin/bash
# Issue 58, step 2: one run of ALGO (omnet, sac20 or sac) on Hopper-v4 with SEED to 125K env steps, the paper's preset,
# evaluated every 5K (10 deterministic episodes), the value bias measured every 5K by ValueBiasCallback during
# training, a checkpoint with the replay buffer every 5K, one torch thread. A folder that holds a checkpoint is resumed
# from its newest one (at an episode boundary, exactly); unstash.sh first puts a stashed checkpoint back.
#   bash experiments/hopper_125k/run.sh RUNS ALGO SEED        (writes RUNS/Hopper-v4/<ALGO>-s<SEED>)
set -eu
RUNS=$1; ALGO=$2; SEED=$3
N=125000 EVAL_FREQ=5000 SAVE_FREQ=5000 exec bash "$(dirname "$0")/../mujoco_tasks/run.sh" "$RUNS" "$ALGO" Hopper-v4 "$SEED" \
  -params "callback:[{'sb3_omnet.callbacks.ValueBiasCallback': {'eval_freq': 5000}}]"
