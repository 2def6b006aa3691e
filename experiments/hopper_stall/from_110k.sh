#!/bin/bash
# Issue 71, step 4a: OMNet seed 0 on Hopper-v4 resumed from its stalled 110K checkpoint with its replay buffer (both
# from git's history: the stash of commit 3ba7340) to 130K env steps, with ONE change given as -params (none for the
# control), evaluated every 5K (10 deterministic episodes), the value bias every 5K, a checkpoint every 5K, one torch
# thread. LABEL reset re-initialises actor, critic, target and entropy coefficient first, keeping buffer and masks
# (SR-SAC's reset, OMNetSAC.reset_networks). A folder that holds a later checkpoint is resumed from it.
#   bash experiments/hopper_stall/from_110k.sh RUNS LABEL [-params KEY:VALUE]   (writes RUNS/Hopper-v4/<LABEL>-s0)
set -eu
RUNS=$1; LABEL=$2; shift 2
folder="$RUNS/Hopper-v4/$LABEL-s0"
stash=3ba7340:experiments/hopper_125k/stash/omnet-s0
if ! compgen -G "$folder/rl_model_*_steps.zip" > /dev/null; then
  mkdir -p "$folder"
  git show "$stash/rl_model_110000_steps.zip" > "$folder/rl_model_110000_steps.zip"
  git show "$stash/rl_model_replay_buffer_110000_steps.pkl.xz" | xz -d > "$folder/rl_model_replay_buffer_110000_steps.pkl"
  for f in evaluations.npz value_bias.npz; do git show "$stash/$f" > "$folder/$f"; done  # the curves to 110K continue
  if [ "$LABEL" = reset ]; then
    python -c "import sys; from sb3_omnet import OMNetSAC; m = OMNetSAC.load(sys.argv[1]); m.reset_networks(); m.save(sys.argv[1])" \
      "$folder/rl_model_110000_steps.zip"
  fi
fi
extra=()
if [ $# -gt 0 ] && [ "$1" = -params ]; then shift; extra=("$@"); fi
LABEL=$LABEL N=130000 EVAL_FREQ=5000 SAVE_FREQ=5000 exec bash "$(dirname "$0")/../mujoco_tasks/run.sh" "$RUNS" omnet Hopper-v4 0 \
  -params "callback:[{'sb3_omnet.callbacks.ValueBiasCallback': {'eval_freq': 5000}}]" "${extra[@]}"
