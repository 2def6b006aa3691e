"""
What the policy is doing: entropy, action spread and saturation, and how the critic members' action-gradients,
which drive the actor, agree with each other.

Both functions take tensors the actor update already has and return 0-dim tensors (no device sync), so
:class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC` logs them at its actor updates; ``sb3-omnet diagnose``
computes the same numbers afterwards from a run's checkpoints.
"""

import contextlib
from collections.abc import Iterator

import torch as th
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution, StateDependentNoiseDistribution
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.type_aliases import PyTorchObs
from torch.nn import functional as F

from sb3_omnet.common.observations import map_observations
from sb3_omnet.core.layers import EnsembleMLP
from sb3_omnet.core.policies import EnsembleActor, EnsembleCritic

#: ``|tanh(mu)|`` above this counts as a saturated action dimension
SATURATION = 0.99


def policy_stats(
    log_prob: th.Tensor, action_dist: SquashedDiagGaussianDistribution | StateDependentNoiseDistribution
) -> dict[str, th.Tensor]:
    """
    Statistics of the actions the actor update just sampled.

    :param log_prob: log-probabilities of the sampled (squashed) actions, shape ``(B,)``
    :param action_dist: the distribution that sampled them (it holds the Gaussian before the squashing; with gSDE,
        the Gaussian whose std is the state-dependent noise's)
    :return: ``entropy`` (``-mean log pi``, the quantity the entropy coefficient drives towards the target),
        ``action_std`` (mean std of the Gaussian before the tanh) and ``saturated_actions`` (the fraction of
        action dimensions with ``|tanh(mu)| > 0.99``)
    """
    gaussian = action_dist.distribution
    return {
        "entropy": -log_prob.detach().mean(),
        "action_std": gaussian.stddev.detach().mean(),
        "saturated_actions": (th.tanh(gaussian.mean.detach()).abs() > SATURATION).float().mean(),
    }


def action_gradient_stats(
    critic: EnsembleCritic, obs: PyTorchObs, actions: th.Tensor, reduction: str = "mean"
) -> dict[str, th.Tensor]:
    """
    The action-gradients of the critic members at ``(s, a)``: one batched forward and backward pass in which
    every member sees its own copy of the actions, so the gradient of the members' summed Q with respect to
    copy k is member k's own ``dQ_k/da``. The critic's parameters get no gradient.

    :param critic: the critic ensemble (or the one critic network's subnets)
    :param obs: observations, batch first (a tensor or a dict of tensors)
    :param actions: actions ``(B, action_dim)`` (gradients are not taken through them)
    :param reduction: how the actor combines the members, ``"mean"`` or ``"min"`` (the actor loss's reduction)
    :return: ``q_grad_norm``: mean over the batch of ``|d reduce_k Q_k / da|``, the gradient the actor follows;
        with two members or more also ``q_grad_ratio``: that norm over the mean norm of the members' own
        gradients (1 when they agree, towards 0 when they cancel in the mean), and ``q_grad_cosine``: the mean
        cosine between two different members' gradients at the same sample
    """
    with th.no_grad():
        features = critic.extract_features(obs, critic.features_extractor)
    n = critic.n_members
    member_actions = actions.detach().expand(n, *actions.shape).clone().requires_grad_(True)
    inputs = th.cat([features.expand(n, *features.shape), member_actions], dim=-1)
    with th.enable_grad():
        q = critic.q_net(inputs, None, detach=True)  # (K, B, 1), member k on input slice k
        (grads,) = th.autograd.grad(q.sum(), member_actions)  # (K, B, A)
    if reduction == "mean":
        reduced = grads.mean(dim=0)
    else:  # the min's gradient is that of the member attaining it, sample by sample
        argmin = q.detach().argmin(dim=0, keepdim=True).expand(1, *grads.shape[1:])
        reduced = grads.gather(0, argmin)[0]
    stats = {"q_grad_norm": reduced.norm(dim=-1).mean()}
    if n > 1:
        stats["q_grad_ratio"] = stats["q_grad_norm"] / grads.norm(dim=-1).mean().clamp_min(1e-12)
        unit = F.normalize(grads, dim=-1).transpose(0, 1)  # (B, K, A)
        cosines = unit @ unit.transpose(1, 2)  # (B, K, K)
        off_diagonal = cosines.sum(dim=(1, 2)) - cosines.diagonal(dim1=1, dim2=2).sum(dim=1)
        stats["q_grad_cosine"] = (off_diagonal / (n * (n - 1))).mean()
    return stats


