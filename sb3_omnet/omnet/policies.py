"""OMNet's networks: ONE critic network and one actor network, each holding N masked subnetworks."""

from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor
from stable_baselines3.common.type_aliases import Schedule
from torch import nn

from sb3_omnet.common.masks import check_subnet_config
from sb3_omnet.common.policies import EnsembleSACPolicy, EvalSubnets


class OMNetSACPolicy(EnsembleSACPolicy):
    """
    OMNet policy for SAC: one critic and one actor, each with ``n_subnets`` frozen Bernoulli(1 - sparsity)
    masks over every Linear weight matrix (biases and LayerNorm parameters are shared by all subnets).

    :param observation_space: observation space (a ``Box``)
    :param action_space: action space (a ``Box``)
    :param lr_schedule: learning-rate schedule
    :param net_arch: hidden layer sizes (default ``[256, 256]``), or ``dict(pi=[...], qf=[...])``
    :param activation_fn: activation of the hidden layers
    :param n_subnets: number of subnets (int >= 2), or ``None`` for a fresh random mask at every forward
        pass (the paper's "one is infinity" ablation)
    :param sparsity: probability that a weight is outside a subnet, ``0 <= sparsity < 1``
    :param subnet_actor: True: the actor is an OMNet too; False: a dense actor ("OMNet as value network only")
    :param layer_norm: layer normalisation in the hidden layers of actor and critic
    :param eval_subnets: what ``predict`` uses outside training rollouts: ``"mean"`` (mean of all subnets'
        deterministic actions), ``"per_episode"`` (one random subnet per episode) or ``"current"`` (``actor.subnet``)
    :param features_extractor_class: features extractor (flattening by default)
    :param features_extractor_kwargs: its keyword arguments
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: optimizer of actor and critic
    :param optimizer_kwargs: its keyword arguments (default: the fused implementation of Adam)
    :param kwargs: SB3 ``SACPolicy`` arguments this policy rejects unless left at their defaults
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        n_subnets: int | None = 5,
        sparsity: float = 0.5,
        subnet_actor: bool = True,
        layer_norm: bool = True,
        eval_subnets: EvalSubnets = "mean",
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        **kwargs: Any,
    ) -> None:
        check_subnet_config(n_subnets, sparsity)
        if not isinstance(subnet_actor, bool):
            raise ValueError(f"subnet_actor={subnet_actor!r} is not allowed: use True or False")
        kwargs.pop("n_critics", None)  # OMNet has ONE critic network by construction
        self.n_subnets, self.sparsity, self.subnet_actor = n_subnets, float(sparsity), subnet_actor
        subnets = (n_subnets, float(sparsity))
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            net_arch=net_arch,
            activation_fn=activation_fn,
            n_critics=1,
            critic_subnets=subnets,
            actor_subnets=subnets if subnet_actor else None,
            layer_norm=layer_norm,
            eval_subnets=eval_subnets,
            features_extractor_class=features_extractor_class,
            features_extractor_kwargs=features_extractor_kwargs,
            normalize_images=normalize_images,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            **kwargs,
        )

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        for key in ("n_critics", "critic_subnets", "actor_subnets", "actor_layer_norm", "dropout"):
            data.pop(key, None)
        data.update(n_subnets=self.n_subnets, sparsity=self.sparsity, subnet_actor=self.subnet_actor)
        return data


MlpPolicy = OMNetSACPolicy
