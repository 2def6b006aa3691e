# Hopper-v4 at the scale of a 2-core machine (issue 9): OMNet, SAC-20, Sin-SAC and SAC, 2 seeds, 30K env steps
# (5000 warm-up), evaluated every 2500 steps, value bias every 5000 steps, checkpoints every 5000 steps so that a
# longer budget continues these runs (rerun with a larger -n).
folder: sweeps/hopper_small
n_timesteps: 30000
envs: [Hopper-v4]
seeds: 2
train_args: "--eval-freq 2500 --eval-episodes 10 --save-freq 5000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [omnet, sac20, sinsac, sac]
