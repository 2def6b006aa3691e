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

import itertools
import time
from typing import Any, ClassVar, Literal

import gymnasium as gym
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, PyTorchObs, Schedule
from stable_baselines3.common.utils import get_parameters_by_name
from stable_baselines3.common.vec_env import VecCheckNan

from sb3_omnet.core.arguments import check_algorithm_args, check_members, check_spaces
from sb3_omnet.core.diagnostics import action_gradient_stats, policy_stats, readouts
from sb3_omnet.core.optim import fused_polyak_update, subnet_step
from sb3_omnet.core.persistence import NonFiniteError, PersistentSAC
from sb3_omnet.core.policies import (
    ENSEMBLE_POLICIES,
    EnsembleActor,
    EnsembleCritic,
    EnsembleSACPolicy,
)
from sb3_omnet.core.profiling import (
    ACTOR_STEP,
    ACTOR_UPDATE,
    CRITIC_BACKWARD,
    CRITIC_LOSS,
    CRITIC_STEP,
    LOGGING,
    POLYAK,
    REPLAY_SAMPLING,
    TD_TARGET,
    phase,
)
from sb3_omnet.core.sampling import Batches, Draws, NextActions, StepDraws, at_step, draw_members, sample_batches, td_target
from sb3_omnet.core.train_log import LoggedSAC, TrainRecord, count_updates, fetch_scalars, write_logs

#: names that lived here before their own modules (0.2.0); old imports of them keep working
__all__ = ["Batches", "Draws", "EnsembleSAC", "NonFiniteError", "StepDraws", "TrainRecord", "check_algorithm_args",
           "check_spaces"]  # fmt: skip

ActorQReduction = Literal["mean", "min"]
#: attributes of models saved by sb3-omnet 0.1.0 before the vocabulary of docs/core.md, and their names now
RENAMED_ATTRIBUTES = {"n_updated_critics": "n_updated_members", "n_target_critics": "n_target_members"}
#: where a gradient step's actor update runs: with the critic update (REDQ's order: on its minibatch, before its
#: optimizer step) or after it (DroQ's: after the critic's step and the Polyak update, on a minibatch of its own)
ActorUpdate = Literal["with_critic", "after_critic"]


