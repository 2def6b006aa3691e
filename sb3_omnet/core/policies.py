"""Actor and critic ensembles for the high-replay-ratio SAC family (SAC-20, REDQ, DroQ, OMNet)."""

from typing import Any, ClassVar, NamedTuple, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution, StateDependentNoiseDistribution
from stable_baselines3.common.policies import BaseModel, BasePolicy
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, CombinedExtractor, FlattenExtractor, NatureCNN
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from stable_baselines3.sac.policies import LOG_STD_MAX, LOG_STD_MIN, SACPolicy
from torch import nn
from torch.nn import functional as F

from sb3_omnet.common.observations import batch_size, map_observations
from sb3_omnet.common.validation import check_int
from sb3_omnet.core.acting import EVAL_SUBNETS, ActingSubnets, EvalSubnets
from sb3_omnet.core.layers import INITS, EnsembleMLP, Init, MaskedLinear, MemberLayerNorm, MemberLinear
from sb3_omnet.core.masks import Members

SubnetSpec = tuple[int | None, float]  # (subnets, sparsity)


class EnsembleCritic(BaseModel):
    """
    Q-function ensemble evaluated in one batched pass: ``n_critics`` independent networks (stacked weights),
    or the subnets of ONE masked network when ``subnet_spec`` is given (OMNet).

    :param observation_space: observation space
    :param action_space: action space
    :param net_arch: hidden layer sizes
    :param features_extractor: network that extracts features from observations
    :param features_dim: size of the extracted features
    :param activation_fn: activation of the hidden layers
    :param normalize_images: whether to divide image observations by 255
    :param n_critics: number of independent critics (ignored when ``subnet_spec`` is given)
    :param subnet_spec: ``(subnets, sparsity)``: the members are masked views of one network
    :param layer_norm: layer normalisation in every hidden layer
    :param dropout: dropout probability in every hidden layer (DroQ)
    :param init: weight initialisation (:data:`~sb3_omnet.core.layers.Init`)
    :param share_features_extractor: the features extractor is the actor's (SB3's SAC option): the critic's
        losses do not train it
    """

    features_extractor: BaseFeaturesExtractor

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_images: bool = True,
        n_critics: int = 2,
        subnet_spec: SubnetSpec | None = None,
        layer_norm: bool = False,
        dropout: float = 0.0,
        init: Init = "torch",
        share_features_extractor: bool = False,
    ) -> None:
        super().__init__(
            observation_space, action_space, features_extractor=features_extractor, normalize_images=normalize_images
        )
        self.share_features_extractor = share_features_extractor
        self.net_arch, self.features_dim, self.activation_fn = net_arch, features_dim, activation_fn
        self.n_critics, self.subnet_spec, self.layer_norm = n_critics, subnet_spec, layer_norm
        self.dropout, self.init = dropout, init
        self.q_net = EnsembleMLP(
            features_dim + get_action_dim(action_space),
            1,
            net_arch,
            n_members=n_critics,
            subnet_spec=subnet_spec,
            layer_norm=layer_norm,
            dropout=dropout,
            activation_fn=activation_fn,
            init=init,
        )

    @property
    def n_members(self) -> int:
        """Ensemble size: number of critics, or of subnets of the one critic network."""
        return self.q_net.n_members

    def all_q_values(self, obs: PyTorchObs, actions: th.Tensor, members: Members = None, detach: bool = False) -> th.Tensor:
        """
        Q-values of several members in one batched pass.

        :param obs: observations, batch first
        :param actions: actions, shape ``(B, action_dim)``
        :param members: member (subnet) indices (``K`` of them); ``None`` for all members
        :param detach: evaluate with parameters cut from the graph (gradient flows to ``actions`` only)
        :return: Q-values of shape ``(K, B, 1)``
        """
        # the features extractor's parameters get no gradient from the actor's loss (detach), nor from the
        # critic's when they are the actor's (as SB3's ContinuousCritic)
        with th.set_grad_enabled(th.is_grad_enabled() and not (detach or self.share_features_extractor)):
            features = self.extract_features(obs, self.features_extractor)
        return self.q_net(th.cat([features, actions], dim=1), members, detach)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            features_extractor=self.features_extractor,
            features_dim=self.features_dim,
            activation_fn=self.activation_fn,
            n_critics=self.n_critics,
            subnet_spec=self.subnet_spec,
            layer_norm=self.layer_norm,
            dropout=self.dropout,
            init=self.init,
            share_features_extractor=self.share_features_extractor,
        )
        return data

    def forward(self, obs: PyTorchObs, actions: th.Tensor) -> tuple[th.Tensor, ...]:
        """SB3's critic interface: one ``(B, 1)`` tensor per member."""
        return tuple(self.all_q_values(obs, actions).unbind(0))


