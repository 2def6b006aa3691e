"""Moved to :mod:`sb3_omnet.callbacks.value_bias` in 0.2.0 (issue 72: the training-time callbacks in one room); this
old name forwards to it, with a DeprecationWarning."""

from sb3_omnet.common._moved import forward

__getattr__ = forward(__name__, "sb3_omnet.callbacks.value_bias")
