"""The paper's 2-D maze (Appendix B): a point in the unit square, a sparse goal, walls that block the straight path."""

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

START = (0.5, 0.5)
GOAL = (5 / 6, 5 / 6)
GOAL_RADIUS = 0.1
MAX_STEP = 0.2
GOAL_REWARD = 100.0

# walls as segments ((x1, y1), (x2, y2)): the perimeter, and a three-sided enclosure around the start whose open
# side (x = 1/3) faces away from the goal, so the agent must leave to the left and go around over the top
PERIMETER = (((0, 0), (1, 0)), ((1, 0), (1, 1)), ((1, 1), (0, 1)), ((0, 1), (0, 0)))
INNER_WALLS = (
    ((1 / 3, 2 / 3), (2 / 3, 2 / 3)),  # top
    ((2 / 3, 1 / 3), (2 / 3, 2 / 3)),  # right, between the start and the goal
    ((1 / 3, 1 / 3), (2 / 3, 1 / 3)),  # bottom
)
WALLS = np.array(PERIMETER + INNER_WALLS, dtype=np.float64)  # (n_walls, 2 points, 2 coordinates)
# a blocked move stops this far (in units of the move) before the wall, so the point stays on its side
_BACKOFF = 1e-6


def first_wall_hit(position: np.ndarray, move: np.ndarray, walls: np.ndarray = WALLS) -> float:
    """
    :param position: start of the move, shape ``(2,)``
    :param move: displacement, shape ``(2,)``
    :param walls: wall segments, shape ``(n, 2, 2)``
    :return: the fraction ``t`` in [0, 1] of the move at which it first touches a wall (1.0 when it touches none)
    """
    a, b = walls[:, 0], walls[:, 1]
    edge = b - a
    denominator = move[0] * edge[:, 1] - move[1] * edge[:, 0]
    offset = a - position
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (offset[:, 0] * edge[:, 1] - offset[:, 1] * edge[:, 0]) / denominator  # along the move
        u = (offset[:, 0] * move[1] - offset[:, 1] * move[0]) / denominator  # along the wall
    hits = (denominator != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    return float(t[hits].min()) if hits.any() else 1.0


class PointMaze2D(gym.Env):
    """
    The OMNet paper's maze: a 1 x 1 square, start at (1/2, 1/2), goal at (5/6, 5/6). Actions are 2-D moves in
    [-0.2, 0.2] per dimension; a move into a wall stops at the wall (segment intersection, so no move passes
    through a wall, even one that would cross it end to end). Reaching within 0.1 of the goal ends the episode
    (terminated) with reward +100; every other step gives 0. Registered as ``PointMaze2D-v0`` with a 50-step
    limit (truncation, not failure-as-terminal). The observation is the position.

    :param render_mode: ``"rgb_array"`` for a small top-down picture, or ``None``
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012 (gymnasium's convention)

    def __init__(self, render_mode: str | None = None) -> None:
        self.observation_space = spaces.Box(0.0, 1.0, (2,), np.float32)
        self.action_space = spaces.Box(-MAX_STEP, MAX_STEP, (2,), np.float32)
        self.render_mode = render_mode
        self.position = np.array(START, dtype=np.float64)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.position = np.array(START, dtype=np.float64)
        return self.position.astype(np.float32), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        move = np.clip(np.asarray(action, dtype=np.float64), -MAX_STEP, MAX_STEP)
        t = first_wall_hit(self.position, move)
        blocked = t < 1.0
        if blocked:
            t = max(t - _BACKOFF, 0.0)
        self.position = np.clip(self.position + t * move, 0.0, 1.0)
        reached = bool(np.linalg.norm(self.position - np.array(GOAL)) < GOAL_RADIUS)
        return self.position.astype(np.float32), GOAL_REWARD if reached else 0.0, reached, False, {"blocked": blocked}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        size = 120
        image = np.full((size, size, 3), 255, dtype=np.uint8)
        for (x1, y1), (x2, y2) in WALLS:
            for s in np.linspace(0, 1, size):
                x, y = x1 + s * (x2 - x1), y1 + s * (y2 - y1)
                image[min(int((1 - y) * (size - 1)), size - 1), min(int(x * (size - 1)), size - 1)] = 0
        for position, colour in ((GOAL, (255, 140, 0)), (self.position, (200, 0, 0))):
            row, col = int((1 - position[1]) * (size - 1)), int(position[0] * (size - 1))
            image[max(row - 2, 0) : row + 3, max(col - 2, 0) : col + 3] = colour
        return image
