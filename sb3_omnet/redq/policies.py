"""REDQ's networks: an ensemble of ten independent critics, evaluated in one batched pass."""

from typing import Any, ClassVar

from sb3_omnet.common.policies import ConfiguredEnsemblePolicy


class REDQPolicy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.common.policies.EnsembleSACPolicy` with REDQ's ten critics."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 10}


MlpPolicy = REDQPolicy