class EnsembleActor(BasePolicy):
    """
    SAC's squashed-Gaussian actor on an :class:`EnsembleMLP` trunk with a single member, or with
    N masked subnets of one network (OMNet's actor) when ``subnet_spec`` is given.

    Which subnet acts is :attr:`acting`'s choice (:class:`~sb3_omnet.core.acting.ActingSubnets`: one subnet per
    episode of each env in training rollouts, ``eval_subnets`` elsewhere); ``None`` for a dense actor, and for
    infinitely many subnets, where every forward pass draws fresh masks.

    :param observation_space: observation space
    :param action_space: action space
    :param net_arch: hidden layer sizes
    :param features_extractor: network that extracts features from observations
    :param features_dim: size of the extracted features
    :param activation_fn: activation of the hidden layers
    :param normalize_images: whether to divide image observations by 255
    :param subnet_spec: ``(subnets, sparsity)`` for a subnet actor, ``None`` for a dense one
    :param layer_norm: layer normalisation in every hidden layer
    :param eval_subnets: which subnet(s) :meth:`predict` uses outside rollouts
    :param init: weight initialisation (:data:`~sb3_omnet.core.layers.Init`); the mean and log-std heads are
        initialised as two layers
    :param use_sde: generalized state-dependent exploration (SB3's gSDE): the noise is the acting subnet's latent
        features (its last hidden layer) times one exploration matrix shared by every subnet, and the log-std a
        learned ``(latent, action_dim)`` parameter of the actor (not a head)
    :param log_std_init: gSDE: the log-std parameter's initial value
    :param full_std: gSDE: one std per latent feature and action dimension (else one per latent feature)
    :param use_expln: gSDE: ``expln`` instead of ``exp`` to keep the std positive
    :param clip_mean: gSDE: clip the mean action to ``[-clip_mean, clip_mean]`` before the tanh (0: no clipping)
    """

    action_space: spaces.Box
    action_dist: SquashedDiagGaussianDistribution | StateDependentNoiseDistribution

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: nn.Module,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_images: bool = True,
        subnet_spec: SubnetSpec | None = None,
        layer_norm: bool = False,
        eval_subnets: EvalSubnets = "mean",
        init: Init = "torch",
        use_sde: bool = False,
        log_std_init: float = -3,
        full_std: bool = True,
        use_expln: bool = False,
        clip_mean: float = 2.0,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            features_extractor=features_extractor,
            normalize_images=normalize_images,
            squash_output=True,
        )
        self.action_dim = get_action_dim(action_space)
        self.net_arch, self.features_dim, self.activation_fn = net_arch, features_dim, activation_fn
        self.subnet_spec, self.layer_norm, self.init = subnet_spec, layer_norm, init
        self.use_sde, self.log_std_init, self.full_std, self.use_expln, self.clip_mean = (
            use_sde, log_std_init, full_std, use_expln, clip_mean
        )  # fmt: skip
        # one output layer for mean and log-std: the same as SB3's two heads, masked element-wise alike (gSDE: the mean)
        heads = 1 if use_sde else 2
        self.mlp = EnsembleMLP(
            features_dim,
            heads * self.action_dim,
            net_arch,
            subnet_spec=subnet_spec,
            layer_norm=layer_norm,
            activation_fn=activation_fn,
            init=init,
            out_heads=heads,
        )
        if use_sde:
            self.action_dist = StateDependentNoiseDistribution(
                self.action_dim, full_std=full_std, use_expln=use_expln, learn_features=True, squash_output=True
            )
            latent_dim = net_arch[-1] if net_arch else features_dim
            # SB3's call makes the log-std parameter and the first exploration matrix; its mean layer is ours (masked)
            _, self.log_std = self.action_dist.proba_distribution_net(latent_dim, log_std_init, latent_dim)
        else:
            self.action_dist = SquashedDiagGaussianDistribution(self.action_dim)
        finite = self.mlp.masked and not self.mlp.masked_weights()[0][1].infinite
        self.acting = ActingSubnets(self.mlp.n_members, eval_subnets) if finite else None
        # a dense or infinite actor has no subnet to choose: it only keeps the argument to save it
        self._unused_eval_subnets: EvalSubnets | None = eval_subnets if self.acting is None else None

    @property
    def n_members(self) -> int:
        """Number of actor subnets the batched network evaluates (1 for a dense actor; the mask pool size in the
        infinite case)."""
        return self.mlp.n_members

    @property
    def has_subnets(self) -> bool:
        return self.mlp.masked

    @property
    def eval_subnets(self) -> EvalSubnets:
        """What acts outside training rollouts (see :class:`~sb3_omnet.core.acting.ActingSubnets`)."""
        if self.acting is not None:
            return self.acting.eval_subnets
        assert self._unused_eval_subnets is not None
        return self._unused_eval_subnets

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            features_extractor=self.features_extractor,
            features_dim=self.features_dim,
            activation_fn=self.activation_fn,
            subnet_spec=self.subnet_spec,
            layer_norm=self.layer_norm,
            eval_subnets=self.eval_subnets,
            init=self.init,
            use_sde=self.use_sde,
            log_std_init=self.log_std_init,
            full_std=self.full_std,
            use_expln=self.use_expln,
            clip_mean=self.clip_mean,
        )
        return data

    def _params(self, out: th.Tensor, latent: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor | None]:
        """The distribution's parameters from the MLP's output and latent features (gSDE: the mean, clipped)."""
        if self.use_sde:
            mean = F.hardtanh(out, -self.clip_mean, self.clip_mean) if self.clip_mean > 0 else out
            return mean, self.log_std, latent
        mean, log_std = out.split(self.action_dim, dim=-1)
        return mean, th.clamp(log_std, LOG_STD_MIN, LOG_STD_MAX), None

    def dist_params(self, obs: PyTorchObs, members: Members) -> tuple[th.Tensor, th.Tensor, th.Tensor | None]:
        """
        :param obs: observations, batch first
        :param members: one subnet index (``[k]`` or a tensor of shape ``(1,)``) for the whole batch, one per
            sample (shape ``(B,)``), or ``None`` for every subnet
        :return: mean ``(K, B, action_dim)``; clamped log-std ``(K, B, action_dim)`` (gSDE: the log-std parameter);
            gSDE's latent features ``(K, B, latent)`` (``None`` without gSDE)
        """
        features = self.extract_features(obs, self.features_extractor)
        if members is not None and len(members) > 1:  # one subnet per sample: a batch of 1 per member
            out, latent = self.mlp.forward_with_latent(features.unsqueeze(1), members)
            out, latent = out.transpose(0, 1), latent.transpose(0, 1)
        else:
            out, latent = self.mlp.forward_with_latent(features, members)
        return self._params(out, latent)

    def _member_log_prob(self, mean: th.Tensor, log_std: th.Tensor, latent: th.Tensor | None) -> tuple[th.Tensor, th.Tensor]:
        """Actions and log-probabilities of one member's parameters, batch first (gSDE: one exploration matrix)."""
        if isinstance(self.action_dist, StateDependentNoiseDistribution):
            assert latent is not None, "gSDE needs the latent features"
            return self.action_dist.log_prob_from_params(mean, log_std, latent)
        return self.action_dist.log_prob_from_params(mean, log_std)

    def action_log_prob(self, obs: PyTorchObs, subnet: Members = None) -> tuple[th.Tensor, th.Tensor]:
        """
        Sample actions with the reparameterisation trick, from one subnet (or the dense actor).

        :param obs: observations, batch first
        :param subnet: subnet index, ``[k]`` or shape ``(1,)``; ``None`` for a dense actor
        :return: actions ``(B, action_dim)`` and their log-probabilities ``(B,)``
        """
        mean, log_std, latent = self.dist_params(obs, subnet)
        return self._member_log_prob(mean[0], log_std if self.use_sde else log_std[0], None if latent is None else latent[0])

    def action_log_prob_steps(self, obs: PyTorchObs, subnets: list[int] | None) -> tuple[th.Tensor, th.Tensor]:
        """
        :meth:`action_log_prob` for the minibatches of several gradient steps in one batched pass: the TD targets of
        the steps between two actor updates all sample from the same actor.

        :param obs: observations, shape ``(S, B, *obs_shape)`` (each entry's, for Dict observations)
        :param subnets: one subnet index per step (``S`` ints); ``None`` for a dense actor
        :return: actions ``(S, B, action_dim)`` and their log-probabilities ``(S, B)``
        """
        first = next(iter(obs.values())) if isinstance(obs, dict) else obs
        steps, batch = first.shape[:2]
        flat = map_observations(lambda t: t.reshape(steps * batch, *t.shape[2:]), obs)
        features = self.extract_features(flat, self.features_extractor)
        if subnets is None:
            out, latent = self.mlp.forward_with_latent(features)
        else:
            out, latent = self.mlp.forward_with_latent(features.view(steps, batch, -1), subnets)
        # SB3's distribution sums log-probabilities over dim 1: give it (S * B, action_dim)
        mean, log_std, latent_sde = self._params(out.reshape(steps * batch, -1), latent.reshape(steps * batch, -1))
        actions, log_prob = self._member_log_prob(mean, log_std, latent_sde)
        return actions.view(steps, batch, -1), log_prob.view(steps, batch)

    def reset_noise(self, batch_size: int = 1) -> None:
        """
        gSDE: draw new exploration matrices, one per env of ``batch_size`` (SB3's ``Actor.reset_noise``).

        :param batch_size: number of exploration matrices (the envs of a rollout; 1 for training)
        """
        if not isinstance(self.action_dist, StateDependentNoiseDistribution):
            raise ValueError("reset_noise() is only available with gSDE (use_sde=True)")
        self.action_dist.sample_weights(self.log_std, batch_size=batch_size)

    def get_std(self) -> th.Tensor:
        """gSDE: the std of the exploration matrices' entries (SB3's ``Actor.get_std``)."""
        if not isinstance(self.action_dist, StateDependentNoiseDistribution):
            raise ValueError("get_std() is only available with gSDE (use_sde=True)")
        return self.action_dist.get_std(self.log_std)

    def forward(self, obs: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        members: th.Tensor | None = None  # the dense actor's one member
        if self.acting is not None:
            members = self.acting.members(batch_size(obs), deterministic)
            if members is None:  # the mean of every subnet's deterministic action
                mean, _, _ = self.dist_params(obs, None)
                return th.tanh(mean).mean(dim=0)
        elif self.has_subnets:  # infinitely many subnets: fresh masks, one per observation
            self.mlp.resample_masks_()
            members = th.arange(batch_size(obs)) % self.n_members
        mean, log_std, latent = self.dist_params(obs, members)
        if isinstance(self.action_dist, StateDependentNoiseDistribution):
            # gSDE: each env's noise from its exploration matrix and its subnet's latent features
            assert latent is not None, "gSDE needs the latent features"
            return self.action_dist.actions_from_params(mean[0], log_std, latent[0], deterministic=deterministic)
        return self.action_dist.actions_from_params(mean[0], log_std[0], deterministic=deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self(observation, deterministic)


class EnsembleSACPolicy(SACPolicy):
    """
    SAC policy whose actor and critic are ensembles evaluated in batched passes.

    :param observation_space: observation space (a ``Box``)
    :param action_space: action space (a ``Box``)
    :param lr_schedule: learning-rate schedule
    :param net_arch: hidden layer sizes, a list for both or ``dict(pi=[...], qf=[...])``
    :param activation_fn: activation of the hidden layers
    :param n_critics: number of independent critics (ignored when ``critic_subnets`` is given)
    :param critic_subnets: ``(subnets, sparsity)``: one critic network holding that many subnets
    :param actor_subnets: ``(subnets, sparsity)`` for a subnet actor, ``None`` for a dense actor
    :param layer_norm: layer normalisation in the hidden layers of actor and critic
    :param actor_layer_norm: layer normalisation in the actor (``None``: as ``layer_norm``)
    :param dropout: dropout probability in the critic's hidden layers (DroQ)
    :param eval_subnets: what a subnet actor's ``predict`` uses outside training rollouts (see :class:`EnsembleActor`)
    :param init: weight initialisation of actor and critic: ``"torch"`` (torch.nn.Linear's, as SB3) or ``"xavier"``
        (Xavier-uniform weights, zero biases, as REDQ's and DroQ's reference code)
    :param features_extractor_class: features extractor (``None``: the class's :attr:`default_features_extractor`:
        flattening, SB3's ``NatureCNN`` for the ``CnnPolicy`` variants, ``CombinedExtractor`` for ``MultiInputPolicy``);
        the masks and the ensemble members are in the MLP after it: the critic's members share one extractor, as SB3's
        critics do
    :param features_extractor_kwargs: its keyword arguments
    :param share_features_extractor: the critic uses the actor's features extractor, trained by the actor's loss only
        (SB3's SAC option; default False: actor and critic have their own)
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: optimizer of actor and critic
    :param optimizer_kwargs: its keyword arguments (default: the fused implementation of Adam)
    :param use_sde: gSDE exploration (SB3's; see :class:`EnsembleActor`); set by the algorithm's ``use_sde``
    :param log_std_init: gSDE: initial value of the log-std parameter
    :param use_expln: gSDE: ``expln`` instead of ``exp`` for the std
    :param clip_mean: gSDE: clip the mean action to ``[-clip_mean, clip_mean]`` before the tanh (0: no clipping)
    :param full_std: gSDE: one std per latent feature and action dimension (SB3's ``Actor`` default), else per feature
    :param kwargs: nothing else: an unknown argument is refused by name
    """

    #: the features extractor when none is given (what distinguishes the MlpPolicy, CnnPolicy and MultiInputPolicy)
    default_features_extractor: ClassVar[type[BaseFeaturesExtractor]] = FlattenExtractor
    actor: EnsembleActor  # type: ignore[assignment]
    critic: EnsembleCritic  # type: ignore[assignment]
    critic_target: EnsembleCritic  # type: ignore[assignment]

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        n_critics: int = 2,
        critic_subnets: SubnetSpec | None = None,
        actor_subnets: SubnetSpec | None = None,
        layer_norm: bool = False,
        actor_layer_norm: bool | None = None,
        dropout: float = 0.0,
        eval_subnets: EvalSubnets = "mean",
        init: Init = "torch",
        features_extractor_class: type[BaseFeaturesExtractor] | None = None,
        features_extractor_kwargs: dict[str, Any] | None = None,
        share_features_extractor: bool = False,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        use_sde: bool = False,
        log_std_init: float = -3,
        use_expln: bool = False,
        clip_mean: float = 2.0,
        full_std: bool = True,
        **kwargs: Any,
    ) -> None:
        check_policy_args(observation_space, action_space, net_arch, n_critics, layer_norm, dropout, eval_subnets, kwargs)
        check_gsde_args(
            use_sde=use_sde, log_std_init=log_std_init, use_expln=use_expln, clip_mean=clip_mean, full_std=full_std
        )
        if not isinstance(share_features_extractor, bool):
            raise ValueError(f"share_features_extractor={share_features_extractor!r} is not allowed: use True or False")
        features_extractor_class = features_extractor_class or self.default_features_extractor
        if isinstance(observation_space, spaces.Dict) and issubclass(features_extractor_class, FlattenExtractor):
            raise ValueError(
                f"observation_space={observation_space} needs a features extractor for Dict observations: "
                f"use the 'MultiInputPolicy' (not {type(self).__name__} with {features_extractor_class.__name__})"
            )
        if init not in INITS:
            raise ValueError(f"init={init!r} is not allowed: use one of {INITS}")
        if actor_layer_norm is not None and not isinstance(actor_layer_norm, bool):
            raise ValueError(f"actor_layer_norm={actor_layer_norm!r} is not allowed: use True, False or None")
        if optimizer_kwargs is None and optimizer_class in (th.optim.Adam, th.optim.AdamW):
            optimizer_kwargs = {"fused": True}
        # read by make_actor / make_critic, which SACPolicy.__init__ calls
        self._ensemble_kwargs: dict[str, Any] = dict(
            n_critics=n_critics,
            critic_subnets=critic_subnets,
            actor_subnets=actor_subnets,
            layer_norm=layer_norm,
            actor_layer_norm=actor_layer_norm,
            dropout=dropout,
            init=init,
            full_std=full_std,
        )
        self._eval_subnets: EvalSubnets = eval_subnets  # read by make_actor; afterwards the actor owns it
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            net_arch=net_arch,
            activation_fn=activation_fn,
            features_extractor_class=features_extractor_class,
            features_extractor_kwargs=features_extractor_kwargs,
            normalize_images=normalize_images,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            n_critics=n_critics,
            share_features_extractor=share_features_extractor,
            use_sde=use_sde,
            log_std_init=log_std_init,
            use_expln=use_expln,
            clip_mean=clip_mean,
        )

    def _build(self, lr_schedule: Schedule) -> None:
        super()._build(lr_schedule)
        # the target critic's subnet k is the critic's subnet k: it uses the critic's masks (one owner, one tensor)
        for target_layer, layer in zip(self.critic_target.q_net.linears, self.critic.q_net.linears):
            if isinstance(layer, MaskedLinear) and isinstance(target_layer, MaskedLinear):
                target_layer.subnet_masks = layer.subnet_masks

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> EnsembleActor:  # type: ignore[override]
        kwargs = self._update_features_extractor(self.actor_kwargs, features_extractor)  # SB3's, gSDE's included
        layer_norm = self._ensemble_kwargs["actor_layer_norm"]
        return EnsembleActor(
            **kwargs,
            subnet_spec=self._ensemble_kwargs["actor_subnets"],
            layer_norm=self._ensemble_kwargs["layer_norm"] if layer_norm is None else layer_norm,
            eval_subnets=self._eval_subnets,
            init=self._ensemble_kwargs["init"],
            full_std=self._ensemble_kwargs["full_std"],
        ).to(self.device)

    def make_critic(self, features_extractor: BaseFeaturesExtractor | None = None) -> EnsembleCritic:  # type: ignore[override]
        kwargs = self._update_features_extractor(self.critic_kwargs, features_extractor)
        kwargs.update(
            subnet_spec=self._ensemble_kwargs["critic_subnets"],
            layer_norm=self._ensemble_kwargs["layer_norm"],
            dropout=self._ensemble_kwargs["dropout"],
            init=self._ensemble_kwargs["init"],
        )
        return EnsembleCritic(**kwargs).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(self._ensemble_kwargs, eval_subnets=self.actor.eval_subnets)
        return data

    def set_training_mode(self, mode: bool) -> None:
        super().set_training_mode(mode)
        # DroQ: dropout stays active in the target critic during training
        if self._ensemble_kwargs["dropout"] > 0:
            self.critic_target.set_training_mode(mode)

    @th.no_grad()
    def reset_parameters(self) -> None:
        """Re-initialise actor and critic (masks are kept; gSDE's log-std to ``log_std_init``) and copy the critic into
        the target critic."""
        for module in (*self.actor.modules(), *self.critic.modules()):
            if isinstance(module, (MemberLinear, MemberLayerNorm)):
                module.reset_parameters()
        if self.actor.use_sde:
            self.actor.log_std.fill_(self.actor.log_std_init)
        self.critic_target.load_state_dict(self.critic.state_dict())

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        if self.actor.acting is not None:  # episode starts decide when a per-episode subnet is drawn
            self.actor.acting.begin_predict(None if episode_start is None else np.atleast_1d(episode_start), deterministic)
        return super().predict(observation, state, episode_start, deterministic)


