"""The algorithms by name: what the command line, the sweeps and the analyses look up (``--algo omnet``)."""

from sb3_contrib import TQC, CrossQ
from stable_baselines3 import SAC
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_omnet.droq import DroQ, SinDroQ
from sb3_omnet.omnet import OMNetSAC
from sb3_omnet.redq import REDQ
from sb3_omnet.sac20 import SAC20, SinSAC
from sb3_omnet.srsac import SRSAC, SRSinSAC

#: every algorithm of the paper's comparison; ``SAC`` is Stable-Baselines3's own (replay ratio 1)
PAPER_ALGORITHMS: dict[str, type[BaseAlgorithm]] = {
    "omnet": OMNetSAC,
    "sac": SAC,
    "sac20": SAC20,
    "redq": REDQ,
    "droq": DroQ,
    "srsac": SRSAC,
    "sinsac": SinSAC,
    "sindroq": SinDroQ,
    "srsinsac": SRSinSAC,
}
#: the sb3-contrib baselines users compare with today, re-exported as SAC is, with their own papers' settings
CONTRIB_ALGORITHMS: dict[str, type[BaseAlgorithm]] = {"crossq": CrossQ, "tqc": TQC}
#: every algorithm the command line, the sweeps and the analyses know
ALGORITHMS: dict[str, type[BaseAlgorithm]] = {**PAPER_ALGORITHMS, **CONTRIB_ALGORITHMS}
