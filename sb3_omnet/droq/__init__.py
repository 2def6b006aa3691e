from sb3_omnet.droq.droq import DroQ, SinDroQ
from sb3_omnet.droq.policies import DroQPolicy, MlpPolicy, SinDroQPolicy

__all__ = ["DroQ", "DroQPolicy", "MlpPolicy", "SinDroQ", "SinDroQPolicy"]
