"""
rl_zoo3's ``ExperimentManager`` for this package's runs: atomic checkpoints with the replay buffer, resuming in place
(changed hyperparameters taken or refused), the measuring callbacks' folders and envs, and the TensorBoard layout.
``sb3-omnet train`` runs rl_zoo3's own ``train`` with :class:`OMNetExperimentManager`.
"""

import contextlib
import os
from typing import Any

import numpy as np
from rl_zoo3 import utils as zoo_utils
from rl_zoo3.callbacks import ParallelTrainCallback as ZooParallelTrainCallback
from rl_zoo3.exp_manager import ExperimentManager
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.vec_env import VecEnv

from sb3_omnet.callbacks.value_bias import ValueBiasCallback
from sb3_omnet.common.checkpoints import AtomicCheckpointCallback, replay_buffer_of
from sb3_omnet.common.parallel_train import ParallelTrainCallback
from sb3_omnet.common.tensorboard import TensorBoardLayoutCallback
from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.core.resume import apply_after, check_policy_kwargs, plan_load
from sb3_omnet.registry import ALGORITHMS


class UsageError(Exception):
    """A problem with what the user asked for (algorithm, env, hyperparameters): reported in one line, exit code 2."""


class OMNetExperimentManager(ExperimentManager):
    """
    rl_zoo3's ``ExperimentManager`` with: checkpoints written atomically with their replay buffer, the
    TensorBoard layout, and resuming in place: ``-i/--resume CHECKPOINT`` continues the run in the checkpoint's
    folder with the same step counters (``-n`` is the run's total budget), the same TensorBoard curves and the
    same ``evaluations.npz``. ``run_folder`` (``sb3-omnet train --run-folder``) names the run's folder instead of
    rl_zoo3's next free ``<env>_<id>``, so that a sweep knows where each trial lives.
    """

    run_folder: str | None = None

    def __init__(self, args: Any, algo: str, env_id: str, *rest: Any, **kwargs: Any) -> None:
        super().__init__(args, algo, env_id, *rest, **kwargs)
        if self.run_folder is not None:
            self.save_path = os.path.abspath(self.run_folder)
            self.params_path = os.path.join(self.save_path, self.env_name)
        if self.trained_agent:
            self.save_path = os.path.dirname(os.path.abspath(self.trained_agent))
            self.params_path = os.path.join(self.save_path, self.env_name)

    @property
    def tb_log_name(self) -> str:
        """One TensorBoard run per experiment folder, stable across resumes."""
        return f"{self.algo}_{os.path.basename(self.save_path)}"

    def setup_experiment(self) -> tuple[BaseAlgorithm, dict[str, Any]] | None:
        try:
            return super().setup_experiment()
        except (ValueError, TypeError) as error:
            if isinstance(error, TypeError) and "argument" not in str(error):
                raise
            raise UsageError(str(error)) from error

    def _preprocess_hyperparams(self, hyperparams: dict[str, Any]) -> Any:
        processed = super()._preprocess_hyperparams(hyperparams)
        if self.trained_agent:  # a resumed run appends to its episode log
            self.monitor_kwargs.setdefault("override_existing", False)
        return processed

    def create_callbacks(self) -> None:
        super().create_callbacks()
        for i, callback in enumerate(self.callbacks):
            if type(callback) is ZooParallelTrainCallback:  # rl_zoo3's reloads our models as SAC: ours keeps their class
                ParallelTrainCallback.check_supports(ALGORITHMS[self.algo])
                self.callbacks[i] = ParallelTrainCallback(callback.gradient_steps, callback.verbose, callback.sleep_time)
            if isinstance(callback, CheckpointCallback) and not isinstance(callback, AtomicCheckpointCallback):
                self.callbacks[i] = AtomicCheckpointCallback(
                    callback.save_freq, callback.save_path, callback.name_prefix, verbose=callback.verbose
                )
            if getattr(callback, "log_path", "") is None:  # a measuring callback (value bias, positions): the run folder
                callback.log_path = self.save_path  # type: ignore[attr-defined]
            if isinstance(callback, ValueBiasCallback) and callback.eval_env is None:
                callback.eval_env = self._env_like_training()
        self.callbacks.append(TensorBoardLayoutCallback())

    def _env_like_training(self) -> VecEnv:
        """
        One env made by rl_zoo3's factory as the training envs are (their ``env_kwargs``, ``env_wrapper``, frame
        stacking, channel order), with rl_zoo3's evaluation normalisation: ``VecNormalize`` not updating its
        statistics (the callback syncs them from training) and not normalising rewards (the callback does).
        """
        eval_kwargs = self.eval_env_kwargs
        self.eval_env_kwargs = self.env_kwargs  # the training envs' kwargs, with the evaluation env's normalisation
        try:
            return self.create_envs(1, eval_env=True)
        finally:
            self.eval_env_kwargs = eval_kwargs

    def _load_pretrained_agent(self, hyperparams: dict[str, Any], env: VecEnv) -> BaseAlgorithm:
        # every changed hyperparameter takes effect or is refused in one line (sb3_omnet.core.resume): rl_zoo3 itself
        # drops policy_kwargs without a word, and SB3's load sets any other key as an attribute
        algorithm = zoo_utils.ALGOS[self.algo]
        data, _, _ = load_from_zip_file(self.trained_agent, device="cpu")
        assert data is not None
        check_policy_kwargs(algorithm, data.get("policy_kwargs"), hyperparams.get("policy_kwargs"))
        after: dict[str, Any] = {}
        changes: dict[str, tuple[Any, Any]] = {}
        if not issubclass(algorithm, EnsembleSAC):  # this package's algorithms sort their changes in load
            rest = {k: v for k, v in hyperparams.items() if k not in ("policy", "policy_kwargs")}
            for_sb3, after, changes = plan_load(algorithm, data, rest)
            hyperparams = {"policy": hyperparams["policy"], **for_sb3}
        model = super()._load_pretrained_agent(hyperparams, env)
        apply_after(model, after)
        changes = getattr(model, "loaded_changes", None) or changes
        if changes:
            listed = ", ".join(f"{key} {saved!r} -> {given!r}" for key, (saved, given) in changes.items())
            print(f"Resuming with changed hyperparameters: {listed}")
        buffer = replay_buffer_of(self.trained_agent)
        if buffer is None:
            print(f"Warning: no replay buffer beside {self.trained_agent}: resuming with an empty buffer")
        elif buffer.name != "replay_buffer.pkl":  # rl_zoo3 loaded replay_buffer.pkl itself
            print(f"Loading replay buffer {buffer}")
            model.load_replay_buffer(buffer)  # type: ignore[attr-defined]
        return model

    def learn(self, model: BaseAlgorithm) -> None:
        kwargs: dict[str, Any] = {"tb_log_name": self.tb_log_name, "reset_num_timesteps": not self.trained_agent}
        if self.log_interval > -1:
            kwargs["log_interval"] = self.log_interval
        elif self.log_interval < -1:
            kwargs["log_interval"] = None
        if self.callbacks:
            kwargs["callback"] = self.callbacks
        remaining = self.n_timesteps - (model.num_timesteps if self.trained_agent else 0)
        if self.trained_agent:  # evaluate on the run's env-step grid, where the uninterrupted run would have
            for callback in self.callbacks:
                if isinstance(callback, EvalCallback):
                    _restore_evaluations(callback, os.path.join(self.save_path, "evaluations.npz"), model.num_timesteps)
                    callback.n_calls = model.num_timesteps // model.n_envs
        if self.trained_agent and isinstance(model, EnsembleSAC):
            exact = model.resume_episodes()
            print(f"Resuming at step {model.num_timesteps}: " + ("exactly, at an episode boundary" if exact else
                  "the interrupted episodes restart (the checkpoint was not at an episode boundary)"))  # fmt: skip
        elif self.trained_agent:
            model._last_obs = None  # the envs of this process start fresh episodes
        try:
            if remaining > 0:
                model.learn(remaining, **kwargs)
        except KeyboardInterrupt:  # the final model is still saved, as rl_zoo3 does
            pass
        finally:
            if self.callbacks:
                self.callbacks[0].on_training_end()
            with contextlib.suppress(EOFError):
                model.env.close()  # type: ignore[union-attr]


def _restore_evaluations(callback: EvalCallback, path: str, up_to: int) -> None:
    """
    Continue an earlier run's ``evaluations.npz`` instead of overwriting it.

    :param up_to: the checkpoint's env step: evaluations after it belong to the interrupted attempt, whose
        training the resumed run redoes, and are dropped (the resumed run evaluates those steps again)
    """
    if not os.path.isfile(path):
        return
    with np.load(path) as data:
        episodes = data["results"].shape[1]
        if episodes != callback.n_eval_episodes:  # raised inside learn(): a UsageError, so the CLI prints one line
            raise UsageError(
                f"--eval-episodes {callback.n_eval_episodes} does not match the {episodes} of the run being resumed ({path})"
            )
        keep = data["timesteps"] <= up_to
        callback.evaluations_timesteps = list(data["timesteps"][keep])
        callback.evaluations_results = [list(r) for r in data["results"][keep]]
        callback.evaluations_length = [list(r) for r in data["ep_lengths"][keep]]
    if callback.evaluations_results:
        callback.best_mean_reward = float(max(np.mean(r) for r in callback.evaluations_results))
