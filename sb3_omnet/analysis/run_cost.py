"""
A training run's cost: wall-clock minutes per 1000 env steps after the warm-up, read from its ``monitor.csv`` (SB3's
Monitor: each episode's length and its end time since the run started; evaluations and callbacks included).

    sb3-omnet run-cost runs/p30/cost_omnet_Walker2d-v4 --after 5000

The cost is measured between the first episode that ends at or after ``--after`` env steps and the last episode, so a
run's random warm-up (5000 steps in the paper presets) is left out. A resumed run appends to its monitor with a clock
started again: where the clock goes back, a new attempt begins, and each attempt is measured from its own first
episode end to its last, so the time between attempts (the run stopped, its restart and reload) is left out. The
episodes an attempt ran past its last checkpoint, which the next attempt runs again, are counted as run.
"""

import csv
from pathlib import Path

import numpy as np


def episode_ends(monitor: Path) -> list[tuple[np.ndarray, np.ndarray]]:
    """
    :return: for each attempt of ``monitor`` (a resumed run's clock starts again), the env step, counted from the
        file's first episode, and the wall-clock second of that attempt at which each of its episodes ended
    """
    with monitor.open() as file:
        rows = list(csv.DictReader(line for line in file if not line.startswith("#")))
    if not rows:
        raise ValueError(f"{monitor}: no episode")
    steps = np.cumsum([int(row["l"]) for row in rows])
    seconds = np.array([float(row["t"]) for row in rows])
    starts = np.flatnonzero(np.diff(seconds) < 0) + 1
    return list(zip(np.split(steps, starts), np.split(seconds, starts), strict=True))


def minutes_per_1000_steps(monitor: Path, after: int) -> tuple[float, int]:
    """
    :param monitor: a ``monitor.csv`` file
    :param after: env steps left out at the start (the warm-up)
    :return: wall-clock minutes per 1000 env steps after ``after``, summed over the attempts, and the env steps that
        measured it
    """
    attempts = episode_ends(monitor)
    seconds_total, measured = 0.0, 0
    for steps, seconds in attempts:
        first = int(np.searchsorted(steps, after))
        if first < len(steps) - 1:
            seconds_total += float(seconds[-1] - seconds[first])
            measured += int(steps[-1] - steps[first])
    if measured == 0:
        raise ValueError(
            f"{monitor}: fewer than two episodes end after env step {after} in any attempt (ran to {attempts[-1][0][-1]})"
        )
    return seconds_total / measured * 1000 / 60, measured
