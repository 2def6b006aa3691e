"""
The maze's position recorder (the paper's Section 4.2, Figures 5-6): :class:`PositionRecorder` writes every position a
training run reaches to ``positions.npz`` in the run folder, which :mod:`sb3_omnet.analysis.visitation` reads.
"""

from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from sb3_omnet.common.checkpoints import atomic_write
from sb3_omnet.common.validation import check_int

POSITIONS_FILE = "positions.npz"


class PositionRecorder(BaseCallback):
    """
    Record the observation each env step reaches (the terminal observation when an episode ends), with the env
    step it belongs to, and save them to ``<log_path>/positions.npz`` (keys ``positions`` (T, n_envs, obs_dim),
    ``timesteps`` (T,), ``learning_starts``). On the maze the observation is the position. Saved atomically every
    ``save_freq`` steps and at the end of training; a resumed run continues the file.

    :param log_path: folder of the file; ``None``: the run folder when run by ``sb3-omnet train``, else the logger's
    :param save_freq: env steps between saves
    :param verbose: verbosity level
    """

    def __init__(self, log_path: str | None = None, save_freq: int = 1000, verbose: int = 0) -> None:
        super().__init__(verbose)
        check_int("save_freq", save_freq)
        self.log_path, self.save_freq = log_path, save_freq
        self.positions: list[np.ndarray] = []
        self.timesteps: list[int] = []

    @property
    def path(self) -> Path:
        folder = self.log_path or self.logger.get_dir()
        if folder is None:
            raise ValueError("PositionRecorder needs a log_path (the logger has no folder)")
        return Path(folder) / POSITIONS_FILE

    def _on_training_start(self) -> None:
        self.positions, self.timesteps = [], []
        if self.num_timesteps > 0 and self.path.is_file():  # a resumed run: keep what the earlier process saw
            with np.load(self.path) as data:
                keep = data["timesteps"] <= self.num_timesteps
                self.positions = list(data["positions"][keep])
                self.timesteps = [int(t) for t in data["timesteps"][keep]]

    def _on_step(self) -> bool:
        reached = np.array(self.locals["new_obs"], dtype=np.float32, copy=True)
        for env in np.flatnonzero(self.locals["dones"]):
            reached[env] = self.locals["infos"][env]["terminal_observation"]
        self.positions.append(reached.reshape(reached.shape[0], -1))
        self.timesteps.append(self.num_timesteps)
        if self.n_calls % self.save_freq == 0:
            self.save()
        return True

    def _on_training_end(self) -> None:
        self.save()

    def save(self) -> None:
        """Write everything recorded so far."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {
            "positions": np.array(self.positions, dtype=np.float32),
            "timesteps": np.array(self.timesteps, dtype=np.int64),
            "learning_starts": np.int64(self.model.learning_starts),  # type: ignore[attr-defined]
        }

        def write(tmp: str) -> None:
            with open(tmp, "wb") as file:
                np.savez(file, **arrays)

        atomic_write(write, self.path)
