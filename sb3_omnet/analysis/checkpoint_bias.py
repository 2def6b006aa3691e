"""
``sb3-omnet value-bias RUN``: the value bias of a run's checkpoints, measured afterwards with the protocol of
:class:`~sb3_omnet.callbacks.value_bias.ValueBiasCallback`, for runs trained without it. The result is the run's
``value_bias.npz``, the file the callback writes, so ``sb3-omnet plot`` draws it as it draws a measured one.
"""

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
import yaml
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_omnet.analysis.diagnose import find_checkpoints
from sb3_omnet.callbacks.value_bias import VALUE_BIAS_FILE, ValueBiasCallback

_UNSUPPORTED = ("normalize", "env_wrapper", "frame_stack")  # rl_zoo3 settings that change the env the agent sees


def run_env(run: Path) -> tuple[str, dict[str, Any]]:
    """
    :param run: a run folder of ``sb3-omnet train`` (rl_zoo3 writes ``<env id>/args.yml`` and ``config.yml`` in it)
    :return: the env id and ``env_kwargs`` the run trained on
    :raises ValueError: without ``args.yml``, or for a run whose env rl_zoo3 wrapped or normalised
    """
    found = sorted(run.glob("*/args.yml"))
    if not found:
        raise ValueError(f"{run}: no <env>/args.yml (not a run of sb3-omnet train): pass --env")
    with open(found[0]) as file:  # written by rl_zoo3 with python tags (OrderedDict), as rl_zoo3's enjoy reads it
        args = dict(yaml.load(file, Loader=yaml.UnsafeLoader))
    config_file = found[0].parent / "config.yml"
    config: dict[str, Any] = {}
    if config_file.is_file():
        with open(config_file) as file:
            config = dict(yaml.load(file, Loader=yaml.UnsafeLoader))
    used = [key for key in _UNSUPPORTED if config.get(key)]
    if used:
        raise ValueError(f"{run}: its env was changed by rl_zoo3's {', '.join(used)}, which value-bias does not rebuild")
    return args["env"], dict(args.get("env_kwargs") or {})


def measure_checkpoints(
    run: Path,
    algorithm: type[BaseAlgorithm],
    steps: list[int] | None = None,
    env: str | None = None,
    n_pairs: int = 1000,
    keep_first: int = 350,
    seed: int = 0,
) -> dict[str, np.ndarray]:
    """
    :param run: a run folder with checkpoints ``rl_model_<N>_steps.zip``
    :param algorithm: the class that trained it
    :param steps: env steps to measure (default: every checkpoint)
    :param env: env id to roll out (default: the run's, :func:`run_env`)
    :param n_pairs: (s, a) pairs per measurement, as the callback's
    :param keep_first: states kept from the start of each episode, as the callback's
    :param seed: the k-th measurement resets its env with ``seed + k`` (as the callback's) and seeds torch with it
    :return: the arrays of ``value_bias.npz``: ``timesteps``, ``mean``, ``normalized_mean``, ``normalized_std``
    """
    checkpoints = find_checkpoints(run, None if steps is None else sorted(steps))
    env_id, env_kwargs = run_env(run) if env is None else (env, {})
    history: dict[str, list[float]] = {"timesteps": [], "mean": [], "normalized_mean": [], "normalized_std": []}
    for k, checkpoint in enumerate(checkpoints.values()):
        eval_env = DummyVecEnv([lambda: gym.make(env_id, **env_kwargs)])
        model = algorithm.load(checkpoint, env=eval_env, device="cpu")  # callbacks need the model's env
        model.set_logger(Logger(folder=None, output_formats=[]))  # records nothing: the result is returned
        callback = ValueBiasCallback(eval_env, n_pairs=n_pairs, keep_first=keep_first, seed=seed + k)
        callback.init_callback(model)
        callback.num_timesteps = model.num_timesteps
        th.manual_seed(seed + k)
        result = callback.measure()
        eval_env.close()
        history["timesteps"].append(float(model.num_timesteps))
        for key, value in result.items():
            history[key].append(value)
    return {key: np.array(values) for key, values in history.items()}


def output_path(run: Path, overwrite: bool = False) -> Path:
    """
    :return: the run's ``value_bias.npz``, where the measurement is written (``np.savez(path, **arrays)``)
    :raises ValueError: if the run already has one and ``overwrite`` is not set (it may be the training's own)
    """
    path = run / VALUE_BIAS_FILE
    if path.exists() and not overwrite:
        raise ValueError(f"{path} exists (perhaps measured in training): pass --overwrite to replace it")
    return path


def markdown_table(results: dict[str, dict[str, np.ndarray]]) -> str:
    """:param results: run label -> :func:`measure_checkpoints`' arrays; :return: a row per env step and run"""
    lines = ["| env step | run | bias Q - G | normalized bias | normalized std |", "|---|---|---|---|---|"]
    steps = sorted({int(t) for arrays in results.values() for t in arrays["timesteps"]})
    for step in steps:
        for label, arrays in results.items():
            for i in np.flatnonzero(arrays["timesteps"] == step):
                mean, normalized, spread = (arrays[key][i] for key in ("mean", "normalized_mean", "normalized_std"))
                lines.append(f"| {step} | {label} | {mean:.3g} | {normalized:.3g} | {spread:.3g} |")
    return "\n".join(lines)
