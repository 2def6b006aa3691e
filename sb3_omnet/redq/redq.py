"""REDQ (Chen et al. 2021, "Randomized Ensembled Double Q-Learning"), on the shared high-replay-ratio core."""

from typing import Any, ClassVar

from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv

from sb3_omnet.core.arguments import take_aliases
from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.redq.policies import REDQ_POLICIES, REDQPolicy


class REDQ(EnsembleSAC):
    """
    REDQ: N = 10 critics all trained at every gradient step (sum of their MSE losses), TD target = min over a
    fresh random subset of M = 2 distinct critics per minibatch, actor loss on the mean of ALL N critics,
    replay ratio G = 20 and one actor update per 20 critic updates, on the last critic minibatch.

    :param policy: ``"MlpPolicy"`` (ten critics; ``policy_kwargs=dict(n_critics=N)`` changes N) or a policy class
    :param env: the environment or its registered id
    :param n_target_members: M, the size of the random subset of the TD target
    :param n_target_critics: an alias of ``n_target_members`` (this package's name for it in 0.1.0): give one of them
    :param kwargs: every other argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = REDQ_POLICIES.aliases()
    aliases: ClassVar[dict[str, str]] = {"n_target_critics": "n_target_members"}

    def __init__(
        self,
        policy: str | type[REDQPolicy],
        env: GymEnv | str,
        n_target_members: int = 2,
        n_target_critics: int | None = None,
        **kwargs: Any,
    ) -> None:
        kwargs.setdefault("n_updated_members", None)
        kwargs.setdefault("actor_q_reduction", "mean")
        given = {"n_target_members": n_target_members, "n_target_critics": n_target_critics}
        members = take_aliases("REDQ", self.aliases, given, {"n_target_members": 2})
        super().__init__(policy, env, n_target_members=members["n_target_members"], **kwargs)
