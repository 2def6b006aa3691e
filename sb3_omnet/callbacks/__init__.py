"""
The training-time callbacks, in one room: what a run measures or records while it trains (the value bias, the maze's
positions) and the subnet actor's rollout callback. Hyperparameter files name them ``sb3_omnet.callbacks.<Name>``.
"""

from sb3_omnet.callbacks.positions import PositionRecorder
from sb3_omnet.callbacks.subnet_episodes import SubnetEpisodeCallback
from sb3_omnet.callbacks.value_bias import ValueBiasCallback

__all__ = ["PositionRecorder", "SubnetEpisodeCallback", "ValueBiasCallback"]
