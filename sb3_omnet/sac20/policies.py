"""SAC-20's networks: two independent critics (stacked weights, one batched pass) and a dense actor."""

from typing import Any, ClassVar

from sb3_omnet.common.policies import ConfiguredEnsemblePolicy


class SAC20Policy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with two critics (SAC's clipped double Q)."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 2}


class SinSACPolicy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with ONE critic (Sin-SAC, SR-Sin-SAC)."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 1}


MlpPolicy = SAC20Policy
