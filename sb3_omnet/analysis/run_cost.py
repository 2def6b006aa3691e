"""
A training run's cost: wall-clock minutes per 1000 env steps after the warm-up, read from its ``monitor.csv`` (SB3's
Monitor: each episode's length and its end time since the run started; evaluations and callbacks included).

    sb3-omnet run-cost runs/p30/cost_omnet_Walker2d-v4 --after 5000

The cost is measured between the first episode that ends at or after ``--after`` env steps and the last episode, so a
run's random warm-up (5000 steps in the paper presets) is left out. A resumed run's monitor starts its clock again: one
attempt per file is read, and a file whose clock goes back is refused.
"""

import csv
from pathlib import Path

import numpy as np


def episode_ends(monitor: Path) -> tuple[np.ndarray, np.ndarray]:
    """:return: the env step and the wall-clock second at which each episode of ``monitor`` ended"""
    with monitor.open() as file:
        rows = list(csv.DictReader(line for line in file if not line.startswith("#")))
    if not rows:
        raise ValueError(f"{monitor}: no episode")
    steps = np.cumsum([int(row["l"]) for row in rows])
    seconds = np.array([float(row["t"]) for row in rows])
    if np.any(np.diff(seconds) < 0):
        raise ValueError(f"{monitor}: its clock goes back (a resumed run's attempts in one file)")
    return steps, seconds


def minutes_per_1000_steps(monitor: Path, after: int) -> tuple[float, int]:
    """
    :param monitor: a ``monitor.csv`` file
    :param after: env steps left out at the start (the warm-up)
    :return: wall-clock minutes per 1000 env steps after ``after``, and the env steps that measured it
    """
    steps, seconds = episode_ends(monitor)
    first = int(np.searchsorted(steps, after))
    if first >= len(steps) - 1:
        raise ValueError(f"{monitor}: fewer than two episodes end after env step {after} (ran to {steps[-1]})")
    measured = int(steps[-1] - steps[first])
    return float((seconds[-1] - seconds[first]) / measured * 1000 / 60), measured
