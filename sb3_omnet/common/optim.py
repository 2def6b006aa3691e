"""Optimizer helpers for the training step: subnet-restricted steps and in-place Polyak averaging."""

import torch as th
from torch import nn

from sb3_omnet.common.masks import SubnetMasks


@th.no_grad()
def subnet_step(optimizer: th.optim.Optimizer, masked: list[tuple[nn.Parameter, SubnetMasks]], subnet: th.Tensor) -> None:
    """
    ``optimizer.step()``, restricted on masked weights to the entries inside subnet ``subnet``.

    Adam moves a weight whose gradient is zero (through its moment estimates); here every masked weight
    entry outside the subnet keeps its value and its optimizer state (moments) as before the step, so
    "train one subnet" changes exactly that subnet's weights. Unmasked parameters (biases, LayerNorm)
    take the ordinary step.

    :param optimizer: optimizer over (at least) the masked weights
    :param masked: each masked weight with its masks
    :param subnet: index of the trained subnet, shape ``(1,)``
    """
    saved = []
    for weight, masks in masked:
        state = optimizer.state.get(weight, {})
        moments = {k: v.clone() for k, v in state.items() if isinstance(v, th.Tensor) and v.shape == weight.shape}
        saved.append((weight, masks.select(subnet)[0], weight.clone(), moments))
    optimizer.step()
    for weight, keep, old_weight, old_moments in saved:
        weight.copy_(th.where(keep, weight, old_weight))
        for key, value in optimizer.state[weight].items():
            if isinstance(value, th.Tensor) and value.shape == weight.shape:
                # a state created by this very step started from zeros
                old = old_moments.get(key)
                value.copy_(th.where(keep, value, old if old is not None else th.zeros_like(value)))


@th.no_grad()
def polyak_update_(target: list[th.Tensor], source: list[th.Tensor], tau: float) -> None:
    """In place, in one fused call: ``target <- (1 - tau) * target + tau * source``."""
    th._foreach_lerp_(target, source, tau)
