# The 2-D maze (Section 4.2, Figures 5-7): the OMNet actor against a dense actor, both with OMNet's critic,
# 10 seeds, 3000 env steps (1000 warm-up), evaluated every 500 steps; every position is recorded
# (positions.npz, for sb3-omnet maze-visitation) and a checkpoint every 500 steps (for sb3-omnet trajectories).
folder: sweeps/maze
n_timesteps: 3000
envs: [PointMaze2D-v0]
seeds: 10
train_args: "--eval-freq 500 --eval-episodes 5 --save-freq 500"
algos: [omnet]
experiments:
  - label: omnet
  - label: omnet-dense
    hyperparams: {policy_kwargs.subnet_actor: false}
