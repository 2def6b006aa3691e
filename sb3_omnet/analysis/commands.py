"""Moved to :mod:`sb3_omnet.cli.analysis` in 0.2.0; this old name forwards to it (a DeprecationWarning; removed in 0.3.0)."""

from sb3_omnet.common._moved import forward

__getattr__ = forward(__name__, "sb3_omnet.cli.analysis")
