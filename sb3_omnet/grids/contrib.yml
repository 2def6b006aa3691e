# Optional rows of the paper's main comparison: sb3-contrib's CrossQ and TQC (not in the paper), with their own papers'
# settings (sb3_omnet/hyperparams/crossq.yml, tqc.yml; replay ratio 1). Same envs, seeds, budget and evaluation as
# main.yml, and the same folder: `sb3-omnet plot sweeps/main` then shows them beside the paper's algorithms.
folder: sweeps/main
n_timesteps: 300000
envs: [Hopper-v4, Walker2d-v4, Ant-v4, Humanoid-v4]
seeds: 10
train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
hyperparams:
  callback: ["sb3_omnet.callbacks.ValueBiasCallback"]
algos: [crossq, tqc]
