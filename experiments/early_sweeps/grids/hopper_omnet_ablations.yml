# Why does OMNet plateau on Hopper-v4 at 30K env steps (docs/RESULTS.md section 3)? OMNet with one of its choices
# switched off at a time, beside OMNet itself (hopper_small's omnet settings): plain Adam instead of the
# subnet-restricted step, a dense actor (OMNet critic only), no LayerNorm; and REDQ's Hopper target entropy
# (-1 instead of SB3's -|A| = -3), as OMNet's entropy coefficient falls lower than SAC-20's.
folder: sweeps/hopper_omnet_ablations
n_timesteps: 30000
envs: [Hopper-v4]
seeds: 2
train_args: "--eval-freq 2500 --eval-episodes 10 --save-freq 5000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [omnet]
experiments:
  - label: omnet
  - label: omnet-plain-adam
    hyperparams: {masked_updates: false}
  - label: omnet-dense-actor
    hyperparams: {policy_kwargs.subnet_actor: false}
  - label: omnet-no-layernorm
    hyperparams: {policy_kwargs.layer_norm: false}
  - label: omnet-target-entropy-1
    hyperparams: {target_entropy: -1.0}
