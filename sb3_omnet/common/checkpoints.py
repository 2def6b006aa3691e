"""Checkpoints that a crash cannot corrupt: model, masks, optimizer states and replay buffer, written atomically."""

import json
import os
import re
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import CheckpointCallback

from sb3_omnet.common.rng import capture_rng_states, env_rng_states


def atomic_write(write: Callable[[str], None], path: str | Path) -> None:
    """
    Write ``path`` through a temporary file and an atomic rename, so that a process killed at any moment
    leaves either the previous file or the complete new one, never a half-written file.

    :param write: writes a complete file at the path it is given
    :param path: the final path
    """
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    write(str(tmp))
    with open(tmp, "rb") as file:
        os.fsync(file.fileno())
    os.replace(tmp, path)
    directory = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(directory)
    finally:
        os.close(directory)


class CheckpointError(ValueError):
    """A model or replay-buffer file that cannot be loaded: truncated, corrupt, or saved by another algorithm."""


def check_model_file(path: str | Path, required_keys: tuple[str, ...] = ()) -> None:
    """
    Raise :class:`CheckpointError`, naming the file and what is wrong, unless ``path`` is a complete SB3 model zip
    whose saved attributes include ``required_keys``.

    :param path: a model file (``.zip`` may be left out, as SB3 allows)
    :param required_keys: attributes the algorithm that loads it must find (e.g. ``policy_delay``)
    """
    path = Path(path)
    if not path.exists() and path.with_suffix(".zip").exists():
        path = path.with_suffix(".zip")
    if not path.is_file():
        raise CheckpointError(f"{path}: no such model file")
    if not zipfile.is_zipfile(path):
        raise CheckpointError(f"{path}: not a model checkpoint (not a zip archive: truncated or another kind of file)")
    try:
        with zipfile.ZipFile(path) as archive:
            broken = archive.testzip()
            if broken is not None:
                raise CheckpointError(f"{path}: corrupt checkpoint (member {broken!r} fails its CRC check)")
            names = set(archive.namelist())
            missing = {"data", "policy.pth"} - names
            if missing:
                raise CheckpointError(f"{path}: incomplete checkpoint (missing {', '.join(sorted(missing))})")
            data = json.loads(archive.read("data"))
    except (zipfile.BadZipFile, json.JSONDecodeError, OSError, EOFError) as error:
        raise CheckpointError(f"{path}: corrupt checkpoint ({error})") from None
    absent = [key for key in required_keys if key not in data]
    if absent:
        module = data.get("policy_class", {}).get("__module__", "unknown")
        raise CheckpointError(
            f"{path}: saved by another algorithm (its policy comes from {module}; it has no {', '.join(absent)})"
        )


_CHECKPOINT = re.compile(r"^(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip$")


def replay_buffer_of(model_path: str | Path) -> Path | None:
    """
    :param model_path: a model zip: a checkpoint ``<prefix>_<N>_steps.zip`` or a final model
    :return: the replay buffer saved with it (``<prefix>_replay_buffer_<N>_steps.pkl``, else
        ``replay_buffer.pkl`` beside it), or ``None`` when there is none
    """
    path = Path(model_path)
    match = _CHECKPOINT.match(path.name)
    candidates = [path.parent / "replay_buffer.pkl"]
    if match:
        candidates.insert(0, path.parent / f"{match['prefix']}_replay_buffer_{match['steps']}_steps.pkl")
    return next((c for c in candidates if c.is_file()), None)


def latest_checkpoint(folder: str | Path, name_prefix: str = "rl_model") -> Path | None:
    """
    :param folder: a run folder
    :param name_prefix: the checkpoints' file name prefix
    :return: the newest complete checkpoint in it (a ``<prefix>_<N>_steps.zip`` that passes
        :func:`check_model_file` and has its replay buffer), or ``None``
    """
    found = []
    for path in Path(folder).glob(f"{name_prefix}_*_steps.zip"):
        match = _CHECKPOINT.match(path.name)
        if match and match["prefix"] == name_prefix:
            found.append((int(match["steps"]), path))
    for _, path in sorted(found, reverse=True):
        try:
            check_model_file(path)
        except CheckpointError:
            continue
        if replay_buffer_of(path) is not None:
            return path
    return None


