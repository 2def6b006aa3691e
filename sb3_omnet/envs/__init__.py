"""Environments of the paper, registered with gymnasium on ``import sb3_omnet``."""

import gymnasium as gym

from sb3_omnet.envs.maze import PointMaze2D

if "PointMaze2D-v0" not in gym.registry:
    gym.register("PointMaze2D-v0", entry_point="sb3_omnet.envs.maze:PointMaze2D", max_episode_steps=50)

__all__ = ["PointMaze2D"]
