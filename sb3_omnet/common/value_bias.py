"""Moved to :mod:`sb3_omnet.callbacks.value_bias` in 0.2.0; this old name forwards to it, with a DeprecationWarning."""

from sb3_omnet.common._moved import forward

__getattr__ = forward(__name__, "sb3_omnet.callbacks.value_bias")
