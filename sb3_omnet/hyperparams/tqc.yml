# TQC (sb3-contrib's, re-exported): not an algorithm of the OMNet paper, an optional baseline row.
# Settings: rl_zoo3 2.9.2's hyperparams/tqc.yml (its "mujoco-defaults" entry: SB3's TQC defaults, which follow the TQC
# paper, Kuznetsov et al., ICML 2020: 5 critics of 25 quantiles, 2 dropped per critic, 5 on Hopper; 10K warm-up steps)
# and its Pendulum-v1 entry. n_timesteps is this package's budget (the paper's 300K), not rl_zoo3's 1e6.
Hopper-v4: &hopper_v4
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 10000
  top_quantiles_to_drop_per_net: 5
Walker2d-v4: &mujoco
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_starts: 10000
Ant-v4: &ant_v4
  <<: *mujoco
Humanoid-v4: &humanoid_v4
  <<: *mujoco
Pendulum-v1:
  n_timesteps: 20000
  policy: 'MlpPolicy'
  learning_rate: 1.0e-3
# gymnasium 1.x's v5 MuJoCo envs: the values of their v4 entries (the paper ran v4; docs/presets.md says how
# the v5 envs differ)
Hopper-v5: *hopper_v4
Walker2d-v5: *mujoco
Ant-v5: *ant_v4
Humanoid-v5: *humanoid_v4
default:
  n_timesteps: 300000
  policy: 'MlpPolicy'
