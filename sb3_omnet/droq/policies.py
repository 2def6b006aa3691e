"""DroQ's networks: critics whose hidden layers are Linear -> Dropout -> LayerNorm -> ReLU."""

from typing import Any

from gymnasium import spaces
from stable_baselines3.common.type_aliases import Schedule

from sb3_omnet.common.policies import EnsembleSACPolicy


class DroQPolicy(EnsembleSACPolicy):
    """
    :class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with DroQ's two dropout + LayerNorm critics.
    Dropout stays active in the target critic and in the actor loss (training mode); the actor is SAC's
    dense actor, without dropout or LayerNorm, as in DroQ.
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        n_critics: int = 2,
        dropout: float = 0.01,
        layer_norm: bool = True,
        actor_layer_norm: bool | None = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            n_critics=n_critics,
            dropout=dropout,
            layer_norm=layer_norm,
            actor_layer_norm=actor_layer_norm,
            **kwargs,
        )


class SinDroQPolicy(DroQPolicy):
    """:class:`DroQPolicy` with ONE critic (Sin-DroQ)."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        n_critics: int = 1,
        **kwargs: Any,
    ) -> None:
        super().__init__(observation_space, action_space, lr_schedule, n_critics=n_critics, **kwargs)


MlpPolicy = DroQPolicy
