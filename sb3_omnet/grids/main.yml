# The paper's main comparison (Section 4.1, Figure 2): 6 algorithms x 4 MuJoCo envs x 10 seeds x 300K env steps,
# evaluated every 5K steps (10 deterministic episodes), with the value bias (REDQ's protocol) every 5K steps.
folder: sweeps/main
n_timesteps: 300000
envs: [Hopper-v4, Walker2d-v4, Ant-v4, Humanoid-v4]
seeds: 10
train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [omnet, sac, sac20, redq, droq, srsac]
