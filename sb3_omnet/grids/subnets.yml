# Ablation of the number of subnets (Section 4.4, Figure 9b and Section 4.5): 2, 3, 4, 5 and 8 fixed subnets,
# and the "infinite" case (subnets: null = fresh random masks at every forward pass).
folder: sweeps/subnets
n_timesteps: 300000
envs: [Hopper-v4, Walker2d-v4, Ant-v4, Humanoid-v4]
seeds: 10
train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
algos: [omnet]
label: "omnet-subnets{subnets}"
axes:
  policy_kwargs.subnets: [2, 3, 4, 5, 8, null]
