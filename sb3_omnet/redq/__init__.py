from sb3_omnet.redq.policies import MlpPolicy, REDQPolicy
from sb3_omnet.redq.redq import REDQ

__all__ = ["REDQ", "MlpPolicy", "REDQPolicy"]
