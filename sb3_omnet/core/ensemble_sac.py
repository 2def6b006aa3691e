"""
The high-replay-ratio SAC core that OMNetSAC, REDQ, DroQ, SAC-20 and the single-critic variants share.

One env step runs ``gradient_steps`` critic updates (the replay ratio) and one actor + entropy update per
``policy_delay`` critic updates: by default as REDQ's reference code does it (on the critic's minibatch,
before that critic step), or as DroQ's does (``actor_update="after_critic"``: after the critic step, on a
fresh minibatch). The critic is an ensemble evaluated in batched passes;
the algorithms differ only in how that ensemble is built (separate weights, dropout, or masked views of
ONE network) and in three rules applied to it at every gradient step:

- ``n_updated_members``: how many random members receive the TD loss (all for SAC/REDQ, one for OMNet);
- ``n_target_members``: the TD target is the min over a random subset of that many distinct members;
- ``actor_q_reduction``: the actor maximises the mean (or the min) of ALL members' Q.

The whole update step reads top to bottom in :meth:`EnsembleSAC.train`.
"""

import inspect
import io
import itertools
import pathlib
import pickle
import time
import warnings
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, NamedTuple

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import SAC
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, PyTorchObs, Schedule
from stable_baselines3.common.utils import get_parameters_by_name
from stable_baselines3.common.vec_env import VecCheckNan

from sb3_omnet.common.checkpoints import CheckpointError, atomic_write, check_model_file
from sb3_omnet.common.observations import map_observations
from sb3_omnet.common.rng import restart_episodes, restore_rng_states
from sb3_omnet.common.tensorboard import TensorBoardLayoutCallback
from sb3_omnet.common.validation import check, check_int, is_int
from sb3_omnet.core.callbacks import callback_list
from sb3_omnet.core.diagnostics import action_gradient_stats, policy_stats, readouts
from sb3_omnet.core.optim import fused_polyak_update, subnet_step
from sb3_omnet.core.policies import (
    EnsembleActor,
    EnsembleCnnPolicy,
    EnsembleCritic,
    EnsembleMultiInputPolicy,
    EnsembleSACPolicy,
    check_observation_space,
)
from sb3_omnet.core.profiling import (
    ACTOR_STEP,
    ACTOR_UPDATE,
    CRITIC_BACKWARD,
    CRITIC_LOSS,
    CRITIC_STEP,
    LOGGING,
    NEXT_ACTIONS,
    POLYAK,
    REPLAY_SAMPLING,
    TD_TARGET,
    phase,
)
from sb3_omnet.core.resume import apply_after, plan_load

ActorQReduction = Literal["mean", "min"]
#: attributes of models saved by sb3-omnet 0.1.0 before the vocabulary of docs/core.md, and their names now
RENAMED_ATTRIBUTES = {"n_updated_critics": "n_updated_members", "n_target_critics": "n_target_members"}
ActorUpdate = Literal["with_critic", "after_critic"]
#: where in a gradient step its actor update runs (:meth:`EnsembleSAC._actor_update_point`); None: none at this step
ActorUpdatePoint = Literal["before_critic_step", "after_critic_step"] | None


class Batches(NamedTuple):
    """
    The minibatches of one env step, sampled in one go: every tensor is ``(gradient_steps, batch, ...)``
    (observations: a tensor, or a dict of such tensors for ``Dict`` spaces).
    """

    observations: PyTorchObs
    actions: th.Tensor
    next_observations: PyTorchObs
    rewards: th.Tensor
    dones: th.Tensor
    discounts: th.Tensor | float
    actor_observations: PyTorchObs | None = None  # (actor updates, batch, ...): fresh minibatches for the actor


class StepDraws(NamedTuple):
    """The members one gradient step uses, as host ints (``None``: every member / the dense actor)."""

    updated: list[int] | None  # critic members trained
    target: list[int] | None  # members whose min is the TD target
    actor: list[int] | None  # actor subnet trained by the actor loss (at an actor update)


class Draws(NamedTuple):
    """
    Random member indices for every gradient step of one env step (``None``: every member / dense actor), as
    host (CPU) tensors of shape ``(G, k)``: the step passes them on as ints, so selecting members costs no kernel
    and no sync.
    """

    updated: th.Tensor | None  # (G, n_updated_members): critic members trained
    target: th.Tensor | None  # (G, n_target_members): members whose min is the TD target
    next_action: th.Tensor | None  # (G, 1): actor subnet that gives a' in the TD target
    actor: th.Tensor | None  # (G, 1): actor subnet trained by the actor loss

    def steps(self, gradient_steps: int) -> list[StepDraws]:
        """:return: the draws of each of the ``gradient_steps`` steps, as lists of ints"""
        columns = [[None] * gradient_steps if t is None else t.tolist() for t in (self.updated, self.target, self.actor)]
        return [StepDraws(*row) for row in zip(*columns)]


