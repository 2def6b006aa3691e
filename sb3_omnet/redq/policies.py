"""REDQ's networks: an ensemble of ten independent critics, evaluated in one batched pass."""

from typing import Any

from gymnasium import spaces
from stable_baselines3.common.type_aliases import Schedule

from sb3_omnet.common.policies import EnsembleSACPolicy


class REDQPolicy(EnsembleSACPolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with REDQ's ten critics."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        n_critics: int = 10,
        **kwargs: Any,
    ) -> None:
        super().__init__(observation_space, action_space, lr_schedule, n_critics=n_critics, **kwargs)


MlpPolicy = REDQPolicy
