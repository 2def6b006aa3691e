"""
Did a change slow the training step? The package at an earlier commit and the working tree's, in ONE process, their
``train(20, 256)`` calls interleaved (before, after, after, before, ...), so that the machine's drifts hit both alike.

    python -m benchmarks.before_after HEAD --algos omnet sac20 --threads 1 2
    python -m benchmarks.before_after HEAD --algos omnet --env Ant-v4 --policy-kwargs "{'subnets': None}"

The earlier package is ``git archive``d into a temporary folder and imported under another name (its own imports
renamed), so both run side by side. Models: the paper presets on the env, a replay buffer of 1000 random transitions.
Prints a markdown table: median ms per gradient step before and after, their ratio, and the quartiles of the ratio of
each interleaved pair. ``--policy-kwargs`` is merged into every preset's ``policy_kwargs`` (on both sides).
"""

import argparse
import ast
import importlib
import io
import re
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path
from types import ModuleType

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm

import sb3_omnet
from benchmarks.machine import describe, summary
from sb3_omnet.presets import paper_hyperparams

ROOT = Path(__file__).resolve().parents[1]
BEFORE = "sb3_omnet_before"


def import_before(revision: str, folder: Path) -> ModuleType:
    """:return: the package as it was at ``revision``, imported as ``sb3_omnet_before``"""
    archive = subprocess.run(["git", "archive", revision, "sb3_omnet"], cwd=ROOT, check=True, capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    (folder / "sb3_omnet").rename(folder / BEFORE)
    for path in (folder / BEFORE).rglob("*.py"):
        path.write_text(re.sub(r"\bsb3_omnet\b", BEFORE, path.read_text()))
    sys.path.insert(0, str(folder))
    return importlib.import_module(BEFORE)


def build(package: ModuleType, algo: str, env_id: str, policy_kwargs: dict | None = None) -> BaseAlgorithm:
    """
    :param policy_kwargs: merged into the preset's ``policy_kwargs``
    :return: ``algo`` of ``package`` with the paper presets on ``env_id`` and 1000 random transitions to train on
    """
    dropped = ("n_timesteps", "policy", "learning_starts")
    kwargs = {k: v for k, v in paper_hyperparams(algo, env_id).items() if k not in dropped}
    if policy_kwargs:
        kwargs["policy_kwargs"] = {**kwargs.get("policy_kwargs", {}), **policy_kwargs}
    th.manual_seed(0)
    model = package.ALGORITHMS[algo]("MlpPolicy", gym.make(env_id), seed=0, learning_starts=0, **kwargs)
    rng = np.random.default_rng(0)
    obs = model.env.reset()
    for _ in range(1000):
        action = rng.uniform(-1, 1, (1, *model.action_space.shape)).astype(np.float32)
        new_obs, reward, done, info = model.env.step(action)
        model.replay_buffer.add(obs, new_obs, action, reward, done, info)
        obs = new_obs
    model._setup_learn(1000)  # the logger that train records into
    return model


def compare(
    before: ModuleType, algo: str, env_id: str, rounds: int, policy_kwargs: dict | None = None
) -> tuple[float, float, np.ndarray]:
    """:return: median ms per gradient step before and after, and each interleaved pair's after / before"""
    models = {"before": build(before, algo, env_id, policy_kwargs), "after": build(sb3_omnet, algo, env_id, policy_kwargs)}
    for model in models.values():
        for _ in range(3):
            model.train(20, 256)  # type: ignore[attr-defined]
    times: dict[str, list[float]] = {"before": [], "after": []}
    for r in range(rounds):
        for side in ("before", "after") if r % 2 == 0 else ("after", "before"):
            start = time.perf_counter()
            models[side].train(20, 256)  # type: ignore[attr-defined]
            times[side].append((time.perf_counter() - start) / 20 * 1000)
    ratios = np.array(times["after"]) / np.array(times["before"])
    return float(np.median(times["before"])), float(np.median(times["after"])), ratios


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("revision", help="the commit to compare the working tree with (e.g. HEAD)")
    parser.add_argument("--algos", nargs="+", default=["omnet", "sac20"])
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--threads", nargs="+", type=int, default=[1])
    parser.add_argument("--rounds", type=int, default=40, help="interleaved train(20, 256) calls per side")
    parser.add_argument("--policy-kwargs", default="{}", help="a Python dict merged into the presets' policy_kwargs")
    args = parser.parse_args(argv)
    if args.rounds < 1 or min(args.threads) < 1:
        parser.error("--rounds and --threads must be >= 1")
    try:
        policy_kwargs = ast.literal_eval(args.policy_kwargs)
    except (ValueError, SyntaxError):
        policy_kwargs = None
    if not isinstance(policy_kwargs, dict):
        parser.error(f"--policy-kwargs {args.policy_kwargs!r}: not a Python dict literal, e.g. \"{{'subnets': None}}\"")
    with tempfile.TemporaryDirectory() as folder:
        before = import_before(args.revision, Path(folder))
        command = "python -m benchmarks.before_after " + " ".join(argv if argv is not None else sys.argv[1:])
        changed = f" with policy_kwargs {policy_kwargs}" if policy_kwargs else ""
        print(f"`{command}` on {summary(describe())}; {args.env}, the paper presets{changed}, batch 256\n")
        print("| algorithm | torch threads | before ms / gradient step | after ms | after / before | pair ratios, quartiles |")
        print("|---|---|---|---|---|---|")
        for threads in args.threads:
            th.set_num_threads(threads)
            for algo in args.algos:
                b, a, ratios = compare(before, algo, args.env, args.rounds, policy_kwargs)
                q1, q3 = np.percentile(ratios, [25, 75])
                print(f"| {algo} | {threads} | {b:.2f} | {a:.2f} | {a / b:.3f} | {q1:.3f}-{q3:.3f} |", flush=True)


if __name__ == "__main__":
    main()