#: states and random actions per state of :func:`q_action_spread`; states of the other readouts (the minibatch's first)
SPREAD_STATES, SPREAD_ACTIONS, READOUT_STATES = 64, 8, 64


def _eval_mode(net: th.nn.Module) -> contextlib.AbstractContextManager[None]:
    """Dropout off while measuring: a readout draws nothing from torch's generator, so training stays as it was."""

    @contextlib.contextmanager
    def switched() -> Iterator[None]:
        was = net.training
        net.train(False)
        try:
            yield
        finally:
            net.train(was)

    return switched()


def q_action_spread(critic: EnsembleCritic, obs: PyTorchObs, reduction: str = "mean") -> dict[str, th.Tensor]:
    """
    How much the critic's value depends on the action: at the first :data:`SPREAD_STATES` states of ``obs``, the Q the
    actor maximises (the members reduced by ``reduction``) at :data:`SPREAD_ACTIONS` uniform random actions in the
    squashed action box, its std over the actions, and the median of that over the states (in return units: a few
    states near a fall, where any action changes Q a lot, would carry a mean). The actions come from a generator of
    their own, seeded the same at every call, so the readout is comparable through a run and draws nothing from torch's
    generator.

    :return: ``q_action_spread``
    """
    first = map_observations(lambda x: x[:SPREAD_STATES], obs)
    n_states = next(iter(first.values())).shape[0] if isinstance(first, dict) else first.shape[0]
    action_dim = get_action_dim(critic.action_space)  # flat: a Box of any shape, as the critic's inputs
    device = critic.device
    generator = th.Generator(device=device).manual_seed(0)
    actions = th.rand(n_states * SPREAD_ACTIONS, action_dim, generator=generator, device=device) * 2 - 1
    repeated = map_observations(lambda x: x.repeat_interleave(SPREAD_ACTIONS, dim=0), first)
    with th.no_grad(), _eval_mode(critic):
        q = critic.all_q_values(repeated, actions)  # (K, S * n, 1)
    reduced = q.mean(dim=0) if reduction == "mean" else q.min(dim=0).values
    return {"q_action_spread": reduced.view(n_states, SPREAD_ACTIONS).std(dim=1).median()}


def dead_units(net: EnsembleMLP, x: th.Tensor, prefix: str) -> dict[str, th.Tensor]:
    """
    The fraction of each hidden layer's units that output 0 for every input of the batch (dead ReLUs), per member,
    averaged over the members.

    :param net: the actor's or the critic's MLP
    :param x: the MLP's inputs ``(B, in)``
    :param prefix: ``"critic"`` or ``"actor"``
    :return: ``<prefix>_dead_units_<layer>`` for each hidden layer, from 0
    """
    with th.no_grad(), _eval_mode(net):
        layers = net.hidden_activations(x)
    return {f"{prefix}_dead_units_{depth}": (h <= 0).all(dim=1).float().mean() for depth, h in enumerate(layers)}


def readouts(
    critic: EnsembleCritic, actor: EnsembleActor, obs: PyTorchObs, actions: th.Tensor, reduction: str
) -> dict[str, th.Tensor]:
    """
    What tells a policy that has stalled in a passive gait (issue 71, docs/stall.md): :func:`q_action_spread`, the
    spread of the actor subnets' deterministic actions (``actor_subnet_spread``, the std over subnets of
    ``tanh(mu)``, averaged over states and action dimensions; with subnets only), and :func:`dead_units` of critic
    and actor at ``(obs, actions)``, on the first :data:`READOUT_STATES` of the minibatch. Nothing here takes
    gradients or draws from torch's generator.
    """
    stats = q_action_spread(critic, obs, reduction)
    obs = map_observations(lambda x: x[:READOUT_STATES], obs)
    actions = actions[:READOUT_STATES].detach()
    with th.no_grad(), _eval_mode(actor):
        critic_features = critic.extract_features(obs, critic.features_extractor)
        actor_features = actor.extract_features(obs, actor.features_extractor)
        if actor.has_subnets:
            mean, _, _ = actor.dist_params(obs, None)  # (K, B, A): every subnet
            stats["actor_subnet_spread"] = th.tanh(mean).std(dim=0).mean()
    stats.update(dead_units(critic.q_net, th.cat([critic_features, actions], dim=1), "critic"))
    stats.update(dead_units(actor.mlp, actor_features, "actor"))
    return stats