class PolicyFamily(NamedTuple):
    """A policy class and its variants for image and ``Dict`` observations, as SB3's ``MlpPolicy`` family."""

    mlp: type[EnsembleSACPolicy]
    cnn: type[EnsembleSACPolicy]
    multi_input: type[EnsembleSACPolicy]

    def aliases(self) -> dict[str, type[BasePolicy]]:
        """The algorithm's ``policy_aliases``: ``"MlpPolicy"``, ``"CnnPolicy"``, ``"MultiInputPolicy"``."""
        return {"MlpPolicy": self.mlp, "CnnPolicy": self.cnn, "MultiInputPolicy": self.multi_input}


def policy_family(mlp: type[EnsembleSACPolicy], prefix: str, shared: str = "") -> PolicyFamily:
    """
    ``mlp`` with its two variants: SB3's ``NatureCNN`` and ``CombinedExtractor`` as the default features extractors,
    named ``<prefix>CnnPolicy`` and ``<prefix>MultiInputPolicy`` in ``mlp``'s module (bind them there under those names:
    saved models name their policy class by module and name).

    :param shared: what the docstrings add about the features extractor (OMNet's: dense and shared by the subnets)
    """
    variants = []
    for kind, extractor, observations in (("Cnn", NatureCNN, "image"), ("MultiInput", CombinedExtractor, "``Dict``")):
        name = f"{prefix}{kind}Policy"
        doc = f":class:`{mlp.__name__}` for {observations} observations (SB3's ``{extractor.__name__}``{shared})."
        body = {"default_features_extractor": extractor, "__module__": mlp.__module__, "__qualname__": name, "__doc__": doc}
        variants.append(cast(type[EnsembleSACPolicy], type(name, (mlp,), body)))
    return PolicyFamily(mlp, variants[0], variants[1])


