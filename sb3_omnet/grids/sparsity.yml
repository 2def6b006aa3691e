# Ablation of the subnets' sparsity (Section 4.4, Figure 9a). The paper does not list its sparsity values:
# these five span its "wide range"; 0.5 is the default of the main comparison.
folder: sweeps/sparsity
n_timesteps: 300000
envs: [Hopper-v4, Walker2d-v4, Ant-v4, Humanoid-v4]
seeds: 10
train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
algos: [omnet]
label: "omnet-sparsity{sparsity}"
axes:
  policy_kwargs.sparsity: [0.1, 0.3, 0.5, 0.7, 0.9]
