from sb3_omnet.srsac.srsac import SRSAC, SRSinSAC

__all__ = ["SRSAC", "SRSinSAC"]
