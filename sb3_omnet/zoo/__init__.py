"""
rl_zoo3 integration: this package's algorithms in rl_zoo3's tables (:mod:`.algos`), its ``ExperimentManager``
(:mod:`.exp_manager`), rl_zoo3's scripts run with both and checked first (:mod:`.scripts`: what ``sb3-omnet train``,
``enjoy``, ``record-video`` and a sweep's trials run) and its Hugging Face Hub commands (:mod:`.hub`).
"""

from sb3_omnet.zoo.algos import accepted_hyperparameters, convert_params, register
from sb3_omnet.zoo.exp_manager import OMNetExperimentManager, UsageError

__all__ = ["OMNetExperimentManager", "UsageError", "accepted_hyperparameters", "convert_params", "register"]
