"""Observations as the replay buffer gives them: a tensor, or a dict of tensors (SB3's ``Dict`` spaces)."""

from collections.abc import Callable

import torch as th
from stable_baselines3.common.type_aliases import PyTorchObs


def map_observations(fn: Callable[[th.Tensor], th.Tensor], obs: PyTorchObs) -> PyTorchObs:
    """
    :param fn: applied to every tensor of ``obs``
    :param obs: a tensor or a dict of tensors
    :return: ``fn(obs)``, or the dict of ``fn`` of each entry
    """
    if isinstance(obs, dict):
        return {key: fn(value) for key, value in obs.items()}
    return fn(obs)


def batch_size(obs: PyTorchObs) -> int:
    """:return: the length of the first dimension of ``obs`` (of its first entry, for a dict)"""
    return len(next(iter(obs.values()))) if isinstance(obs, dict) else len(obs)
