from sb3_omnet.sac20.policies import MlpPolicy, SAC20Policy, SinSACPolicy
from sb3_omnet.sac20.sac20 import SAC20, SinSAC

__all__ = ["SAC20", "MlpPolicy", "SAC20Policy", "SinSAC", "SinSACPolicy"]
