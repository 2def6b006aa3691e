"""DroQ and Sin-DroQ (Hiraoka et al. 2022, "Dropout Q-Functions for Doubly Efficient RL")."""

from typing import ClassVar

from stable_baselines3.common.policies import BasePolicy

from sb3_omnet.droq.policies import DroQPolicy, SinDroQPolicy
from sb3_omnet.sac20.sac20 import SAC20


class DroQ(SAC20):
    """
    DroQ: SAC-20 (replay ratio 20, one actor + entropy update per 20 critic updates) with two critics whose
    hidden layers are Linear -> Dropout -> LayerNorm -> ReLU. Dropout is active in the TD target (the target
    critic runs in training mode) and in the actor loss, which uses the MEAN of the two critics. The dropout rate is a policy
    kwarg (``policy_kwargs=dict(dropout=0.01)``, DroQ's default); the paper's per-environment rates are in
    ``sb3_omnet/hyperparams/droq.yml``.

    :param policy: ``"MlpPolicy"`` or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.common.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": DroQPolicy}


class SinDroQ(DroQ):
    """
    Sin-DroQ: DroQ with ONE dropout critic, the single-network version proposed in the DroQ paper.

    :param policy: ``"MlpPolicy"`` or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.common.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": SinDroQPolicy}
    required_n_critics = 1
