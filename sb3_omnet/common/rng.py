"""Random-generator states a resumed run needs to continue exactly as the uninterrupted one would."""

import random
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv


def env_rng_states(env: VecEnv | None) -> list[dict] | None:
    """:return: the ``np_random`` state of every sub-env of a ``DummyVecEnv`` (``None`` for other VecEnvs)"""
    venv = env.unwrapped if env is not None else None
    if not isinstance(venv, DummyVecEnv):
        return None
    return [dict(sub.unwrapped.np_random.bit_generator.state) for sub in venv.envs]


def capture_rng_states(action_space: spaces.Space) -> dict[str, Any]:
    """:return: the states of torch's (CPU and CUDA), numpy's and Python's global generators, and the action space's"""
    return {
        "torch": th.get_rng_state(),
        "cuda": th.cuda.get_rng_state_all() if th.cuda.is_available() else None,
        "numpy": np.random.get_state(),
        "python": random.getstate(),
        "action_space": dict(action_space.np_random.bit_generator.state),
    }


def restore_rng_states(states: dict[str, Any], action_space: spaces.Space) -> None:
    """Set every generator captured by :func:`capture_rng_states` back to its saved state."""
    th.set_rng_state(states["torch"])
    if states.get("cuda") is not None and th.cuda.is_available():
        th.cuda.set_rng_state_all(states["cuda"])
    np.random.set_state(states["numpy"])
    random.setstate(states["python"])
    action_space.np_random.bit_generator.state = states["action_space"]


def restart_episodes(env: VecEnv, sub_env_states: list[dict] | None) -> np.ndarray:
    """
    Reset every sub-env, its generator first set back to ``sub_env_states`` (taken before the step whose automatic
    reset began the current episodes), so the resets draw the same first states as in the original run.

    :return: the first observations
    """
    venv = env.unwrapped
    if sub_env_states is not None and isinstance(venv, DummyVecEnv) and len(sub_env_states) == len(venv.envs):
        for sub, state in zip(venv.envs, sub_env_states):
            sub.unwrapped.np_random.bit_generator.state = state
        venv._reset_seeds()  # reset without the construction seed, which would restart the generators
    return env.reset()  # type: ignore[return-value]
