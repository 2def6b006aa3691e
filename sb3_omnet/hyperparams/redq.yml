# REDQ: 10 critics, TD target = min over a random subset of 2, actor on the mean of all 10, replay ratio 20,
# policy delay 20. Target entropy: the REDQ reference code's default ("mbpo") on the paper's four envs,
# SAC's -action_dim elsewhere. Keys are gymnasium env ids; "default" serves any other Box env.
Hopper-v4: &paper
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  gradient_steps: 20
  policy_delay: 20
  n_target_critics: 2
  target_entropy: -1.0
  policy_kwargs: "dict(n_critics=10, net_arch=[256, 256])"
Walker2d-v4:
  <<: *paper
  target_entropy: -3.0
Ant-v4:
  <<: *paper
  target_entropy: -4.0
Humanoid-v4:
  <<: *paper
  target_entropy: -2.0
PointMaze2D-v0:
  <<: *paper
  target_entropy: 'auto'
  n_timesteps: 30000
  learning_starts: 1000
  # every position reached, for the visitation maps (sb3-omnet maze-visitation)
  callback: sb3_omnet.analysis.visitation.PositionRecorder
Pendulum-v1:
  <<: *paper
  target_entropy: 'auto'
  learning_starts: 1000
  n_timesteps: 5000
default:
  <<: *paper
  target_entropy: 'auto'
