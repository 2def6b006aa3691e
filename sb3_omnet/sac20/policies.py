"""SAC-20's networks: two independent critics (stacked weights, one batched pass) and a dense actor."""

from typing import Any, ClassVar

from sb3_omnet.core.policies import ConfiguredEnsemblePolicy, policy_family


class SAC20Policy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.core.policies.EnsembleSACPolicy` with two critics (SAC's clipped double Q)."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 2}


class SinSACPolicy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.core.policies.EnsembleSACPolicy` with ONE critic (Sin-SAC, SR-Sin-SAC)."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 1}


SAC20_POLICIES = policy_family(SAC20Policy, "SAC20")
SAC20CnnPolicy, SAC20MultiInputPolicy = SAC20_POLICIES.cnn, SAC20_POLICIES.multi_input

SIN_SAC_POLICIES = policy_family(SinSACPolicy, "SinSAC")
SinSACCnnPolicy, SinSACMultiInputPolicy = SIN_SAC_POLICIES.cnn, SIN_SAC_POLICIES.multi_input

MlpPolicy = SAC20Policy
