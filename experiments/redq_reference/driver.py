"""
REDQ's reference implementation (github.com/watchernyu/REDQ, ``redq/algos/redq_sac.py``) on a gymnasium env, evaluated
as our runs are: the check of RESULTS section 10 (issue 39 part 4) that our SAC-20 collapses on Ant-v4 where the
baseline's own code does (or does not), and the cost of both codes side by side.

    python experiments/redq_reference/driver.py --redq PATH/TO/REDQ --env Ant-v4 --num-q 2 --seed 0 --steps 12500 \
        --out runs/p39ref/Ant-v4/ref-sac20-s0

``--num-q 2`` with the reference's ``num_min=2`` is the REDQ paper's SAC-20, ``--num-q 10`` is REDQ. The reference's
agent is used as its own driver (``experiments/train_redq_sac.py``, old gym API) uses it: ``get_exploration_action``
(uniform random actions until the buffer holds ``start_steps`` = 5000), ``store_data`` with ``terminated`` only (its
driver stores ``done = False`` at the time limit), ``train`` after every env step (20 updates once the buffer holds
more than 5000), every hyperparameter at the reference's default (MBPO's target entropy, -4 on Ant-v4). What differs
is only the loop around it: gymnasium's ``reset(seed=...)`` and 5-tuple ``step``, and our evaluation: every
``--eval-freq`` env steps, ``--eval-episodes`` deterministic episodes (``get_test_action``) on a separate env,
written as SB3's ``evaluations.npz``; training episodes go through SB3's ``Monitor`` (``0.monitor.csv``), so
``sb3-omnet run-cost`` and ``sb3-omnet plot`` read the folder as one of ours (with rl_zoo3's ``<env>/args.yml``:
algorithm ``sac20`` or ``redq``, env and seed); ``timing.csv`` holds the
wall clock of training (evaluations excluded) every 500 env steps. The REDQ code is imported
from ``--redq``, not installed, and none of it is in this repository.
"""

import argparse
import sys
import time
from collections import OrderedDict
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
import yaml
from stable_baselines3.common.monitor import Monitor


class NoLogger:
    """The reference agent's ``train(logger)`` stores scalars in a spinup-style logger; nothing here reads them."""

    def store(self, **kwargs: object) -> None:
        pass


def evaluate(agent: object, env: gym.Env, episodes: int) -> tuple[list[float], list[int]]:
    """:return: the return and length of ``episodes`` deterministic episodes"""
    returns, lengths = [], []
    for _ in range(episodes):
        obs, _ = env.reset()
        done, total, length = False, 0.0, 0
        while not done:
            obs, reward, terminated, truncated, _ = env.step(agent.get_test_action(obs))  # type: ignore[attr-defined]
            total, length, done = total + float(reward), length + 1, terminated or truncated
        returns.append(total)
        lengths.append(length)
    return returns, lengths


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--redq", required=True, help="a checkout of github.com/watchernyu/REDQ (the folder holding redq/)")
    parser.add_argument("--env", default="Ant-v4")
    parser.add_argument("--num-q", type=int, default=2, help="critics: 2 is SAC-20, 10 is REDQ (num_min stays 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=12500, help="env steps, the 5000 random ones included")
    parser.add_argument("--eval-freq", type=int, default=2500, help="env steps between evaluations (-1: none)")
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--out", required=True, help="the run's folder")
    args = parser.parse_args(argv)
    if not (Path(args.redq) / "redq" / "algos" / "redq_sac.py").is_file():
        parser.error(f"--redq {args.redq}: no redq/algos/redq_sac.py there (a checkout of github.com/watchernyu/REDQ)")
    sys.path.insert(0, str(Path(args.redq).resolve()))
    from redq.algos.redq_sac import REDQSACAgent

    torch.set_num_threads(args.threads)
    out = Path(args.out)
    (out / args.env).mkdir(parents=True, exist_ok=True)
    # rl_zoo3's record of a run, written as rl_zoo3 writes it, so that sb3-omnet plot reads the folder as one run
    algo = "sac20" if args.num_q == 2 else "redq"
    with open(out / args.env / "args.yml", "w") as file:
        yaml.dump(OrderedDict([("algo", algo), ("env", args.env), ("seed", args.seed)]), file)
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    env = Monitor(gym.make(args.env), filename=str(out / "0"))
    eval_env = gym.make(args.env)
    env.action_space.seed(args.seed)
    obs, _ = env.reset(seed=args.seed)
    eval_env.reset(seed=args.seed + 10_000)
    agent = REDQSACAgent(
        args.env, env.observation_space.shape[0], env.action_space.shape[0], env.action_space.high[0].item(),
        torch.device("cpu"), num_Q=args.num_q,
    )  # fmt: skip
    logger, timesteps, results, lengths, timing = NoLogger(), [], [], [], []
    training_seconds, clock = 0.0, time.perf_counter()
    for step in range(1, args.steps + 1):
        action = agent.get_exploration_action(obs, env)
        next_obs, reward, terminated, truncated, _ = env.step(action)
        agent.store_data(obs, action, reward, next_obs, terminated)
        agent.train(logger)
        obs = next_obs
        if terminated or truncated:
            obs, _ = env.reset()
        if step % 500 == 0:  # wall clock of training so far, evaluations excluded
            timing.append((step, training_seconds + time.perf_counter() - clock))
            lines = ["env_steps,training_seconds", *(f"{at},{seconds:.2f}" for at, seconds in timing)]
            (out / "timing.csv").write_text("\n".join(lines) + "\n")
        if args.eval_freq > 0 and step % args.eval_freq == 0:
            training_seconds += time.perf_counter() - clock
            episode_returns, episode_lengths = evaluate(agent, eval_env, args.eval_episodes)
            timesteps.append(step)
            results.append(episode_returns)
            lengths.append(episode_lengths)
            np.savez(out / "evaluations.npz", timesteps=np.array(timesteps), results=np.array(results),
                     ep_lengths=np.array(lengths))  # fmt: skip
            print(f"{step} env steps: evaluation return {np.mean(episode_returns):.1f}, "
                  f"{training_seconds / 60:.1f} min of training so far", flush=True)  # fmt: skip
            clock = time.perf_counter()


if __name__ == "__main__":
    main()
