"""
The checkpoint side of an ensemble SAC run, kept out of the update step: loading a model (with changed hyperparameters
taking effect, :mod:`sb3_omnet.core.resume`) or a replay buffer with one line for a bad file, continuing the episodes
of a resumed run exactly, and what a non-finite loss does (save everything and stop, or skip the step).
"""

import inspect
import io
import pathlib
import pickle
import warnings
import zipfile
from collections.abc import Callable
from typing import Any, ClassVar, Literal, TypeVar

import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.type_aliases import GymEnv

from sb3_omnet.common.checkpoints import CheckpointError, atomic_write, check_model_file
from sb3_omnet.common.rng import restart_episodes, restore_rng_states
from sb3_omnet.core.arguments import check_algorithm_args
from sb3_omnet.core.resume import apply_after, plan_load

SelfPersistentSAC = TypeVar("SelfPersistentSAC", bound="PersistentSAC")


class NonFiniteError(RuntimeError):
    """Training produced a NaN or infinite loss; the model and replay buffer were saved first."""


class PersistentSAC(SAC):
    """
    SB3's ``SAC`` with this package's checkpoint behaviour; :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC` builds on
    it and sets the attributes below.
    """

    on_nonfinite: Literal["raise", "skip"]
    skipped_updates: int
    skipped_actor_updates: int
    skipped_polyak_updates: int
    _resume_state: dict[str, Any] | None  # set by checkpoints (sb3_omnet.common.checkpoints), read by resume_episodes
    loaded_changes: dict[str, tuple[Any, Any]]  # hyperparameters changed by load: {name: (saved, given)}
    #: the constructor whose defaults complete the changed arguments a load checks (EnsembleSAC's)
    checked_constructor: ClassVar[Callable[..., None]]

    @classmethod
    def load(
        cls: type[SelfPersistentSAC],
        path: str | pathlib.Path | io.BufferedIOBase,
        env: GymEnv | None = None,
        device: th.device | str = "auto",
        custom_objects: dict[str, Any] | None = None,
        print_system_info: bool = False,
        force_reset: bool = True,
        **kwargs: Any,
    ) -> SelfPersistentSAC:
        """
        SB3's ``load``, with a :class:`~sb3_omnet.common.checkpoints.CheckpointError` naming the file and the
        problem for a truncated, corrupt or foreign file, instead of a zip or pickle traceback. Each keyword argument
        that changes a saved hyperparameter takes effect in the loaded model or raises a ``ValueError`` naming it and
        why it cannot (:mod:`sb3_omnet.core.resume`); ``model.loaded_changes`` lists the changes taken.
        """
        if isinstance(path, (str, pathlib.Path)):
            check_model_file(path, required_keys=("policy_delay",))
        try:
            if isinstance(path, io.BufferedIOBase):  # read twice: the saved attributes, then the model
                path = io.BytesIO(path.read())
            data, _, _ = load_from_zip_file(path, device="cpu", custom_objects=custom_objects)
            if isinstance(path, io.BytesIO):
                path.seek(0)
            assert data is not None
            for_sb3, after, changes = plan_load(cls, data, kwargs)
            defaults = {p.name: p.default for p in inspect.signature(cls.checked_constructor).parameters.values()}
            check_algorithm_args({**defaults, **{key: given for key, (_, given) in changes.items()}})  # the changes only
            model = super().load(path, env, device, custom_objects, print_system_info, force_reset, **for_sb3)
        except (zipfile.BadZipFile, EOFError, pickle.UnpicklingError, RuntimeError, KeyError) as error:
            raise CheckpointError(f"{path}: cannot be loaded ({type(error).__name__}: {error})") from error
        apply_after(model, after)
        model.loaded_changes = changes
        return model

    def load_replay_buffer(self, path: str | pathlib.Path | io.BufferedIOBase, truncate_last_traj: bool = True) -> None:
        """SB3's ``load_replay_buffer``, with a :class:`~sb3_omnet.common.checkpoints.CheckpointError` for a bad file."""
        try:
            super().load_replay_buffer(path, truncate_last_traj)
        except (EOFError, pickle.UnpicklingError, AttributeError, ValueError, OSError, AssertionError) as error:
            raise CheckpointError(f"{path}: not a readable replay buffer ({type(error).__name__}: {error})") from error
        if not isinstance(self.replay_buffer, ReplayBuffer):
            raise CheckpointError(f"{path}: holds a {type(self.replay_buffer).__name__}, not a replay buffer")

    def resume_episodes(self) -> bool:
        """
        Prepare to continue a run loaded from a checkpoint: the envs start new episodes and every random generator
        is set back to its state at the checkpoint. At an episode boundary, the sub-envs' generators are first set
        to their state before the last step, so the new episodes start as they did in the original run, and
        training continues exactly as the uninterrupted run (CPU, ``DummyVecEnv``, ``train_freq=1``).

        :return: whether the continuation is exact (the checkpoint was at an episode boundary)
        """
        state, self._resume_state = self._resume_state, None
        exact = state is not None and state["episode_boundary"] and state["envs_before_last_step"] is not None
        assert self.env is not None
        self._last_obs = restart_episodes(self.env, state["envs_before_last_step"] if exact else None)  # type: ignore[index]
        self._last_episode_starts = np.ones((self.env.num_envs,), dtype=bool)
        if state is not None:
            restore_rng_states(state["rng"], self.action_space)
        return exact

    def _stop_on_nonfinite(self, quantity: str, value: float) -> None:
        """Save the model and the replay buffer (atomically), then raise :class:`NonFiniteError` naming what failed."""
        folder = pathlib.Path(self.logger.get_dir() or ".")
        folder.mkdir(parents=True, exist_ok=True)
        model_path = folder / f"nonfinite_model_{self.num_timesteps}_steps.zip"
        buffer_path = folder / f"nonfinite_replay_buffer_{self.num_timesteps}_steps.pkl"
        atomic_write(self.save_replay_buffer, buffer_path)
        atomic_write(self.save, model_path)
        raise NonFiniteError(
            f"{type(self).__name__}: the {quantity} became {value} at env step {self.num_timesteps} "
            f"(within the gradient steps up to {self._n_updates}); model saved to "
            f"{model_path}, replay buffer to {buffer_path}. Resume from your last checkpoint with that buffer, or "
            "pass on_nonfinite='skip' to drop such updates"
        )

    def _skip_nonfinite(self, loss: th.Tensor, step: int, actor_due: bool, target_due: bool) -> bool:
        """
        ``on_nonfinite="skip"``: whether to drop gradient step ``step`` because its critic loss is not finite (one
        device sync per step). A dropped step runs nothing more: not its critic step, not the actor update due at it,
        not its Polyak update; each is counted (``train/skipped_*``) and the first drop of a run warns, naming them.
        """
        if self.on_nonfinite != "skip" or bool(th.isfinite(loss)):
            return False
        skipped = ["critic step", *(["actor update"] if actor_due else []), *(["Polyak update"] if target_due else [])]
        if not self.skipped_updates:
            warnings.warn(f"{type(self).__name__}: critic loss {float(loss)} at gradient step {self._n_updates + step + 1}: "
                          f"skipped its {', '.join(skipped)} (on_nonfinite='skip'; counted in train/skipped_*)")  # fmt: skip
        self.skipped_updates += 1
        self.skipped_actor_updates += actor_due
        self.skipped_polyak_updates += target_due
        return True

    def _check_finite(self, logged: dict[str, float]) -> None:
        """``on_nonfinite="raise"``: save and stop (:meth:`_stop_on_nonfinite`) on the first non-finite logged loss."""
        if self.on_nonfinite != "raise":
            return
        checked = {"critic_loss": "critic loss", "ent_coef": "entropy coefficient", "actor_loss": "actor loss"}
        for key, quantity in checked.items():
            value = logged.get(f"train/{key}", 0.0)
            if not np.isfinite(value):
                self._stop_on_nonfinite(quantity, value)

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "_target_params", "_critic_params", "_batch_norm_stats",
                "_batch_norm_stats_target", "loaded_changes", "_initial_log_ent_coef"]  # fmt: skip

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        return state_dicts, [*variables, "critic_update_counts", "actor_update_counts"]
