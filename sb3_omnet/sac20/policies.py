"""SAC-20's networks: two independent critics (stacked weights, one batched pass) and a dense actor."""

from typing import Any

from gymnasium import spaces
from stable_baselines3.common.type_aliases import Schedule

from sb3_omnet.common.policies import EnsembleSACPolicy


class SAC20Policy(EnsembleSACPolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with two critics (SAC's clipped double Q)."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        n_critics: int = 2,
        **kwargs: Any,
    ) -> None:
        super().__init__(observation_space, action_space, lr_schedule, n_critics=n_critics, **kwargs)


class SinSACPolicy(EnsembleSACPolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with ONE critic (Sin-SAC, SR-Sin-SAC)."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        n_critics: int = 1,
        **kwargs: Any,
    ) -> None:
        super().__init__(observation_space, action_space, lr_schedule, n_critics=n_critics, **kwargs)


MlpPolicy = SAC20Policy
