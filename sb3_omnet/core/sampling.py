"""
What the updates of one env step draw before they run, in one go each: the minibatches of every gradient step (one
replay-buffer call, one host-to-device copy), the critic members and actor subnets each step uses (a few calls to the
CPU generator), and the next actions of the TD targets (one batched actor pass per run of steps between actor updates).
"""

from collections.abc import Callable
from typing import NamedTuple

import torch as th
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.type_aliases import PyTorchObs
from stable_baselines3.common.vec_env import VecNormalize

from sb3_omnet.common.observations import map_observations
from sb3_omnet.core.policies import EnsembleActor
from sb3_omnet.core.profiling import NEXT_ACTIONS, phase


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
                next_obs = at_step(self.next_observations, slice(self._start, self._end))
                self._actions, log_probs = self.actor.action_log_prob_steps(next_obs, subnets)
                self._entropy = self.ent_coef() * log_probs.unsqueeze(-1)
        return self._actions[step - self._start], self._entropy[step - self._start]


def distinct_indices(rows: int, n: int, k: int) -> th.Tensor:
    """
    ``rows`` independent draws of ``k`` distinct indices out of ``n`` (uniform subsets, without replacement),
    each row sorted: only the subset matters (a min or a sum over it), and sorted pairs select as views.
    """
    if k == 1:
        return th.randint(n, (rows, 1))
    return th.rand(rows, n).argsort(dim=1)[:, :k].sort(dim=1).values


def at_step(obs: PyTorchObs, index: int | slice) -> PyTorchObs:
    """``obs[index]`` along the first (gradient step) dimension, for a tensor or each tensor of a dict."""
    return {key: value[index] for key, value in obs.items()} if isinstance(obs, dict) else obs[index]


def sample_batches(
    replay_buffer: ReplayBuffer,
    gradient_steps: int,
    batch_size: int,
    gamma: float,
    actor_batches: int = 0,
    vec_normalize_env: VecNormalize | None = None,
) -> Batches:
    """
    Sample the minibatches of all ``gradient_steps`` in one call and one host-to-device copy, and ``actor_batches``
    more observation minibatches for the actor (``actor_update="after_critic"``).

    :param gamma: the discount, where the buffer gives none of its own (n-step buffers do)
    :param vec_normalize_env: SB3's ``VecNormalize``, whose statistics normalize the samples
    """
    data = replay_buffer.sample((gradient_steps + actor_batches) * batch_size, env=vec_normalize_env)
    critic_rows = gradient_steps * batch_size

    def split(t: th.Tensor) -> th.Tensor:
        return t[:critic_rows].view(gradient_steps, batch_size, *t.shape[1:])

    def split_obs(t: th.Tensor) -> th.Tensor:  # as float32, what every forward pass would do (MuJoCo's float64)
        return split(t.float() if t.dtype == th.float64 else t)

    def actor_rows(t: th.Tensor) -> th.Tensor:
        rest = t[critic_rows:]
        return (rest.float() if rest.dtype == th.float64 else rest).view(actor_batches, batch_size, *t.shape[1:])

    discounts = gamma if data.discounts is None else split(data.discounts)
    return Batches(
        map_observations(split_obs, data.observations),
        split(data.actions),
        map_observations(split_obs, data.next_observations),
        split(data.rewards),
        split(data.dones),
        discounts,
        map_observations(actor_rows, data.observations) if actor_batches else None,
    )


def draw_members(
    gradient_steps: int, n_members: int, n_updated: int | None, n_target: int | None, n_actor: int | None
) -> Draws:
    """
    Draw every member index the next ``gradient_steps`` updates use, from the CPU generator, in a few calls.

    :param n_members: the critic's members
    :param n_updated: members trained per step (``None`` or ``n_members``: all, no draw)
    :param n_target: members in the TD target's min (``None`` or ``n_members``: all, no draw)
    :param n_actor: the actor's subnets (``None``: a dense actor, no draw)
    """

    def subset(k: int | None) -> th.Tensor | None:
        return None if k is None or k == n_members else distinct_indices(gradient_steps, n_members, k)

    actor_subnets = None if n_actor is None else th.randint(n_actor, (2, gradient_steps, 1))
    return Draws(
        subset(n_updated),
        subset(n_target),
        None if actor_subnets is None else actor_subnets[0],
        None if actor_subnets is None else actor_subnets[1],
    )


def td_target(rewards: th.Tensor, bootstrap: th.Tensor, next_value: th.Tensor) -> th.Tensor:
    """
    ``y = r + bootstrap * next_value`` with ``bootstrap = gamma (1 - done)``, in one fused kernel (``th.addcmul``: the
    same rounding as every run trained before this function existed, which ``r + b * v`` would not give bit for bit).
    """
    return th.addcmul(rewards, bootstrap, next_value)
