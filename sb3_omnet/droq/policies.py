"""DroQ's networks: critics whose hidden layers are Linear -> Dropout -> LayerNorm -> ReLU."""

from typing import Any, ClassVar

from sb3_omnet.core.policies import ConfiguredEnsemblePolicy, policy_family


class DroQPolicy(ConfiguredEnsemblePolicy):
    """
    :class:`~sb3_omnet.core.policies.EnsembleSACPolicy` with DroQ's two dropout + LayerNorm critics
    (dropout 0.01 by default). Dropout stays active in the target critic and in the actor loss (training
    mode); the actor is SAC's dense actor, without dropout or LayerNorm, as in DroQ.
    """

    defaults: ClassVar[dict[str, Any]] = {"n_critics": 2, "dropout": 0.01, "layer_norm": True, "actor_layer_norm": False}


class SinDroQPolicy(ConfiguredEnsemblePolicy):
    """:class:`DroQPolicy` with ONE critic (Sin-DroQ)."""

    defaults: ClassVar[dict[str, Any]] = {**DroQPolicy.defaults, "n_critics": 1}


DROQ_POLICIES = policy_family(DroQPolicy, "DroQ")
DroQCnnPolicy, DroQMultiInputPolicy = DROQ_POLICIES.cnn, DROQ_POLICIES.multi_input

SIN_DROQ_POLICIES = policy_family(SinDroQPolicy, "SinDroQ")
SinDroQCnnPolicy, SinDroQMultiInputPolicy = SIN_DROQ_POLICIES.cnn, SIN_DROQ_POLICIES.multi_input

MlpPolicy = DroQPolicy
