"""SR-SAC and SR-Sin-SAC (D'Oro et al. 2022, "Sample-Efficient RL by Breaking the Replay Ratio Barrier")."""

from typing import Any, ClassVar

from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv

from sb3_omnet.common.validation import check_int
from sb3_omnet.sac20.policies import SAC20_POLICIES, SIN_SAC_POLICIES, SAC20Policy
from sb3_omnet.sac20.sac20 import SAC20


class SRSAC(SAC20):
    """
    SR-SAC: SAC-20 with a full reset every ``reset_interval`` env steps: actor, critics, target critics and the
    entropy coefficient are re-initialised and every optimizer state is dropped; the replay buffer is kept.
    The reset happens right after the env step that reaches a multiple of ``reset_interval``, before that
    step's updates.

    :param policy: ``"MlpPolicy"`` (two critics) or a policy class
    :param env: the environment or its registered id
    :param reset_interval: env steps between resets (the OMNet paper: 100_000)
    :param kwargs: every argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = SAC20_POLICIES.aliases()
    resets_networks = True

    def __init__(
        self, policy: str | type[SAC20Policy], env: GymEnv | str, reset_interval: int = 100_000, **kwargs: Any
    ) -> None:
        check_int("reset_interval", reset_interval, why="(env steps between resets)")
        self.reset_interval = reset_interval
        self.n_resets = 0
        super().__init__(policy, env, **kwargs)

    def _on_step(self) -> None:
        super()._on_step()
        if self.num_timesteps // self.reset_interval > self.n_resets:
            self.reset_networks()
            self.n_resets += 1
            self.logger.record("train/n_resets", self.n_resets)


class SRSinSAC(SRSAC):
    """
    SR-Sin-SAC: SR-SAC with ONE critic.

    :param policy: ``"MlpPolicy"`` (one critic) or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`SRSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = SIN_SAC_POLICIES.aliases()
    required_n_members = 1
