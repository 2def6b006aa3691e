"""
This package's algorithms in rl_zoo3's tables (rl_zoo3's ``utils.ALGOS`` and its Optuna samplers and converters), and
the hyperparameter keys each accepts from a file or ``-params``.
"""

from typing import Any

import optuna
from rl_zoo3 import hyperparams_opt
from rl_zoo3 import utils as zoo_utils

from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.core.resume import hyperparameter_names
from sb3_omnet.presets import ZOO_KEYS
from sb3_omnet.registry import ALGORITHMS

#: the net_arch names the samplers draw from (rl_zoo3's converter maps them to layer sizes)
NET_ARCHS = ("small", "medium", "big")
#: sampled values that are policy kwargs of ours, moved there after rl_zoo3's conversion
POLICY_KWARGS = ("sparsity", "subnets", "dropout")


def convert_params(sampled: dict[str, Any]) -> dict[str, Any]:
    """
    Turn an Optuna trial's raw values into constructor arguments: rl_zoo3's off-policy converter (gamma, batch-size
    power, net_arch by name), then this package's policy kwargs (OMNet's sparsity and subnets, DroQ's dropout).
    """
    ours = {key: sampled[key] for key in POLICY_KWARGS if key in sampled}
    params = hyperparams_opt.convert_offpolicy_params({k: v for k, v in sampled.items() if k not in ours})
    params["policy_kwargs"].update(ours)
    return params


def sample_sac_family_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Optuna sampler of the SAC parameters shared by every algorithm here (replay ratio and delay stay as configured)."""
    return convert_params(_sample_common(trial))


def sample_omnet_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Optuna sampler of OMNet: sparsity and number of subnets, plus the usual SAC parameters."""
    raw = _sample_common(trial)
    raw["sparsity"] = trial.suggest_float("sparsity", 0.1, 0.9)
    raw["subnets"] = trial.suggest_int("subnets", 2, 10)
    return convert_params(raw)


def sample_droq_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Optuna sampler of DroQ: the dropout rate (the paper's range), plus the usual SAC parameters."""
    raw = _sample_common(trial)
    raw["dropout"] = trial.suggest_float("dropout", 0.001, 0.1, log=True)
    return convert_params(raw)


def _sample_common(trial: optuna.Trial) -> dict[str, Any]:
    return {
        "one_minus_gamma": trial.suggest_float("one_minus_gamma", 0.001, 0.03, log=True),
        "batch_size_pow": trial.suggest_int("batch_size_pow", 7, 9),
        "learning_rate": trial.suggest_float("learning_rate", 1e-4, 1e-3, log=True),
        "tau": trial.suggest_float("tau", 0.002, 0.02, log=True),
        "net_arch": trial.suggest_categorical("net_arch", list(NET_ARCHS)),
    }


def register() -> None:
    """Add this package's algorithms and samplers to rl_zoo3's tables (idempotent)."""
    zoo_utils.ALGOS.update(ALGORITHMS)
    for name, algorithm in ALGORITHMS.items():
        if not issubclass(algorithm, EnsembleSAC):
            continue  # SB3's SAC, CrossQ, TQC: rl_zoo3's own samplers
        sampler = {"omnet": sample_omnet_params, "droq": sample_droq_params, "sindroq": sample_droq_params}.get(
            name, sample_sac_family_params
        )
        hyperparams_opt.HYPERPARAMS_SAMPLER[name] = sampler
        hyperparams_opt.HYPERPARAMS_CONVERTER[name] = convert_params  # type: ignore[assignment]


def accepted_hyperparameters(algo: str) -> set[str]:
    """Every hyperparameter key a file or ``-params`` may give ``algo``: its constructor arguments and rl_zoo3's keys."""
    names = set(ZOO_KEYS) | hyperparameter_names(ALGORITHMS[algo]) | {"policy"}
    return names - {"tensorboard_log", "seed", "verbose", "device"}
