from sb3_omnet.omnet.omnet_sac import OMNetSAC
from sb3_omnet.omnet.policies import MlpPolicy, OMNetSACPolicy

__all__ = ["MlpPolicy", "OMNetSAC", "OMNetSACPolicy"]