class ConfiguredEnsemblePolicy(EnsembleSACPolicy):
    """An :class:`EnsembleSACPolicy` whose subclasses only change defaults, listed in ``defaults``."""

    defaults: ClassVar[dict[str, Any]] = {}

    def __init__(self, observation_space: spaces.Space, action_space: spaces.Box, lr_schedule: Schedule, **kwargs: Any):
        super().__init__(observation_space, action_space, lr_schedule, **{**self.defaults, **kwargs})


ENSEMBLE_POLICIES = policy_family(EnsembleSACPolicy, "Ensemble")
EnsembleCnnPolicy, EnsembleMultiInputPolicy = ENSEMBLE_POLICIES.cnn, ENSEMBLE_POLICIES.multi_input


def check_policy_args(
    observation_space: spaces.Space,
    action_space: spaces.Space,
    net_arch: Any,
    n_critics: Any,
    layer_norm: Any,
    dropout: Any,
    eval_subnets: Any,
    unknown: dict[str, Any],
) -> None:
    """Raise ``ValueError`` naming the first argument an :class:`EnsembleSACPolicy` cannot use."""
    if not isinstance(action_space, spaces.Box):
        raise ValueError(f"action_space={action_space} is not supported: this policy needs a continuous Box action space")
    check_observation_space(observation_space)
    if not np.all(np.isfinite(action_space.low)) or not np.all(np.isfinite(action_space.high)):
        raise ValueError(f"action_space={action_space} is not supported: a squashed Gaussian actor needs finite bounds")
    arches = list(net_arch.values()) if isinstance(net_arch, dict) else [net_arch]
    for arch in arches:
        if arch is not None and (
            not isinstance(arch, (list, tuple))
            or not all(isinstance(h, int) and not isinstance(h, bool) and h > 0 for h in arch)
        ):
            raise ValueError(f"net_arch={net_arch!r} is not allowed: use a list of positive ints, or dict(pi=[...], qf=[...])")
    if isinstance(net_arch, dict) and set(net_arch) != {"pi", "qf"}:
        raise ValueError(f"net_arch={net_arch!r} is not allowed: a dict needs exactly the keys 'pi' and 'qf'")
    check_int("n_critics", n_critics)
    if not isinstance(layer_norm, bool):
        raise ValueError(f"layer_norm={layer_norm!r} is not allowed: use True or False")
    if isinstance(dropout, bool) or not isinstance(dropout, (int, float)) or not 0.0 <= dropout < 1.0:
        raise ValueError(f"dropout={dropout!r} is not allowed: use a number with 0 <= dropout < 1")
    if eval_subnets not in EVAL_SUBNETS:
        raise ValueError(f"eval_subnets={eval_subnets!r} is not allowed: use one of {EVAL_SUBNETS}")
    for key, value in unknown.items():
        raise ValueError(f"unknown policy argument {key}={value!r}")


