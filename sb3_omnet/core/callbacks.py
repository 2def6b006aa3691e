"""
:func:`callback_list`, what ``learn(callback=...)`` accepts as a list. ``SubnetEpisodeCallback`` moved to
:mod:`sb3_omnet.callbacks.subnet_episodes` (issue 72: the training-time callbacks in one room); its old name here
forwards to it, with a DeprecationWarning.
"""

from stable_baselines3.common.callbacks import BaseCallback, ConvertCallback
from stable_baselines3.common.type_aliases import MaybeCallback

from sb3_omnet.common._moved import forward

__getattr__ = forward(__name__, "sb3_omnet.callbacks.subnet_episodes")


def callback_list(callback: MaybeCallback) -> list[BaseCallback]:
    """:return: what ``learn(callback=...)`` accepts (a callback, a function, a list of them, or ``None``) as a list"""
    callbacks = callback if isinstance(callback, list) else [] if callback is None else [callback]
    return [c if isinstance(c, BaseCallback) else ConvertCallback(c) for c in callbacks]
