# SR-SAC: SAC-20 with a full reset every 100K env steps (the OMNet paper's setting).
# Keys are gymnasium env ids; "default" serves any other Box env.
Hopper-v4: &paper
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  gradient_steps: 20
  policy_delay: 20
  reset_interval: 100000
  policy_kwargs: "dict(n_critics=2, net_arch=[256, 256])"
Walker2d-v4: *paper
Ant-v4: *paper
Humanoid-v4: *paper
PointMaze2D-v0:
  <<: *paper
  n_timesteps: 30000
  learning_starts: 1000
  # every position reached, for the visitation maps (sb3-omnet maze-visitation)
  callback: sb3_omnet.analysis.visitation.PositionRecorder
Pendulum-v1:
  <<: *paper
  n_timesteps: 5000
  learning_starts: 1000
default: *paper
