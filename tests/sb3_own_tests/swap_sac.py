# Swap SB3's SAC for one of sb3-omnet's algorithms (SWAP_ALGO), before the test modules import it. Our classes default
# to the paper's 5000-step warm-up; the swapped class keeps SB3's SAC default (learning_starts=100) where a test does
# not pass one, as a user moving from SAC would.
import os

import stable_baselines3
import stable_baselines3.sac

import sb3_omnet

BASE = sb3_omnet.ALGORITHMS[os.environ.get("SWAP_ALGO", "omnet")]


class Swapped(BASE):  # type: ignore[misc, valid-type]
    def __init__(self, *args, learning_starts: int = 100, **kwargs):
        super().__init__(*args, learning_starts=learning_starts, **kwargs)


Swapped.__name__ = Swapped.__qualname__ = BASE.__name__
stable_baselines3.SAC = Swapped  # type: ignore[misc]
stable_baselines3.sac.SAC = Swapped  # type: ignore[misc]