@dataclass
class TrainRecord:
    """What one ``train`` call did, for its logs and update counters (losses and statistics as 0-dim tensors)."""

    critic_steps: list[int] = field(default_factory=list)  # the gradient steps that ran (not skipped as non-finite)
    critic_losses: list[th.Tensor] = field(default_factory=list)
    actor_steps: list[int] = field(default_factory=list)  # the gradient steps with an actor update
    actor_stats: list[dict[str, th.Tensor]] = field(default_factory=list)  # per actor update: logger key -> value


class NextActions:
    """
    ``a' ~ pi(.|s')`` and ``alpha log pi(a'|s')`` for the TD target of each gradient step of one env step.

    The actor and the entropy coefficient stay the same from one actor update to the next, so the steps up to and
    including the next actor update get theirs from ONE batched actor pass, run when the first of them asks (with
    infinitely many subnets the masks change every step: one pass per step).

    :param actor: the actor (its subnet ``subnets[s]`` samples step s's a')
    :param ent_coef: the current entropy coefficient, read when a pass runs
    :param next_observations: every step's s', shape ``(G, B, ...)``
    :param subnets: the actor subnet of each step's a', shape ``(G, 1)``; ``None`` for a dense actor
    :param actor_update_due: for each step, whether it ends with an actor update
    :param per_step: one pass per step (the masks change every step)
    """

    def __init__(
        self,
        actor: EnsembleActor,
        ent_coef: Callable[[], th.Tensor],
        next_observations: PyTorchObs,
        subnets: th.Tensor | None,
        actor_update_due: list[bool],
        per_step: bool,
    ) -> None:
        self.actor, self.ent_coef, self.next_observations = actor, ent_coef, next_observations
        self.subnets, self.actor_update_due, self.per_step = subnets, actor_update_due, per_step
        self._start = self._end = 0
        self._actions, self._entropy = th.empty(0), th.empty(0)

    def _segment_end(self, start: int) -> int:
        """The end (exclusive) of the steps from ``start`` that see the same actor: up to and including its next update."""
        if self.per_step:
            return start + 1
        due = self.actor_update_due
        return next((s + 1 for s in range(start, len(due)) if due[s]), len(due))

    def at(self, step: int) -> tuple[th.Tensor, th.Tensor]:
        """:return: step ``step``'s a' ``(B, action_dim)`` and ``alpha log pi(a'|s')`` ``(B, 1)`` (steps asked in order)"""
        if step >= self._end:
            self._start, self._end = step, self._segment_end(step)
            subnets = None if self.subnets is None else self.subnets[self._start : self._end, 0].tolist()
            with phase(NEXT_ACTIONS):
                next_obs = _at(self.next_observations, slice(self._start, self._end))
                self._actions, log_probs = self.actor.action_log_prob_steps(next_obs, subnets)
                self._entropy = self.ent_coef() * log_probs.unsqueeze(-1)
        return self._actions[step - self._start], self._entropy[step - self._start]


def _distinct_indices(rows: int, n: int, k: int) -> th.Tensor:
    """
    ``rows`` independent draws of ``k`` distinct indices out of ``n`` (uniform subsets, without replacement),
    each row sorted: only the subset matters (a min or a sum over it), and sorted pairs select as views.
    """
    if k == 1:
        return th.randint(n, (rows, 1))
    return th.rand(rows, n).argsort(dim=1)[:, :k].sort(dim=1).values


def _at(obs: PyTorchObs, index: int | slice) -> PyTorchObs:
    """``obs[index]`` along the first (gradient step) dimension, for a tensor or each tensor of a dict."""
    return {key: value[index] for key, value in obs.items()} if isinstance(obs, dict) else obs[index]


