# The ensemble baselines of the paper on Hopper-v4 at hopper_small's scale (issue 9): REDQ (10 critics) and DroQ
# (2 dropout critics, the paper's Hopper dropout 0.001), with hopper_small's budget, evaluations, value bias and
# checkpoints, so their runs sit beside hopper_small's OMNet, SAC-20, Sin-SAC and SAC runs.
folder: sweeps/hopper_ensembles
n_timesteps: 30000
envs: [Hopper-v4]
seeds: 2
train_args: "--eval-freq 2500 --eval-episodes 10 --save-freq 5000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [redq, droq]
