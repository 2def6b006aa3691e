# OMNetSAC with the paper's settings (Section 4.1): 5 subnets, sparsity 0.5, ONE critic, layer norm in actor and
# critic, replay ratio 20, policy delay 20. Keys are gymnasium env ids; "default" serves any other Box env.
Hopper-v4: &paper
  n_timesteps: 300000
  policy: 'OMNetSACPolicy'
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  gradient_steps: 20
  policy_delay: 20
  policy_kwargs: "dict(n_subnets=5, sparsity=0.5, layer_norm=True, net_arch=[256, 256])"
Walker2d-v4: *paper
Ant-v4: *paper
Humanoid-v4: *paper
# the paper's 2-D maze (Appendix B): 1000 warm-up steps
PointMaze2D-v0:
  <<: *paper
  n_timesteps: 30000
  learning_starts: 1000
  # every position reached, for the visitation maps (sb3-omnet maze-visitation)
  callback: sb3_omnet.analysis.visitation.PositionRecorder
# a quick smoke task
Pendulum-v1:
  <<: *paper
  n_timesteps: 5000
  learning_starts: 1000
default: *paper