class EnsembleSAC(PersistentSAC, LoggedSAC):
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

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = ENSEMBLE_POLICIES.aliases()
    #: the number of critic members an algorithm is defined with (1 for the single-critic variants)
    required_n_members: ClassVar[int | None] = None
    #: True where the collecting model re-initialises its own networks during ``learn`` (SR-SAC's resets)
    resets_networks: ClassVar[bool] = False
    #: a paper's names for the core's arguments, which a subclass's constructor and ``load`` also take (OMNet's
    #: ``n_target_subnets`` for ``n_target_members``): alias -> the core's name (``core.arguments.take_aliases``)
    aliases: ClassVar[dict[str, str]] = {}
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

    checked_constructor = __init__  # whose defaults complete the changed arguments a load checks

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
        # SB3 has just parsed ent_coef ("auto_0.1") into the learned coefficient's start: kept for reset_networks
        self._initial_log_ent_coef = None if self.log_ent_coef is None else self.log_ent_coef.detach().clone()
        n_members = self.critic.n_members
        check_members(self, n_members, self.critic.q_net.masked)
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

    def _sample_batches(self, gradient_steps: int, batch_size: int, actor_batches: int = 0) -> Batches:
        """This env step's minibatches, in one call (:func:`~sb3_omnet.core.sampling.sample_batches`)."""
        assert self.replay_buffer is not None
        return sample_batches(
            self.replay_buffer, gradient_steps, batch_size, self.gamma, actor_batches, self._vec_normalize_env
        )

    def _draw_members(self, gradient_steps: int) -> Draws:
        """Every member index this env step's updates use (:func:`~sb3_omnet.core.sampling.draw_members`)."""
        n_actor = self.actor.n_members if self.actor.has_subnets else None
        return draw_members(gradient_steps, self.critic.n_members, self.n_updated_members, self.n_target_members, n_actor)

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

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        if gradient_steps == 0:  # nothing to train (SB3's learn does not call train then; a direct call may)
            return
        started = time.perf_counter()
        self.policy.set_training_mode(True)
        self._update_learning_rate(self._optimizers())
        # the schedule: gradient step k of the run (from 1) updates the actor when policy_delay divides k, the target when
        # target_update_interval does; every diagnostics_interval-th actor update also measures the diagnostics
        numbers = range(self._n_updates + 1, self._n_updates + gradient_steps + 1)
        actor_due = [k % self.policy_delay == 0 for k in numbers]
        target_due = [k % self.target_update_interval == 0 for k in numbers]
        every = self.diagnostics_interval
        diagnostics_due = [d and every > 0 and (k // self.policy_delay - 1) % every == 0 for d, k in zip(actor_due, numbers)]
        # DroQ's order trains the actor on minibatches of its own (the k-th actor update of this call takes the k-th)
        own_actor_minibatches = sum(actor_due) if self.actor_update == "after_critic" else 0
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
            obs, actions = at_step(batches.observations, step), batches.actions[step]

            # TD target: y = r + gamma (1 - done) (min_{j in draw.target} Q'_j(s', a') - alpha log pi(a'|s'))
            with th.no_grad():
                next_action, alpha_log_pi_next = next_actions.at(step)
                with phase(TD_TARGET):
                    next_obs = at_step(batches.next_observations, step)
                    next_q = self.critic_target.all_q_values(next_obs, next_action, draw.target).min(dim=0).values
                    target_q = td_target(batches.rewards[step], bootstrap[step], next_q - alpha_log_pi_next)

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

            if actor_due[step] and self.actor_update == "with_critic":  # REDQ's order
                self._actor_update(obs, draw.actor, step, record, diagnostics_due[step])
            with phase(CRITIC_STEP):
                self._optimizer_step(self.critic.optimizer, self.critic.q_net, draw.updated)
            if target_due[step]:
                with phase(POLYAK):
                    fused_polyak_update(self._critic_params, self._target_params, self.tau)
            if actor_due[step] and self.actor_update == "after_critic":  # DroQ's order
                assert batches.actor_observations is not None
                actor_obs = at_step(batches.actor_observations, actor_minibatch[step])
                self._actor_update(actor_obs, draw.actor, step, record, diagnostics_due[step])
            # batch-norm running statistics (a features extractor's) copied (tau = 1) as SB3's SAC does, at the end of
            # the step: after every forward pass of the critic in training mode, the actor's in DroQ's order included
            if target_due[step] and self._batch_norm_stats:
                with phase(POLYAK):
                    fused_polyak_update(self._batch_norm_stats, self._batch_norm_stats_target, 1.0)

        count_updates(self.critic_update_counts, draws.updated, record.critic_steps)
        count_updates(self.actor_update_counts, draws.actor, record.actor_steps)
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
            assert self._initial_log_ent_coef is not None
            with th.no_grad():
                self.log_ent_coef.copy_(self._initial_log_ent_coef)
            optimizers.append(self.ent_coef_optimizer)
        for optimizer in optimizers:
            optimizer.state.clear()

    def _ent_coef(self) -> th.Tensor:
        if self.log_ent_coef is not None:
            return th.exp(self.log_ent_coef.detach())
        return self.ent_coef_tensor

    def _actor_update(
        self, obs: PyTorchObs, subnet: list[int] | None, step: int, record: TrainRecord, diagnostics: bool = False
    ) -> None:
        """
        Actor loss ``mean(alpha log pi(a|s) - reduce_k Q_k(s, a))`` over ALL critic members in one pass, with the
        critic's parameters detached (no gradient into the critic), its backward, the entropy coefficient's step, then
        the actor's optimizer step. Adds the update's statistics to ``record``: the losses,
        the std of Q across members, the policy's statistics (:func:`~sb3_omnet.core.diagnostics.policy_stats`)
        and, every ``diagnostics_interval`` actor updates, the members' action-gradient statistics and the stall
        readouts (:func:`~sb3_omnet.core.diagnostics.readouts`).

        :param step: the gradient step within this ``train`` call
        :param diagnostics: whether this update also measures the diagnostics (every ``diagnostics_interval``-th)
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
            if diagnostics:
                stats.update(action_gradient_stats(self.critic, obs, actions_pi, self.actor_q_reduction))
                stats.update(readouts(self.critic, self.actor, obs, actions_pi, self.actor_q_reduction))
        with phase(ACTOR_STEP):
            self._optimizer_step(self.actor.optimizer, self.actor.mlp, subnet)
        record.actor_steps.append(step)
        record.actor_stats.append({f"train/{key}": value for key, value in stats.items()})

    def _log_train(self, record: TrainRecord) -> None:
        """Log the env step's statistics (one device-to-host copy), stopping first on a non-finite loss."""
        logged, critic_counts, actor_counts = fetch_scalars(
            record, self._ent_coef(), self.critic_update_counts, self.actor_update_counts
        )
        self._check_finite(logged)
        some_members = self.n_updated_members is not None and self.n_updated_members < self.critic.n_members
        learned = isinstance(self.target_entropy, float) and self.ent_coef_optimizer is not None
        write_logs(
            self.logger,
            logged,
            self._n_updates,
            (self.skipped_updates, self.skipped_actor_updates, self.skipped_polyak_updates),
            self.target_entropy if learned else None,  # type: ignore[arg-type]
            critic_counts if some_members else None,
            "subnets" if self.critic.q_net.masked else "members",  # OMNet's subnets, or separate critics
            actor_counts if self.actor.has_subnets else None,
        )
