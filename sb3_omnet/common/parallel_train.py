"""rl_zoo3's ``ParallelTrainCallback`` for this package's algorithms: train in a second thread while the env steps."""

import os
import tempfile
from copy import deepcopy
from typing import Any

from rl_zoo3.callbacks import ParallelTrainCallback as ZooParallelTrainCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm


class ParallelTrainCallback(ZooParallelTrainCallback):
    """
    rl_zoo3's ``ParallelTrainCallback`` (collect experience in the main thread, do gradient steps in a copy of the
    model in a second thread, copy the trained parameters back at each rollout end where the thread is done) for any
    off-policy algorithm: the training copy is made by the model's own class, so that OMNet's masks and every
    attribute of ours are kept (rl_zoo3's reloads as ``SAC`` or ``TQC``); the last parameters trained reach the model
    when training ends (rl_zoo3's are only in what it saves); and a run that never trained ends without an error.
    ``sb3-omnet train`` uses it in place of ``rl_zoo3.callbacks.ParallelTrainCallback``.

    Algorithms whose collecting model changes its own networks (SR-SAC's resets) cannot use it: the next copy back
    from the training thread would undo the change; they get a ``ValueError``.

    :param gradient_steps: gradient steps of the training thread before its parameters are copied back
    :param verbose: verbosity level
    :param sleep_time: seconds to sleep after each env step (limits the collection's speed)
    """

    def __init__(self, gradient_steps: int = 100, verbose: int = 0, sleep_time: float = 0.0) -> None:
        super().__init__(gradient_steps=gradient_steps, verbose=verbose, sleep_time=sleep_time)
        self.process = None  # type: ignore[assignment]  # no training thread until learning starts

    @staticmethod
    def check_supports(algorithm: type) -> None:
        """Raise ``ValueError`` naming the reason if ``algorithm`` (a class) cannot train in a parallel thread."""
        if not issubclass(algorithm, OffPolicyAlgorithm):
            raise ValueError(f"ParallelTrainCallback needs an off-policy algorithm, not {algorithm.__name__}")
        if getattr(algorithm, "resets_networks", False):
            raise ValueError(
                f"ParallelTrainCallback cannot train {algorithm.__name__}: its resets happen in the collecting model, "
                "and the parameters copied back from the training thread would undo them"
            )

    def _init_callback(self) -> None:
        self.check_supports(type(self.model))
        self.model_class = type(self.model)  # type: ignore[assignment]
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "model.zip")
            self.model.save(path)
            self._model = self.model_class.load(path, device=self.model.device)
        self.batch_size = self._model.batch_size
        self._model.set_logger(self.model.logger)
        training_copy, collector = self._model, self.model

        def no_train(*args: Any, **kwargs: Any) -> None:
            """The collecting model does no gradient steps of its own."""

        def save_training_copy(*args: Any, **kwargs: Any) -> None:
            """Save the training copy: it holds the trained parameters and the optimizers' states."""
            training_copy.save(*args, **kwargs)

        collector.train = no_train  # type: ignore[attr-defined]
        collector.save = save_training_copy  # type: ignore[method-assign]

    def _copy_back(self) -> None:
        """The training copy's parameters (networks, masks, optimizers) into the collecting model."""
        self.model.set_parameters(deepcopy(self._model.get_parameters()))  # type: ignore[arg-type]
        if hasattr(self.model.policy, "actor"):
            self.model.actor = self.model.policy.actor  # type: ignore[attr-defined]

    def _on_rollout_end(self) -> None:
        if self._model_ready:
            self._model.replay_buffer = deepcopy(self.model.replay_buffer)  # type: ignore[attr-defined]
            self._copy_back()
            if self.num_timesteps >= self._model.learning_starts:
                self.train()

    def _on_training_end(self) -> None:
        if self.process is not None:
            self.process.join()
            self._copy_back()
