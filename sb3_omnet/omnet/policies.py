"""OMNet's networks: ONE critic network and one actor network, each holding N masked subnetworks."""

import warnings
from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import Schedule

from sb3_omnet.core.layers import MaskedLinear
from sb3_omnet.core.masks import check_subnet_config
from sb3_omnet.core.policies import EnsembleSACPolicy, policy_family


class OMNetSACPolicy(EnsembleSACPolicy):
    """
    OMNet policy for SAC: one critic and one actor, each with ``subnets`` frozen Bernoulli(1 - sparsity)
    masks over every Linear weight matrix (biases and LayerNorm parameters are shared by all subnets).

    :param observation_space: observation space (a ``Box``)
    :param action_space: action space (a ``Box``)
    :param lr_schedule: learning-rate schedule
    :param subnets: number of subnets (int >= 2), or ``None`` for a fresh random mask at every forward
        pass (the paper's "one is infinity" ablation)
    :param sparsity: probability that a weight is outside a subnet, ``0 <= sparsity < 1``
    :param subnet_actor: True: the actor is an OMNet too; False: a dense actor ("OMNet as value network only")
    :param layer_norm: layer normalisation in the hidden layers of actor and critic (``actor_layer_norm``, one of the
        kwargs, sets the actor's apart: ``layer_norm=True, actor_layer_norm=False`` puts it in the critic only)
    :param mask_critic_actions: True (the paper's): the masks cover every weight of the critic's first layer, those
        of the action inputs included; False: every critic subnet sees the actions through all of their weights (an
        ablation, issue 71; not with ``subnets=None``, whose masks are redrawn at every pass)
    :param kwargs: the other arguments of :class:`~sb3_omnet.core.policies.EnsembleSACPolicy`: ``net_arch``
        (default ``[256, 256]``), ``activation_fn``, ``eval_subnets`` (what ``predict`` uses outside training
        rollouts: ``"mean"``, ``"per_episode"`` or ``"current"``), ``optimizer_class``, ``optimizer_kwargs``, ...;
        ``n_subnets``, the former name of ``subnets``, is still read (models saved with it load) with a
        ``DeprecationWarning``
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        subnets: int | None = 5,
        sparsity: float = 0.5,
        subnet_actor: bool = True,
        layer_norm: bool = True,
        mask_critic_actions: bool = True,
        **kwargs: Any,
    ) -> None:
        if "n_subnets" in kwargs:
            old = kwargs.pop("n_subnets")
            if subnets not in (5, old):
                raise ValueError(f"subnets={subnets!r} and n_subnets={old!r}: the same parameter twice, give subnets only")
            subnets = old
            warnings.warn("n_subnets is now called subnets: give subnets=...", DeprecationWarning, stacklevel=2)
        check_subnet_config(subnets, sparsity)
        if not isinstance(subnet_actor, bool):
            raise ValueError(f"subnet_actor={subnet_actor!r} is not allowed: use True or False")
        if not isinstance(mask_critic_actions, bool) or (subnets is None and not mask_critic_actions):
            raise ValueError(
                f"mask_critic_actions={mask_critic_actions!r} is not allowed: use True or False (False needs fixed subnets)"
            )
        self.mask_critic_actions = mask_critic_actions
        n_critics = kwargs.pop("n_critics", 1)
        if n_critics != 1:
            raise ValueError(f"n_critics={n_critics!r} is not allowed: OMNet has ONE critic network (use subnets)")
        self.subnets, self.sparsity, self.subnet_actor = subnets, float(sparsity), subnet_actor
        subnet_spec = (subnets, float(sparsity))
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            n_critics=1,
            critic_subnets=subnet_spec,
            actor_subnets=subnet_spec if subnet_actor else None,
            layer_norm=layer_norm,
            **kwargs,
        )

    def _build(self, lr_schedule: Schedule) -> None:
        super()._build(lr_schedule)
        if not self.mask_critic_actions:  # the target critic holds the same masks (one tensor)
            first = self.critic.q_net.linears[0]
            assert isinstance(first, MaskedLinear)
            with th.no_grad():
                first.subnet_masks.masks[:, self.critic.features_dim :] = 1.0

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        for key in ("n_critics", "critic_subnets", "actor_subnets", "dropout"):
            data.pop(key, None)
        if data.get("actor_layer_norm") is None:
            data.pop("actor_layer_norm", None)
        data.update(subnets=self.subnets, sparsity=self.sparsity, subnet_actor=self.subnet_actor,
                    mask_critic_actions=self.mask_critic_actions)  # fmt: skip
        return data


OMNET_POLICIES = policy_family(OMNetSACPolicy, "OMNet", shared=", dense and shared by the subnets")
OMNetCnnPolicy, OMNetMultiInputPolicy = OMNET_POLICIES.cnn, OMNET_POLICIES.multi_input

MlpPolicy = OMNetSACPolicy
