"""
The paper's per-environment settings, in one place (the command line and the sweep grids read them).

- DroQ / Sin-DroQ dropout rates: the OMNet paper's Appendix C (tuned per environment).
- REDQ's target entropy: the REDQ reference code's default (``target_entropy='mbpo'``), per environment.
  Every other algorithm keeps SAC's ``-action_dim``.
"""

from typing import Any

PAPER_ENVS = ("Hopper-v4", "Walker2d-v4", "Ant-v4", "Humanoid-v4")

DROQ_DROPOUT = {"Hopper-v4": 0.001, "Walker2d-v4": 0.003, "Ant-v4": 0.01, "Humanoid-v4": 0.03}
SINDROQ_DROPOUT = {"Hopper-v4": 0.001, "Walker2d-v4": 0.01, "Ant-v4": 0.1, "Humanoid-v4": 0.01}
REDQ_TARGET_ENTROPY = {"Hopper-v4": -1.0, "Walker2d-v4": -3.0, "Ant-v4": -4.0, "Humanoid-v4": -2.0}


def paper_preset(algo: str, env_id: str) -> dict[str, Any]:
    """
    The per-environment hyperparameters the paper's comparison uses for ``algo`` on ``env_id``, as keyword
    arguments of the algorithm (empty where the algorithm's defaults apply).

    :param algo: a key of ``sb3_omnet.ALGORITHMS`` (``"droq"``, ``"redq"``, ...)
    :param env_id: a gymnasium environment id
    """
    if algo in ("droq", "sindroq"):
        rates = DROQ_DROPOUT if algo == "droq" else SINDROQ_DROPOUT
        return {"policy_kwargs": {"dropout": rates[env_id]}} if env_id in rates else {}
    if algo == "redq" and env_id in REDQ_TARGET_ENTROPY:
        return {"target_entropy": REDQ_TARGET_ENTROPY[env_id]}
    return {}
