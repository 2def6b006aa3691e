"""
sb3-omnet: OMNet ("One is More") and its high-replay-ratio baselines as Stable-Baselines3 algorithms. This face hands
on the public names; the algorithms by name live in :mod:`sb3_omnet.registry`.
"""

from importlib.metadata import PackageNotFoundError, version

from sb3_contrib import TQC, CrossQ
from stable_baselines3 import SAC

from sb3_omnet.callbacks import SubnetEpisodeCallback
from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.droq import DroQ, SinDroQ
from sb3_omnet.envs import PointMaze2D
from sb3_omnet.omnet import OMNetSAC, OMNetSACPolicy
from sb3_omnet.redq import REDQ
from sb3_omnet.registry import ALGORITHMS, CONTRIB_ALGORITHMS, PAPER_ALGORITHMS
from sb3_omnet.sac20 import SAC20, SinSAC
from sb3_omnet.srsac import SRSAC, SRSinSAC

try:
    __version__ = version("sb3-omnet")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

__all__ = [
    "ALGORITHMS",
    "CONTRIB_ALGORITHMS",
    "PAPER_ALGORITHMS",
    "REDQ",
    "SAC",
    "SAC20",
    "SRSAC",
    "TQC",
    "CrossQ",
    "DroQ",
    "EnsembleSAC",
    "OMNetSAC",
    "OMNetSACPolicy",
    "PointMaze2D",
    "SRSinSAC",
    "SinDroQ",
    "SinSAC",
    "SubnetEpisodeCallback",
    "__version__",
]
