"""Training FLOPs per iteration (the training of one env step), counted by ``torch.utils.flop_counter``."""

from pathlib import Path

import numpy as np
from stable_baselines3.common.logger import configure
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from torch.utils.flop_counter import FlopCounterMode

import sb3_omnet
from sb3_omnet.presets import paper_hyperparams


def _fill_with_random_transitions(model: OffPolicyAlgorithm, n: int) -> None:
    buffer = model.replay_buffer
    assert buffer is not None
    for _ in range(n):
        obs = np.array([model.observation_space.sample()])
        next_obs = np.array([model.observation_space.sample()])
        action = np.array([model.policy.scale_action(model.action_space.sample())])
        buffer.add(obs, next_obs, action, np.zeros(1), np.zeros(1), [{}])


def flops_per_iteration(model: OffPolicyAlgorithm) -> float:
    """
    FLOPs of one env step's training: ``model.train(model.gradient_steps, model.batch_size)`` on random
    transitions (matrix multiplications; elementwise operations are not counted). The model is trained by it:
    use a throw-away copy.

    :param model: an off-policy algorithm of this package or SB3's SAC
    :return: FLOPs
    """
    if model.replay_buffer is None or model.replay_buffer.size() < model.batch_size:
        _fill_with_random_transitions(model, model.batch_size)
    if not hasattr(model, "_logger"):  # a model that never learned: train() logs to a logger
        model.set_logger(configure(None, []))
    gradient_steps = int(model.gradient_steps) if int(model.gradient_steps) > 0 else 1
    with FlopCounterMode(display=False) as counter:
        model.train(gradient_steps, model.batch_size)
    return float(counter.get_total_flops())


def flops_of_saved_model(path: str | Path, algo: str) -> float:
    """:return: :func:`flops_per_iteration` of the model saved at ``path`` by algorithm ``algo``"""
    model = sb3_omnet.ALGORITHMS[algo].load(path, device="cpu")
    return flops_per_iteration(model)  # type: ignore[arg-type]


def flops_of_preset(algo: str, env_id: str) -> float:
    """:return: :func:`flops_per_iteration` of ``algo`` with the paper's hyperparameters on ``env_id``"""
    kwargs = paper_hyperparams(algo, env_id)
    klass: type[OffPolicyAlgorithm] = sb3_omnet.ALGORITHMS[algo]  # type: ignore[assignment]
    model = klass("MlpPolicy", env_id, device="cpu", buffer_size=10_000, **kwargs)
    return flops_per_iteration(model)
