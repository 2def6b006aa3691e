"""
Quickstart: train OMNetSAC on Pendulum-v1 for a few thousand steps, log to TensorBoard, evaluate.

    python examples/quickstart.py                 # 3000 env steps: 3 min 16 s on this project's 2-core CPU machine
    python examples/quickstart.py --steps 300000 --env Hopper-v4   # the paper's budget, with Hopper's paper preset

On an env with a preset in sb3_omnet/hyperparams/omnet.yml (Pendulum-v1, the 2-D maze, Hopper-v4, Walker2d-v4, Ant-v4,
Humanoid-v4 and their v5 ids) the model takes that preset (its learning_starts too, unless --learning-starts is given)
and prints it; elsewhere the constructor's SB3 defaults with the paper's 5 subnets and sparsity 0.5, and it says so.
"""

import argparse
from pathlib import Path

import gymnasium as gym
import torch as th
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from sb3_omnet import OMNetSAC
from sb3_omnet.presets import has_preset, paper_hyperparams


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--learning-starts", type=int, default=None, help="default: the preset's, else 1000")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--logdir", default="runs")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (docs/benchmarks.md: one, unless alone)")
    args = parser.parse_args()
    if args.threads < 1:
        parser.error(f"--threads {args.threads}: use an int >= 1")
    th.set_num_threads(args.threads)

    if has_preset("omnet", args.env):
        settings = paper_hyperparams("omnet", args.env)
        print(f"{args.env}: the preset of sb3_omnet/hyperparams/omnet.yml: {settings}")
    else:
        settings = {"learning_starts": 1000, "policy_kwargs": dict(subnets=5, sparsity=0.5)}  # the paper's OMNet settings
        print(f"{args.env}: no paper preset; SB3's defaults with {settings}")
    if args.learning_starts is not None:
        settings["learning_starts"] = args.learning_starts
    model = OMNetSAC("OMNetSACPolicy", args.env, tensorboard_log=args.logdir, seed=args.seed, verbose=1, **settings)
    model.learn(args.steps, tb_log_name=f"OMNetSAC_{args.env}")
    # wrapped in a Monitor, as SB3 advises: evaluate_policy then reads whole episodes from it (and warns without one)
    mean_return, std_return = evaluate_policy(model, Monitor(gym.make(args.env)), n_eval_episodes=10, deterministic=True)
    print(f"evaluation over 10 deterministic episodes: {mean_return:.1f} +/- {std_return:.1f}")
    saved = Path(args.logdir) / f"omnet_{args.env}.zip"
    model.save(saved)
    print(f"TensorBoard logs: {Path(model.logger.get_dir()).resolve()}  (view with: tensorboard --logdir {args.logdir})")
    print(f"model saved to {saved.resolve()}")


if __name__ == "__main__":
    main()
