# REDQ: 10 critics, TD target = min over a random subset of 2, actor on the mean of all 10, replay ratio 20,
# policy delay 20. Keys are gymnasium env ids; "default" serves any other Box env.
# On the paper's four MuJoCo envs, the baseline code's defaults (the paper keeps every unnamed hyperparameter at
# them; sources in docs/presets.md): MBPO's target entropies from REDQ's redq/algos/core.py (lines 11-13) and
# Xavier-uniform weights with zero biases (core.py, weights_init_, lines 18-22).
Hopper-v4: &paper
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  gradient_steps: 20
  policy_delay: 20
  n_target_members: 2
  policy_kwargs: "dict(init='xavier', n_critics=10, net_arch=[256, 256])"
  target_entropy: -1.0
Walker2d-v4: &walker2d_v4
  <<: *paper
  target_entropy: -3.0
Ant-v4: &ant_v4
  <<: *paper
  target_entropy: -4.0
Humanoid-v4: &humanoid_v4
  <<: *paper
  target_entropy: -2.0
PointMaze2D-v0:
  <<: *paper
  n_timesteps: 30000
  learning_starts: 1000
  # every position reached, for the visitation maps (sb3-omnet maze-visitation)
  callback: sb3_omnet.callbacks.PositionRecorder
  policy_kwargs: "dict(n_critics=10, net_arch=[256, 256])"
  target_entropy: 'auto'
Pendulum-v1:
  <<: *paper
  learning_starts: 1000
  n_timesteps: 5000
  policy_kwargs: "dict(n_critics=10, net_arch=[256, 256])"
  target_entropy: 'auto'
# gymnasium 1.x's v5 MuJoCo envs: the values of their v4 entries (the paper ran v4; docs/presets.md says how
# the v5 envs differ)
Hopper-v5: *paper
Walker2d-v5: *walker2d_v4
Ant-v5: *ant_v4
Humanoid-v5: *humanoid_v4
default:
  <<: *paper
  policy_kwargs: "dict(n_critics=10, net_arch=[256, 256])"
  target_entropy: 'auto'
