"""sb3-omnet: OMNet ("One is More") and its high-replay-ratio baselines as Stable-Baselines3 algorithms."""

from importlib.metadata import PackageNotFoundError, version

from sb3_omnet.common.callbacks import SubnetEpisodeCallback
from sb3_omnet.common.ensemble_sac import EnsembleSAC
from sb3_omnet.omnet import OMNetSAC, OMNetSACPolicy

try:
    __version__ = version("sb3-omnet")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

__all__ = ["EnsembleSAC", "OMNetSAC", "OMNetSACPolicy", "SubnetEpisodeCallback", "__version__"]
