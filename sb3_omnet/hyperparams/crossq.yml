# CrossQ (sb3-contrib's, re-exported): not an algorithm of the OMNet paper, an optional baseline row.
# Settings: rl_zoo3 2.9.2's hyperparams/crossq.yml (its "mujoco-defaults" and Pendulum-v1 entries), which follow the
# CrossQ paper (Bhatt et al., ICLR 2024): replay ratio 1, no target network, BatchRenorm, policy delay 3, a 2048-wide
# critic, learning rate 1e-3. n_timesteps is this package's budget (the paper's 300K), not rl_zoo3's 5e6.
Hopper-v4: &mujoco
  n_timesteps: 300000
  policy: 'MlpPolicy'
  buffer_size: 1000000
  learning_rate: 1.0e-3
  learning_starts: 5000
  policy_delay: 3
  policy_kwargs: "dict(net_arch=dict(pi=[256, 256], qf=[2048, 2048]))"
Walker2d-v4: &walker2d_v4
  <<: *mujoco
Ant-v4: &ant_v4
  <<: *mujoco
Humanoid-v4: &humanoid_v4
  <<: *mujoco
Pendulum-v1:
  n_timesteps: 20000
  policy: 'MlpPolicy'
  policy_delay: 2
  policy_kwargs: "dict(net_arch=[256, 256])"
# gymnasium 1.x's v5 MuJoCo envs: the values of their v4 entries (the paper ran v4; docs/presets.md says how
# the v5 envs differ)
Hopper-v5: *mujoco
Walker2d-v5: *walker2d_v4
Ant-v5: *ant_v4
Humanoid-v5: *humanoid_v4
default:
  n_timesteps: 300000
  policy: 'MlpPolicy'