def check_gsde_args(**args: Any) -> None:
    """Raise ``ValueError`` naming the first gSDE argument of an :class:`EnsembleSACPolicy` that is out of range."""
    for name in ("use_sde", "use_expln", "full_std"):
        if not isinstance(args[name], bool):
            raise ValueError(f"{name}={args[name]!r} is not allowed: use True or False")
    for name, low in (("log_std_init", -np.inf), ("clip_mean", 0.0)):
        value = args[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value < low:
            raise ValueError(f"{name}={value!r} is not allowed: use a finite number" + (" >= 0" if low == 0 else ""))


#: the observation spaces SB3's preprocessing handles
OBSERVATION_SPACES = (spaces.Box, spaces.Discrete, spaces.MultiDiscrete, spaces.MultiBinary, spaces.Dict)


def check_observation_space(observation_space: spaces.Space) -> None:
    """Raise ``ValueError`` for an observation space these policies cannot take (SB3's SAC takes the same)."""
    subspaces = observation_space.spaces.values() if isinstance(observation_space, spaces.Dict) else [observation_space]
    for space in subspaces:
        if not isinstance(space, OBSERVATION_SPACES) or isinstance(space, spaces.Dict):  # a Dict in a Dict
            names = ", ".join(s.__name__ for s in OBSERVATION_SPACES)
            raise ValueError(
                f"observation_space={observation_space} is not supported: use {names} (a Dict of the others, not nested)"
            )
