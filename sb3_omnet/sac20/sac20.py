"""SAC-20 and Sin-SAC: SAC at replay ratio 20 with policy delay 20, with two critics or one."""

from typing import Any, ClassVar

from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv

from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.sac20.policies import SAC20_POLICIES, SIN_SAC_POLICIES, SAC20Policy


class SAC20(EnsembleSAC):
    """
    SAC with replay ratio 20 and policy delay 20 (the paper's SAC-20): every critic is trained at every
    gradient step, the TD target is the min over all critics, and the actor maximises the MEAN of the
    critics, as the OMNet paper's Appendix A writes SAC's actor loss (SB3's stock SAC uses the min;
    pass ``actor_q_reduction="min"`` for that).

    :param policy: ``"MlpPolicy"`` (two critics) or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = SAC20_POLICIES.aliases()

    def __init__(self, policy: str | type[SAC20Policy], env: GymEnv | str, **kwargs: Any) -> None:
        kwargs.setdefault("n_updated_members", None)
        kwargs.setdefault("n_target_members", None)
        kwargs.setdefault("actor_q_reduction", "mean")
        super().__init__(policy, env, **kwargs)


class SinSAC(SAC20):
    """
    Sin-SAC: SAC-20 with ONE critic, which both the TD target and the actor use.

    :param policy: ``"MlpPolicy"`` (one critic) or a policy class
    :param env: the environment or its registered id
    :param kwargs: every argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = SIN_SAC_POLICIES.aliases()
    required_n_members = 1
