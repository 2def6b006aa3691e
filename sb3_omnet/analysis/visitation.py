"""
Diversity of exploration (the paper's Section 4.2, Figures 5-6): where an agent goes in its first K env steps
after the warm-up. :class:`~sb3_omnet.callbacks.positions.PositionRecorder` writes every position a training run
reaches to ``positions.npz`` in the run folder; :func:`visitation_counts` and :func:`visited_fraction` turn them into
a grid map and one number. ``sb3_omnet.analysis.visitation.PositionRecorder``, its name before issue 72, forwards to
it with a DeprecationWarning.
"""

from pathlib import Path

import numpy as np

from sb3_omnet.callbacks.positions import POSITIONS_FILE
from sb3_omnet.common._moved import forward

__getattr__ = forward(__name__, "sb3_omnet.callbacks.positions")  # PositionRecorder, with a DeprecationWarning


def load_positions(run: str | Path, first_steps: int) -> np.ndarray:
    """
    :param run: a run folder holding ``positions.npz`` (or the file itself)
    :param first_steps: how many env steps after the warm-up to keep
    :return: the positions reached in the first ``first_steps`` env steps after the warm-up, shape (n, obs_dim)
    """
    path = Path(run)
    path = path / POSITIONS_FILE if path.is_dir() else path
    with np.load(path) as data:
        steps, positions, warmup = data["timesteps"], data["positions"], int(data["learning_starts"])
    if steps.size == 0 or steps.max() < warmup + first_steps:
        recorded = int(steps.max()) if steps.size else 0
        raise ValueError(
            f"{path}: holds {recorded} env steps, fewer than the warm-up ({warmup}) plus the {first_steps} asked for"
        )
    keep = (steps > warmup) & (steps <= warmup + first_steps)
    return positions[keep].reshape(-1, positions.shape[-1])


def visitation_counts(positions: np.ndarray, bins: int = 30, bounds: tuple[float, float] = (0.0, 1.0)) -> np.ndarray:
    """
    :param positions: 2-D positions, shape (n, 2)
    :param bins: cells per side
    :param bounds: the square's low and high coordinate
    :return: visits per cell, shape (bins, bins), indexed ``[x cell, y cell]``
    """
    if positions.ndim != 2 or positions.shape[1] != 2:
        raise ValueError(f"positions must have shape (n, 2), got {positions.shape}")
    edges = np.linspace(bounds[0], bounds[1], bins + 1)
    counts, _, _ = np.histogram2d(positions[:, 0], positions[:, 1], bins=(edges, edges))
    return counts


def visited_fraction(counts: np.ndarray) -> float:
    """:return: the fraction of the grid's cells visited at least once"""
    return float((counts > 0).mean())