class EnsembleSAC(SAC):
    """
    High-replay-ratio SAC over a critic ensemble evaluated in batched passes (see the module docstring).

    :param policy: the policy class or alias (``"MlpPolicy"``)
    :param env: the environment or its registered id
    :param learning_rate: Adam learning rate of actor, critic and entropy coefficient (or a schedule)
    :param buffer_size: replay buffer size
    :param learning_starts: env steps of uniform random actions before the first update
    :param batch_size: minibatch size of every gradient step
    :param tau: Polyak coefficient of the target critic, updated after every critic update
    :param gamma: discount factor
    :param train_freq: update the model every ``train_freq`` env steps (SB3 semantics)
    :param gradient_steps: critic updates per ``train_freq`` (the replay ratio; -1: one per env step collected; 0:
        collect experience without training, as in SB3)
    :param policy_delay: one actor and entropy-coefficient update per ``policy_delay`` critic updates
    :param n_updated_members: members trained by each critic update (``None``: all)
    :param n_target_members: the TD target is the min over this many distinct random members (``None``: all)
    :param actor_q_reduction: how the actor loss combines the Q of ALL members: ``"mean"`` or ``"min"``
    :param actor_update: ``"with_critic"`` (REDQ's reference code): the actor and entropy update uses the minibatch of
        the critic update it follows and sees the critic before that update's step; ``"after_critic"`` (DroQ's
        reference code): it runs after the critic's step and the Polyak update, on a minibatch of its own
    :param diagnostics_interval: every this many actor updates, also log the critic members' action-gradient
        statistics (:func:`~sb3_omnet.core.diagnostics.action_gradient_stats`: one more batched critic pass);
        0 never
    :param masked_updates: for masked (subnet) networks, restrict each optimizer step to the trained
        subnet's weights and their optimizer moments (see :func:`sb3_omnet.core.optim.subnet_step`)
    :param on_nonfinite: a non-finite loss (NaN or inf, e.g. from diverging Q values): ``"raise"`` saves the model
        and replay buffer to ``nonfinite_*`` files and stops with :class:`NonFiniteError` (checked once per env
        step, at no extra cost); ``"skip"`` drops such a gradient step instead (checked every gradient step, which
        costs one device synchronisation each)
    :param check_env_nan: wrap the env in SB3's ``VecCheckNan``, which raises on a NaN or inf observation,
        reward or action
    :param action_noise: optional exploration noise added to the actions
    :param replay_buffer_class: replay buffer class (SB3's ``ReplayBuffer`` by default)
    :param replay_buffer_kwargs: its keyword arguments
    :param optimize_memory_usage: SB3's memory-saving replay buffer variant
    :param n_steps: n-step returns (SB3 semantics)
    :param ent_coef: entropy coefficient, ``"auto"`` (learned, from 1.0), ``"auto_<init>"`` or a float
    :param target_update_interval: update the target critic every this many critic updates
    :param target_entropy: target entropy of the learned coefficient (``"auto"``: ``-action_dim``)
    :param use_sde: generalized state-dependent exploration (SB3 SAC's gSDE) instead of SAC's independent Gaussian
        noise: the noise is a linear function of the acting (sub)network's latent features (docs/core.md); a fresh
        exploration matrix at every gradient step, as SB3's SAC draws it
    :param sde_sample_freq: gSDE: draw new exploration matrices every this many env steps in rollouts (-1: only at the
        start of each rollout, as in SB3)
    :param use_sde_at_warmup: gSDE: explore with the (untrained) gSDE policy instead of uniform actions during the
        warm-up
    :param stats_window_size: episodes averaged in the rollout logs
    :param tensorboard_log: TensorBoard log folder (``None``: no TensorBoard)
    :param policy_kwargs: keyword arguments of the policy
    :param verbose: 0 silent, 1 info, 2 debug
    :param seed: seed of every random generator (masks included)
    :param device: ``"cpu"``, ``"cuda"`` or ``"auto"``
    :param _init_setup_model: build the networks now (SB3 internal)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {
        "MlpPolicy": EnsembleSACPolicy,
        "CnnPolicy": EnsembleCnnPolicy,
        "MultiInputPolicy": EnsembleMultiInputPolicy,
    }
    #: the number of critic members an algorithm is defined with (1 for the single-critic variants)
    required_n_members: ClassVar[int | None] = None
    #: True where the collecting model re-initialises its own networks during ``learn`` (SR-SAC's resets)
    resets_networks: ClassVar[bool] = False
    #: the names under which a subclass's constructor takes the core's arguments (OMNet: ``n_target_subnets``), for errors
    argument_names: ClassVar[dict[str, str]] = {}
    #: the core's arguments a subclass fixes (OMNet's ``actor_q_reduction``): refused by its constructor and by ``load``
    fixed_arguments: ClassVar[tuple[str, ...]] = ()
    policy: EnsembleSACPolicy
    actor: EnsembleActor  # type: ignore[assignment]
    critic: EnsembleCritic  # type: ignore[assignment]
    critic_target: EnsembleCritic  # type: ignore[assignment]

    def __init__(
        self,
        policy: str | type[EnsembleSACPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 3e-4,
        buffer_size: int = 1_000_000,
        learning_starts: int = 5000,
        batch_size: int = 256,
        tau: float = 0.005,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 20,
        policy_delay: int = 20,
        n_updated_members: int | None = None,
        n_target_members: int | None = 2,
        actor_q_reduction: ActorQReduction = "mean",
        actor_update: ActorUpdate = "with_critic",
        diagnostics_interval: int = 10,
        masked_updates: bool = True,
        on_nonfinite: Literal["raise", "skip"] = "raise",
        check_env_nan: bool = False,
        action_noise: ActionNoise | None = None,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        n_steps: int = 1,
        ent_coef: str | float = "auto",
        target_update_interval: int = 1,
        target_entropy: str | float = "auto",
        use_sde: bool = False,
        sde_sample_freq: int = -1,
        use_sde_at_warmup: bool = False,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        check_algorithm_args(locals())
        if isinstance(env, str):
            env = gym.make(env)
        # SB3 would assert on some of these; say what is wrong with a ValueError instead. A space that is not a Box
        # is refused by SB3's own check of supported_action_spaces (its AssertionError, which SB3 code expects)
        if env is not None and isinstance(env.action_space, spaces.Box):
            check_spaces(type(self).__name__, env.observation_space, env.action_space)
        OffPolicyAlgorithm.__init__(
            self,
            policy,
            env,
            learning_rate,
            buffer_size,
            learning_starts,
            batch_size,
            tau,
            gamma,
            train_freq,
            gradient_steps,
            action_noise,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            n_steps=n_steps,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            use_sde=use_sde,
            sde_sample_freq=sde_sample_freq,
            use_sde_at_warmup=use_sde_at_warmup,
            support_multi_env=True,
            supported_action_spaces=(spaces.Box,),
        )
        self.target_entropy = target_entropy
        self.log_ent_coef: th.Tensor | None = None
        self.ent_coef = ent_coef
        self.target_update_interval = target_update_interval
        self.ent_coef_optimizer: th.optim.Adam | None = None
        self.policy_delay = policy_delay
        self.n_updated_members = n_updated_members
        self.n_target_members = n_target_members
        self.actor_q_reduction = actor_q_reduction
        self.actor_update = actor_update
        self.diagnostics_interval = diagnostics_interval
        self.masked_updates = masked_updates
        self.on_nonfinite = on_nonfinite
        self.check_env_nan = check_env_nan
        self._resume_state: dict[str, Any] | None = None  # set by checkpoints, read by resume_episodes
        self.loaded_changes: dict[str, tuple[Any, Any]] = {}  # hyperparameters changed by load: {name: (saved, given)}
        if check_env_nan and self.env is not None:
            self.env = VecCheckNan(self.env, raise_exception=True)
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        for old, new in RENAMED_ATTRIBUTES.items():  # a model saved before the renaming, being loaded
            if old in self.__dict__:
                setattr(self, new, self.__dict__.pop(old))
        check_spaces(type(self).__name__, self.observation_space, self.action_space)
        if not (isinstance(self.policy_class, type) and issubclass(self.policy_class, EnsembleSACPolicy)):
            raise ValueError(
                f"policy={self.policy_class!r} is not supported by {type(self).__name__}: use one of "
                f"{sorted(self.policy_aliases)} or a subclass of EnsembleSACPolicy (SB3's SACPolicy has no critic ensemble)"
            )
        super()._setup_model()
        n_members = self.critic.n_members
        if self.required_n_members is not None and n_members != self.required_n_members:
            raise ValueError(
                f"n_critics={n_members} is not allowed: "
                f"{type(self).__name__} is defined with {self.required_n_members} critic(s)"
            )
        members = "subnets" if self.critic.q_net.masked else "critics"
        for name in ("n_updated_members", "n_target_members"):
            value, public = getattr(self, name), self.argument_names.get(name, name)
            allowed = f"the critic has {n_members} {members} (use <= {n_members})"
            check(value is None or value <= n_members, public, value, allowed)
        # parameter lists for the fused Polyak update (masks are buffers: identical in both, never averaged)
        self._target_params: list[th.Tensor] = list(self.critic_target.parameters())
        self._critic_params: list[th.Tensor] = list(self.critic.parameters())
        # batch-norm running statistics (a features extractor's), copied to the target at each target update, as SB3
        self._batch_norm_stats = get_parameters_by_name(self.critic, ["running_"])
        self._batch_norm_stats_target = get_parameters_by_name(self.critic_target, ["running_"])
        self.critic_update_counts = th.zeros(n_members, dtype=th.long, device=self.device)
        self.skipped_updates = 0  # gradient steps dropped for a non-finite critic loss (on_nonfinite="skip")
        self.skipped_actor_updates = 0  # the actor updates due at those steps
        self.skipped_polyak_updates = 0  # and their Polyak updates
        self.actor_update_counts = th.zeros(self.actor.n_members, dtype=th.long, device=self.device)

    @classmethod
    def load(
        cls,
        path: str | pathlib.Path | io.BufferedIOBase,
        env: GymEnv | None = None,
        device: th.device | str = "auto",
        custom_objects: dict[str, Any] | None = None,
        print_system_info: bool = False,
        force_reset: bool = True,
        **kwargs: Any,
    ) -> "EnsembleSAC":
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
            defaults = {p.name: p.default for p in inspect.signature(EnsembleSAC.__init__).parameters.values()}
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

    def learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> "EnsembleSAC":
        """SB3's ``learn``; the TensorBoard run is named after the algorithm (``OMNetSAC_1``, not SAC's ``SAC_1``)."""
        name = type(self).__name__ if tb_log_name is None else tb_log_name
        return super().learn(total_timesteps, callback, log_interval, name, reset_num_timesteps, progress_bar)

    def _init_callback(self, callback: MaybeCallback, progress_bar: bool = False) -> BaseCallback:
        # the TensorBoard dashboard for every run that logs to TensorBoard, not only the command line's
        callbacks = callback_list(callback)
        if not any(isinstance(c, TensorBoardLayoutCallback) for c in callbacks):
            callbacks.append(TensorBoardLayoutCallback())
        return super()._init_callback(callbacks, progress_bar)

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "_target_params", "_critic_params", "_batch_norm_stats",
                "_batch_norm_stats_target", "loaded_changes"]  # fmt: skip

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        return state_dicts, [*variables, "critic_update_counts", "actor_update_counts"]

    def _sample_batches(self, gradient_steps: int, batch_size: int, actor_batches: int = 0) -> Batches:
        """
        Sample the minibatches of all ``gradient_steps`` in one call and one host-to-device copy, and
        ``actor_batches`` more observation minibatches for the actor (``actor_update="after_critic"``).
        """
        assert self.replay_buffer is not None
        data = self.replay_buffer.sample((gradient_steps + actor_batches) * batch_size, env=self._vec_normalize_env)
        critic_rows = gradient_steps * batch_size

        def split(t: th.Tensor) -> th.Tensor:
            return t[:critic_rows].view(gradient_steps, batch_size, *t.shape[1:])

        def split_obs(t: th.Tensor) -> th.Tensor:  # as float32, what every forward pass would do (MuJoCo's float64)
            return split(t.float() if t.dtype == th.float64 else t)

        def actor_rows(t: th.Tensor) -> th.Tensor:
            rest = t[critic_rows:]
            return (rest.float() if rest.dtype == th.float64 else rest).view(actor_batches, batch_size, *t.shape[1:])

        discounts = self.gamma if data.discounts is None else split(data.discounts)
        return Batches(
            map_observations(split_obs, data.observations),
            split(data.actions),
            map_observations(split_obs, data.next_observations),
            split(data.rewards),
            split(data.dones),
            discounts,
            map_observations(actor_rows, data.observations) if actor_batches else None,
        )

    def _draw_members(self, gradient_steps: int) -> Draws:
        """Draw every member index the next ``gradient_steps`` updates use, from the CPU generator, in a few calls."""
        n = self.critic.n_members

        def subset(k: int | None) -> th.Tensor | None:
            return None if k is None or k == n else _distinct_indices(gradient_steps, n, k)

        actor_subnets = None
        if self.actor.has_subnets:
            actor_subnets = th.randint(self.actor.n_members, (2, gradient_steps, 1))
        return Draws(
            subset(self.n_updated_members),
            subset(self.n_target_members),
            None if actor_subnets is None else actor_subnets[0],
            None if actor_subnets is None else actor_subnets[1],
        )

    def _resample_infinite_masks(self) -> None:
        """With ``subnets=None``: fresh masks for this gradient step (the target critic uses the critic's)."""
        for net in (self.critic.q_net, self.actor.mlp):
            if net.masked and net.masked_weights()[0][1].infinite:
                net.resample_masks_()

    def _optimizer_step(self, optimizer: th.optim.Optimizer, net: Any, members: list[int] | None) -> None:
        if self.masked_updates and members is not None and net.masked:
            subnet_step(optimizer, net.masked_weights(), members)
        else:
            optimizer.step()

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

    def _actor_update_point(self, due: bool) -> ActorUpdatePoint:
        """
        Where in a gradient step its actor update runs, the one place that decides it (``actor_update``): REDQ's order
        (``"with_critic"``) puts it before the critic's optimizer step, so the actor learns from the critic as it was
        before this step's update, on the critic's minibatch; DroQ's (``"after_critic"``) after the critic's step and
        the Polyak update, on a minibatch of its own. ``None``: no actor update at this step (``policy_delay``).
        """
        if not due:
            return None
        return "before_critic_step" if self.actor_update == "with_critic" else "after_critic_step"

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        if gradient_steps == 0:  # nothing to train (SB3's learn does not call train then; a direct call may)
            return
        started = time.perf_counter()
        self.policy.set_training_mode(True)
        self._update_learning_rate(self._optimizers())
        actor_due = [(self._n_updates + step + 1) % self.policy_delay == 0 for step in range(gradient_steps)]
        target_due = [(self._n_updates + step + 1) % self.target_update_interval == 0 for step in range(gradient_steps)]
        actor_points = [self._actor_update_point(due) for due in actor_due]
        # DroQ's order trains the actor on minibatches of its own (the k-th actor update of this call takes the k-th)
        own_actor_minibatches = sum(point == "after_critic_step" for point in actor_points)
        with phase(REPLAY_SAMPLING):
            batches = self._sample_batches(gradient_steps, batch_size, own_actor_minibatches)
        actor_minibatch = list(itertools.accumulate(actor_due, initial=0))  # step -> index of its actor minibatch
        draws = self._draw_members(gradient_steps)
        infinite = self._has_infinite_masks()
        # a' for every step's TD target, from the actor as it is at that step: one batched actor pass per run of steps
        # between actor updates, or one per step where the actor changes every step (fresh masks, gSDE's noise)
        next_actions = NextActions(self.actor, self._ent_coef, batches.next_observations, draws.next_action, actor_due,
                                   per_step=infinite or self.use_sde)  # fmt: skip
        # gamma (1 - done) of every step at once; SB3's dones exclude time-limit truncations, which keep the bootstrap
        bootstrap = (1 - batches.dones) * batches.discounts
        record = TrainRecord()

        for step, draw in enumerate(draws.steps(gradient_steps)):
            if infinite:
                self._resample_infinite_masks()
            if self.use_sde:  # SB3's SAC: one exploration matrix per gradient step, for a' and the actor's actions
                self.actor.reset_noise()
            obs, actions = _at(batches.observations, step), batches.actions[step]

            # TD target: y = r + gamma (1 - done) (min_{j in draw.target} Q'_j(s', a') - alpha log pi(a'|s'))
            with th.no_grad():
                next_action, alpha_log_pi_next = next_actions.at(step)
                with phase(TD_TARGET):
                    next_q = self.critic_target.all_q_values(_at(batches.next_observations, step), next_action, draw.target)
                    target_q = th.addcmul(batches.rewards[step], bootstrap[step], next_q.min(dim=0).values - alpha_log_pi_next)

            # critic loss: the sum over the trained members of their MSE (REDQ's loss; OMNet trains one subnet)
            with phase(CRITIC_LOSS):
                current_q = self.critic.all_q_values(obs, actions, draw.updated)
                critic_loss = (current_q - target_q).pow(2).mean(dim=(1, 2)).sum()
            if self._skip_nonfinite(critic_loss, step, actor_due[step], target_due[step]):
                continue
            with phase(CRITIC_BACKWARD):
                self.critic.optimizer.zero_grad(set_to_none=True)
                critic_loss.backward()
            record.critic_steps.append(step)
            record.critic_losses.append(critic_loss.detach())

            if actor_points[step] == "before_critic_step":  # REDQ's order
                self._actor_update(obs, draw.actor, step, record)
            with phase(CRITIC_STEP):
                self._optimizer_step(self.critic.optimizer, self.critic.q_net, draw.updated)
            if target_due[step]:
                with phase(POLYAK):
                    fused_polyak_update(self._critic_params, self._target_params, self.tau)
            if actor_points[step] == "after_critic_step":  # DroQ's order
                assert batches.actor_observations is not None
                self._actor_update(_at(batches.actor_observations, actor_minibatch[step]), draw.actor, step, record)
            # batch-norm running statistics (a features extractor's) copied (tau = 1) as SB3's SAC does, at the end of
            # the step: after every forward pass of the critic in training mode, the actor's in DroQ's order included
            if target_due[step] and self._batch_norm_stats:
                with phase(POLYAK):
                    fused_polyak_update(self._batch_norm_stats, self._batch_norm_stats_target, 1.0)

        self._count_updates(draws, record)
        self._n_updates += gradient_steps
        with phase(LOGGING):
            self._log_train(record)  # synchronises: the time below includes the device's work
        self.logger.record_mean("time/grad_steps_per_sec", gradient_steps / (time.perf_counter() - started))

    def _optimizers(self) -> list[th.optim.Optimizer]:
        optimizers: list[th.optim.Optimizer] = [self.actor.optimizer, self.critic.optimizer]
        return optimizers if self.ent_coef_optimizer is None else [*optimizers, self.ent_coef_optimizer]

    def _has_infinite_masks(self) -> bool:
        """Whether actor or critic draws a fresh mask for every forward pass (``subnets=None``)."""
        return any(masks.infinite for _, masks in self.critic.q_net.masked_weights() + self.actor.mlp.masked_weights())

    def reset_networks(self) -> None:
        """
        Re-initialise actor, critic, target critic and entropy coefficient, with fresh optimizer states;
        the replay buffer, the masks and the step counters are kept (SR-SAC's reset).
        """
        self.policy.reset_parameters()
        optimizers = [self.actor.optimizer, self.critic.optimizer]
        if self.ent_coef_optimizer is not None and self.log_ent_coef is not None:
            initial = float(str(self.ent_coef).split("_")[1]) if "_" in str(self.ent_coef) else 1.0
            with th.no_grad():
                self.log_ent_coef.fill_(float(np.log(initial)))
            optimizers.append(self.ent_coef_optimizer)
        for optimizer in optimizers:
            optimizer.state.clear()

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

    def _ent_coef(self) -> th.Tensor:
        if self.log_ent_coef is not None:
            return th.exp(self.log_ent_coef.detach())
        return self.ent_coef_tensor

    def _actor_update(self, obs: PyTorchObs, subnet: list[int] | None, step: int, record: TrainRecord) -> None:
        """
        Actor loss ``mean(alpha log pi(a|s) - reduce_k Q_k(s, a))`` over ALL critic members in one pass, with the
        critic's parameters detached (no gradient into the critic), its backward, the entropy coefficient's step, then
        the actor's optimizer step. Adds the update's statistics to ``record``: the losses,
        the std of Q across members, the policy's statistics (:func:`~sb3_omnet.core.diagnostics.policy_stats`)
        and, every ``diagnostics_interval`` actor updates, the members' action-gradient statistics and the stall
        readouts (:func:`~sb3_omnet.core.diagnostics.readouts`).

        :param step: the gradient step within this ``train`` call (decides whether the diagnostics are due)
        """
        with phase(ACTOR_UPDATE):
            ent_coef = self._ent_coef()
            actions_pi, log_prob = self.actor.action_log_prob(obs, subnet)
            q_pi = self.critic.all_q_values(obs, actions_pi, detach=True)
            q_reduced = q_pi.mean(dim=0) if self.actor_q_reduction == "mean" else q_pi.min(dim=0).values
            actor_loss = (ent_coef * log_prob.view(-1, 1) - q_reduced).mean()
            self.actor.optimizer.zero_grad(set_to_none=True)
            actor_loss.backward()

            stats = {"actor_loss": actor_loss.detach(), **policy_stats(log_prob, self.actor.action_dist)}
            if self.ent_coef_optimizer is not None and self.log_ent_coef is not None:
                assert isinstance(self.target_entropy, float)
                ent_coef_loss = -(self.log_ent_coef * (log_prob.detach() + self.target_entropy)).mean()
                self.ent_coef_optimizer.zero_grad(set_to_none=True)
                ent_coef_loss.backward()
                self.ent_coef_optimizer.step()
                stats["ent_coef_loss"] = ent_coef_loss.detach()
            if q_pi.shape[0] > 1:
                stats["q_std"] = q_pi.detach().std(dim=0).mean()
            actor_update_index = (self._n_updates + step + 1) // self.policy_delay - 1
            if self.diagnostics_interval and actor_update_index % self.diagnostics_interval == 0:
                stats.update(action_gradient_stats(self.critic, obs, actions_pi, self.actor_q_reduction))
                stats.update(readouts(self.critic, self.actor, obs, actions_pi, self.actor_q_reduction))
        with phase(ACTOR_STEP):
            self._optimizer_step(self.actor.optimizer, self.actor.mlp, subnet)
        record.actor_steps.append(step)
        record.actor_stats.append({f"train/{key}": value for key, value in stats.items()})

    def _count_updates(self, draws: Draws, record: TrainRecord) -> None:
        """Add this env step's trained members to the update counters (steps skipped as non-finite excluded)."""
        for counts, members, steps in (
            (self.critic_update_counts, draws.updated, record.critic_steps),
            (self.actor_update_counts, draws.actor, record.actor_steps),
        ):
            if not steps:
                continue
            if members is None:
                counts += len(steps)
                continue
            if len(steps) < members.shape[0]:
                members = members[th.as_tensor(steps)]
            counts += th.bincount(members.flatten(), minlength=len(counts)).to(counts.device)

    def _log_train(self, record: TrainRecord) -> None:
        """
        Log the env step's statistics with ONE device-to-host copy, and stop on a non-finite loss. Each actor
        statistic is the mean over the actor updates that computed it.
        """
        nan = th.full((), float("nan"), device=self.device)
        scalars = {
            "train/critic_loss": th.stack(record.critic_losses).mean() if record.critic_losses else nan,
            "train/ent_coef": self._ent_coef().view(()).float(),
        }
        for key in dict.fromkeys(key for stats in record.actor_stats for key in stats):
            scalars[key] = th.stack([stats[key] for stats in record.actor_stats if key in stats]).mean()
        parts = [th.stack(list(scalars.values())), self.critic_update_counts.float(), self.actor_update_counts.float()]
        values = th.cat(parts).cpu().tolist()
        logged = dict(zip(scalars, values))
        counts = values[len(scalars) :]
        critic_counts, actor_counts = counts[: self.critic.n_members], counts[self.critic.n_members :]
        if self.on_nonfinite == "raise":
            checked = {"critic_loss": "critic loss", "ent_coef": "entropy coefficient", "actor_loss": "actor loss"}
            for key, quantity in checked.items():
                value = logged.get(f"train/{key}", 0.0)
                if not np.isfinite(value):
                    self._stop_on_nonfinite(quantity, value)
        if self.skipped_updates:
            self.logger.record("train/skipped_updates", self.skipped_updates)
            self.logger.record("train/skipped_actor_updates", self.skipped_actor_updates)
            self.logger.record("train/skipped_polyak_updates", self.skipped_polyak_updates)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        for key, value in logged.items():
            self.logger.record(key, value)
        if isinstance(self.target_entropy, float) and self.ent_coef_optimizer is not None:
            self.logger.record("train/target_entropy", self.target_entropy)
        if self.n_updated_members is not None and self.n_updated_members < self.critic.n_members:
            group = "subnets" if self.critic.q_net.masked else "members"  # OMNet's subnets, or separate critics
            for k, count in enumerate(critic_counts):
                self.logger.record(f"{group}/critic_updates_{k}", count)
        if self.actor.has_subnets:
            for k, count in enumerate(actor_counts):
                self.logger.record(f"subnets/actor_updates_{k}", count)


def check_spaces(algorithm: str, observation_space: spaces.Space, action_space: spaces.Space) -> None:
    """Raise ``ValueError`` naming the space an ensemble SAC algorithm cannot use, and what it needs."""
    if not isinstance(action_space, spaces.Box):
        raise ValueError(f"action_space={action_space} is not supported by {algorithm}: it needs a gymnasium Box space")
    try:
        check_observation_space(observation_space)
    except ValueError as error:
        raise ValueError(f"{error} (by {algorithm})") from None
    if not (np.all(np.isfinite(action_space.low)) and np.all(np.isfinite(action_space.high))):
        raise ValueError(f"action_space={action_space} is not supported by {algorithm}: SAC needs finite action bounds")


class NonFiniteError(RuntimeError):
    """Training produced a NaN or infinite loss; the model and replay buffer were saved first."""


def check_algorithm_args(args: dict[str, Any]) -> None:
    """Raise ``ValueError`` naming the first constructor argument of :class:`EnsembleSAC` that is out of range."""
    lr = args["learning_rate"]
    check(callable(lr) or (_is_number(lr) and lr > 0), "learning_rate", lr, "use a number > 0 or a schedule")
    for name in ("buffer_size", "batch_size", "policy_delay", "target_update_interval"):
        check_int(name, args[name])
    check_int("learning_starts", args["learning_starts"], low=0)
    gs = args["gradient_steps"]
    check(is_int(gs) and gs >= -1, "gradient_steps", gs, "use an int >= 0, or -1 (one per env step collected)")
    tau = args["tau"]
    check(_is_number(tau) and 0 <= tau <= 1, "tau", tau, "use a number with 0 <= tau <= 1 (0: a fixed target, as in SB3)")
    check(_is_number(args["gamma"]) and 0 <= args["gamma"] <= 1, "gamma", args["gamma"], "use a number with 0 <= gamma <= 1")
    for name in ("n_updated_members", "n_target_members"):
        value = args[name]
        check(value is None or (is_int(value) and value >= 1), name, value, "use an int >= 1, or None for all members")
    reduction = args["actor_q_reduction"]
    check(reduction in ("mean", "min"), "actor_q_reduction", reduction, "use 'mean' or 'min'")
    order = args["actor_update"]
    check(order in ("with_critic", "after_critic"), "actor_update", order, "use 'with_critic' or 'after_critic'")
    interval = args["diagnostics_interval"]
    check(is_int(interval) and interval >= 0, "diagnostics_interval", interval, "use an int >= 0 (0: never)")
    check(isinstance(args["masked_updates"], bool), "masked_updates", args["masked_updates"], "use True or False")
    check(args["on_nonfinite"] in ("raise", "skip"), "on_nonfinite", args["on_nonfinite"], "use 'raise' or 'skip'")
    check(isinstance(args["check_env_nan"], bool), "check_env_nan", args["check_env_nan"], "use True or False")
    ent = args["ent_coef"]
    check(_valid_ent_coef(ent), "ent_coef", ent, "use 'auto', 'auto_<initial value > 0>' or a number >= 0")
    policy_kwargs = args["policy_kwargs"]
    check(policy_kwargs is None or isinstance(policy_kwargs, dict), "policy_kwargs", policy_kwargs, "use a dict or None")
    check(isinstance(args["use_sde"], bool), "use_sde", args["use_sde"], "use True or False")
    sde = (policy_kwargs or {}).get("use_sde", args["use_sde"])  # SB3's algorithms set it from their own use_sde
    check(sde == args["use_sde"], "policy_kwargs use_sde", sde, f"pass use_sde to the algorithm (it has {args['use_sde']})")
    freq = args["sde_sample_freq"]
    check(is_int(freq) and freq >= -1, "sde_sample_freq", freq, "use an int >= 1, or -1 or 0 (once per rollout)")
    check(isinstance(args["use_sde_at_warmup"], bool), "use_sde_at_warmup", args["use_sde_at_warmup"], "use True or False")
    target = args["target_entropy"]
    check(target == "auto" or _is_number(target), "target_entropy", target, "use 'auto' or a number")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) and np.isfinite(value)


def _valid_ent_coef(value: Any) -> bool:
    if isinstance(value, str):
        if value == "auto":
            return True
        if not value.startswith("auto_"):
            return False
        try:
            return float(value[5:]) > 0
        except ValueError:
            return False
    return _is_number(value) and value >= 0
