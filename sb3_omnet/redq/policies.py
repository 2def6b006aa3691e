"""REDQ's networks: an ensemble of ten independent critics, evaluated in one batched pass."""

from typing import Any, ClassVar

from sb3_omnet.core.policies import ConfiguredEnsemblePolicy, policy_family


class REDQPolicy(ConfiguredEnsemblePolicy):
    """:class:`~sb3_omnet.core.policies.EnsembleSACPolicy` with REDQ's ten critics."""

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 10}


REDQ_POLICIES = policy_family(REDQPolicy, "REDQ")
REDQCnnPolicy, REDQMultiInputPolicy = REDQ_POLICIES.cnn, REDQ_POLICIES.multi_input

MlpPolicy = REDQPolicy
