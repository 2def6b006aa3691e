!!python/object/apply:collections.OrderedDict
- - - batch_size
    - 256
  - - callback
    - - sb3_omnet.analysis.value_bias.ValueBiasCallback:
          eval_freq: 5000
  - - gradient_steps
    - 20
  - - learning_rate
    - 0.0003
  - - learning_starts
    - 5000
  - - n_timesteps
    - 300000
  - - policy
    - OMNetSACPolicy
  - - policy_delay
    - 20
  - - policy_kwargs
    - dict(init='xavier', subnets=5, sparsity=0.5, layer_norm=True, net_arch=[256,
      256])
  - - target_entropy
    - -3.0