class AtomicCheckpointCallback(CheckpointCallback):
    """
    SB3's ``CheckpointCallback`` (same file names), with every file written atomically, the replay buffer saved
    by default, and only the newest ``keep_replay_buffers`` buffers kept (buffers are large; models are not).
    The replay buffer is written before the model, so a model checkpoint always has its buffer.

    A checkpoint due at env step N is written when step N is complete: its transition stored and its gradient
    steps done (at the start of the next rollout, or at the end of training). SB3's callback saves inside step N,
    before either, so resuming from it would lose that transition and its updates. Checkpoints fall on multiples
    of ``save_freq * n_envs`` env steps, counted from the model's step counter, so a resumed run keeps the grid.
    Each checkpoint also holds the random-generator states (global, action space, and the sub-envs' as they were
    before the last step), with which a run resumed at an episode boundary continues exactly.

    :param save_freq: save every ``save_freq`` calls (env steps per env)
    :param save_path: folder of the checkpoints
    :param name_prefix: file name prefix
    :param save_replay_buffer: save the replay buffer with each checkpoint
    :param save_vecnormalize: save the ``VecNormalize`` statistics with each checkpoint
    :param keep_replay_buffers: how many replay-buffer files to keep (newest first)
    :param verbose: 2 prints every saved path
    """

    def __init__(
        self,
        save_freq: int,
        save_path: str,
        name_prefix: str = "rl_model",
        save_replay_buffer: bool = True,
        save_vecnormalize: bool = True,
        keep_replay_buffers: int = 1,
        verbose: int = 0,
    ) -> None:
        super().__init__(save_freq, save_path, name_prefix, save_replay_buffer, save_vecnormalize, verbose)
        self.keep_replay_buffers = keep_replay_buffers
        self._due = False
        self._env_states_before_step: list[dict] | None = None

    def _init_callback(self) -> None:
        super()._init_callback()
        self._interval = self.save_freq * self.training_env.num_envs
        self._next_save = (self.model.num_timesteps // self._interval + 1) * self._interval

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next_save:
            self._due = True
            self._next_save += self._interval
        return True

    def _on_rollout_start(self) -> None:
        if self._due:
            self.save_checkpoint()
        self._env_states_before_step = env_rng_states(self.training_env)

    def _on_training_end(self) -> None:
        if self._due:
            self.save_checkpoint()

    def save_checkpoint(self) -> str:
        """Write one checkpoint now; :return: the model's path."""
        self._due = False
        if self.save_replay_buffer and getattr(self.model, "replay_buffer", None) is not None:
            buffer_path = self._checkpoint_path("replay_buffer_", extension="pkl")
            atomic_write(self.model.save_replay_buffer, buffer_path)  # type: ignore[attr-defined]
        vec_normalize = self.model.get_vec_normalize_env()
        if self.save_vecnormalize and vec_normalize is not None:
            atomic_write(vec_normalize.save, self._checkpoint_path("vecnormalize_", extension="pkl"))
        model_path = self._checkpoint_path(extension="zip")
        self.model._resume_state = {  # type: ignore[attr-defined]
            "rng": capture_rng_states(self.model.action_space),
            "envs_before_last_step": self._env_states_before_step,
            "episode_boundary": bool(np.all(self.model._last_episode_starts)),
        }
        atomic_write(self.model.save, model_path)
        self.model._resume_state = None  # type: ignore[attr-defined]
        if self.save_replay_buffer:  # only now: until the new model exists, the previous one needs its buffer
            self._drop_old_replay_buffers()
        if self.verbose >= 2:
            print(f"Saving checkpoint to {model_path}")
        return model_path

    def _drop_old_replay_buffers(self) -> None:
        pattern = re.compile(rf"^{re.escape(self.name_prefix)}_replay_buffer_(\d+)_steps\.pkl$")
        buffers = sorted(
            (int(m.group(1)), name) for name in os.listdir(self.save_path) if (m := pattern.match(name)) is not None
        )
        for _, name in buffers[: -self.keep_replay_buffers]:
            os.remove(os.path.join(self.save_path, name))
