# The single-critic comparison (Section 4.1): OMNet with ONE critic against single-critic high-replay-ratio
# baselines (Sin-SAC, Sin-DroQ, SR-Sin-SAC) on the 4 MuJoCo envs, 10 seeds, 300K env steps.
folder: sweeps/single_critic
n_timesteps: 300000
envs: [Hopper-v4, Walker2d-v4, Ant-v4, Humanoid-v4]
seeds: 10
train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [omnet, sinsac, sindroq, srsinsac]
