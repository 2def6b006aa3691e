"""DroQ and Sin-DroQ (Hiraoka et al. 2022, "Dropout Q-Functions for Doubly Efficient RL")."""

from typing import Any, ClassVar

from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv

from sb3_omnet.droq.policies import DROQ_POLICIES, SIN_DROQ_POLICIES
from sb3_omnet.sac20.policies import SAC20Policy
from sb3_omnet.sac20.sac20 import SAC20


class DroQ(SAC20):
    """
    DroQ: SAC-20 (replay ratio 20, one actor + entropy update per 20 critic updates) with two critics whose
    hidden layers are Linear -> Dropout -> LayerNorm -> ReLU. Dropout is active in the TD target (the target
    critic runs in training mode) and in the actor loss, which uses the MEAN of the two critics. The dropout rate is a policy
    kwarg (``policy_kwargs=dict(dropout=0.01)``, DroQ's default); the paper's per-environment rates are in
    ``sb3_omnet/hyperparams/droq.yml``. As in DroQ's reference code (``code/agent.py``, ``learn``), the actor and
    entropy update runs after the critic updates, on a minibatch of its own (``actor_update="after_critic"``;
    ``"with_critic"`` gives REDQ's order, which DroQ's REDQ-codebase variant keeps).

    :param policy: ``"MlpPolicy"`` or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = DROQ_POLICIES.aliases()

    def __init__(self, policy: str | type[SAC20Policy], env: GymEnv | str, **kwargs: Any) -> None:
        kwargs.setdefault("actor_update", "after_critic")
        super().__init__(policy, env, **kwargs)


class SinDroQ(DroQ):
    """
    Sin-DroQ: DroQ with ONE dropout critic, the single-network version proposed in the DroQ paper.

    :param policy: ``"MlpPolicy"`` or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = SIN_DROQ_POLICIES.aliases()
    required_n_members = 1
