# DroQ: two critics with Linear -> Dropout -> LayerNorm -> ReLU hidden layers, replay ratio 20, policy delay 20.
# Dropout rates per env: the OMNet paper's Appendix C; DroQ's default 0.01 elsewhere.
# Keys are gymnasium env ids; "default" serves any other Box env.
Hopper-v4: &paper
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  gradient_steps: 20
  policy_delay: 20
  policy_kwargs: "dict(n_critics=2, dropout=0.001, layer_norm=True, net_arch=[256, 256])"
Walker2d-v4:
  <<: *paper
  policy_kwargs: "dict(n_critics=2, dropout=0.003, layer_norm=True, net_arch=[256, 256])"
Ant-v4:
  <<: *paper
  policy_kwargs: "dict(n_critics=2, dropout=0.01, layer_norm=True, net_arch=[256, 256])"
Humanoid-v4:
  <<: *paper
  policy_kwargs: "dict(n_critics=2, dropout=0.03, layer_norm=True, net_arch=[256, 256])"
PointMaze2D-v0:
  <<: *paper
  n_timesteps: 30000
  learning_starts: 1000
  policy_kwargs: "dict(n_critics=2, dropout=0.01, layer_norm=True, net_arch=[256, 256])"
  # every position reached, for the visitation maps (sb3-omnet maze-visitation)
  callback: sb3_omnet.analysis.visitation.PositionRecorder
Pendulum-v1:
  <<: *paper
  learning_starts: 1000
  policy_kwargs: "dict(n_critics=2, dropout=0.01, layer_norm=True, net_arch=[256, 256])"
  n_timesteps: 5000
default:
  <<: *paper
  policy_kwargs: "dict(n_critics=2, dropout=0.01, layer_norm=True, net_arch=[256, 256])"
