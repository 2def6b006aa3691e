"""
Ensemble building blocks whose members are evaluated in one batched matmul.

An ensemble member is either a set of weights of its own (:class:`StackedLinear`: SAC's two critics,
REDQ's ten) or a masked view of one shared weight matrix (:class:`MaskedLinear`: OMNet's subnets).
:class:`EnsembleMLP` stacks either kind into an MLP evaluated for K members at once:
inputs of shape ``(B, in)`` (the same input for every member) or ``(K, B, in)`` (one input per member),
outputs of shape ``(K, B, out)``.
"""

import inspect
import math
from itertools import pairwise
from typing import Literal, cast

import torch as th
from torch import nn
from torch.nn import functional as F

from sb3_omnet.core.masks import Members, SubnetMasks, select_members

#: ``"torch"``: torch.nn.Linear's initialisation (SB3's MLPs); ``"xavier"``: Xavier-uniform weights (gain 1) and
#: zero biases, the initialisation of REDQ's and DroQ's reference code
Init = Literal["torch", "xavier"]
INITS = ("torch", "xavier")


def _uniform_(tensor: th.Tensor, fan_in: int) -> th.Tensor:
    # the same initialisation as torch.nn.Linear (and so as SB3's MLPs), for weights and biases
    bound = 1.0 / math.sqrt(fan_in) if fan_in > 0 else 0.0
    return nn.init.uniform_(tensor, -bound, bound)


class MemberLinear(nn.Module):
    """
    A linear layer with one weight matrix per ensemble member, possibly shared.

    ``init`` (see :data:`Init`) is how :meth:`reset_parameters` draws the weights; ``heads`` says that the
    output is that many equal heads side by side (SB3's actor: mean and log-std), each initialised as a layer
    of its own, so that Xavier's fan-out is one head's.
    """

    in_features: int
    out_features: int
    init: Init = "torch"
    heads: int = 1

    weight: nn.Parameter
    bias: nn.Parameter

    @property
    def n_members(self) -> int:
        raise NotImplementedError

    @th.no_grad()
    def reset_parameters(self) -> None:
        """Draw fresh weights and biases (masks, if any, are kept)."""
        if self.init == "xavier":  # the dense layer's fans, whether its members are stacked or masked views
            bound = math.sqrt(6.0 / (self.in_features + self.out_features // self.heads))
            nn.init.uniform_(self.weight, -bound, bound)
            nn.init.zeros_(self.bias)
            return
        _uniform_(self.weight, self.in_features)
        _uniform_(self.bias, self.in_features)

    def member_params(self, members: Members, detach: bool = False) -> tuple[th.Tensor, th.Tensor]:
        """
        :param members: member indices (``K`` of them, see :data:`~sb3_omnet.core.masks.Members`); ``None`` for all
        :param detach: return the parameters cut from the autograd graph
        :return: weights of shape ``(K, in, out)`` and biases broadcastable to ``(K, 1, out)``; for a single
            member, a plain ``(in, out)`` matrix and a ``(1, out)`` bias (no batch dimension to reduce in backward)
        """
        raise NotImplementedError

    def forward(self, x: th.Tensor, members: Members = None, detach: bool = False) -> th.Tensor:
        """
        :param x: inputs, ``(B, in)`` for all members or ``(K, B, in)`` with one slice per member
        :return: outputs of shape ``(K, B, out)``
        """
        out = self.transform(x, members, detach)
        return out.unsqueeze(0) if out.dim() == 2 else out

    def transform(self, x: th.Tensor, members: Members = None, detach: bool = False) -> th.Tensor:
        """:meth:`forward`, but a single member's output keeps the shape ``(B, out)``: no view to make and undo per layer."""
        weight, bias = self.member_params(members, detach)
        if weight.dim() == 2:  # one member: a plain matrix product is the fastest kernel
            return th.addmm(bias, x if x.dim() == 2 else x[0], weight)
        if x.dim() == 2:  # one input for all members: a view of it per member, one fused multiply-add
            x = x.expand(weight.shape[0], *x.shape)
        return th.baddbmm(bias, x, weight)


class StackedLinear(MemberLinear):
    """
    ``n_members`` independent linear layers, their weights stacked into one ``(E, in, out)`` tensor.

    :param in_features: input size
    :param out_features: output size
    :param n_members: number of independent members (1 gives an ordinary dense layer)
    :param init: weight initialisation (:data:`Init`)
    :param heads: equal output heads side by side, each initialised as a layer of its own
    """

    def __init__(self, in_features: int, out_features: int, n_members: int = 1, init: Init = "torch", heads: int = 1) -> None:
        super().__init__()
        self.in_features, self.out_features, self.init, self.heads = in_features, out_features, init, heads
        self.weight = nn.Parameter(th.empty(n_members, in_features, out_features))
        self.bias = nn.Parameter(th.empty(n_members, 1, out_features))
        self.reset_parameters()

    @property
    def n_members(self) -> int:
        return self.weight.shape[0]

    def member_params(self, members: Members, detach: bool = False) -> tuple[th.Tensor, th.Tensor]:
        weight, bias = (self.weight.detach(), self.bias.detach()) if detach else (self.weight, self.bias)
        if self.n_members == 1 and (members is None or len(members) == 1):
            return weight.view(self.in_features, self.out_features), bias.view(1, self.out_features)
        weight, bias = select_members(weight, members), select_members(bias, members)
        return (weight[0], bias[0]) if weight.shape[0] == 1 else (weight, bias)

    def extra_repr(self) -> str:
        sizes = f"in_features={self.in_features}, out_features={self.out_features}"
        return f"{sizes}, n_members={self.n_members}, init={self.init}"


class MaskedLinear(MemberLinear):
    """
    One linear layer holding N subnetworks: member k uses the weight ``W * m_k`` for a frozen binary mask
    ``m_k`` (:class:`SubnetMasks`). The bias is shared by all subnets; only weights are masked (as in the
    authors' sparse-RL code), so a gradient through member k reaches exactly the weights inside ``m_k``.

    :param in_features: input size
    :param out_features: output size
    :param subnets: number of subnetworks, or ``None`` for a fresh mask at every forward pass
    :param sparsity: probability that a weight is outside a given subnet
    :param init: weight initialisation (:data:`Init`) of the shared weight matrix, with the dense layer's fans
    :param heads: equal output heads side by side, each initialised as a layer of its own
    """

    def __init__(
        self,
        in_features: int,
        out_features: int,
        subnets: int | None,
        sparsity: float,
        init: Init = "torch",
        heads: int = 1,
    ) -> None:
        super().__init__()
        self.in_features, self.out_features, self.init, self.heads = in_features, out_features, init, heads
        self.subnet_masks = SubnetMasks((in_features, out_features), subnets, sparsity)
        self.weight = nn.Parameter(th.empty(in_features, out_features))
        self.bias = nn.Parameter(th.empty(1, out_features))
        self.reset_parameters()

    @property
    def n_members(self) -> int:
        return self.subnet_masks.n_masks

    def member_params(self, members: Members, detach: bool = False) -> tuple[th.Tensor, th.Tensor]:
        weight, bias = (self.weight.detach(), self.bias.detach()) if detach else (self.weight, self.bias)
        if members is not None and len(members) > self.n_members:
            # more members than subnets (a subnet per gradient step or per sample, with repeats): mask the
            # weight once per subnet and copy rows, rather than copying masks and masking every row
            return select_members(weight * self.subnet_masks.select(None), members), bias
        masks = self.subnet_masks.select(members)
        return weight * (masks[0] if masks.shape[0] == 1 else masks), bias

    def extra_repr(self) -> str:
        return f"in_features={self.in_features}, out_features={self.out_features}, init={self.init}"


class MemberLayerNorm(nn.Module):
    """
    Layer normalisation over the last dimension with one affine transform per member, or one shared by all.

    :param features: normalised size
    :param n_members: number of affine transforms (1: shared by every member)
    """

    def __init__(self, features: int, n_members: int = 1) -> None:
        super().__init__()
        self.features = features
        self.weight = nn.Parameter(th.ones(n_members, 1, features))
        self.bias = nn.Parameter(th.zeros(n_members, 1, features))

    @th.no_grad()
    def reset_parameters(self) -> None:
        self.weight.fill_(1.0)
        self.bias.zero_()

    def forward(self, x: th.Tensor, members: Members = None, detach: bool = False) -> th.Tensor:
        weight, bias = (self.weight.detach(), self.bias.detach()) if detach else (self.weight, self.bias)
        if weight.shape[0] == 1:
            return F.layer_norm(x, (self.features,), weight.view(-1), bias.view(-1))
        weight, bias = select_members(weight, members), select_members(bias, members)
        if x.dim() == 2 and weight.shape[0] == 1:  # one member's (B, features) input
            return F.layer_norm(x, (self.features,), weight.view(-1), bias.view(-1))
        return th.addcmul(bias, F.layer_norm(x, (self.features,)), weight)


class EnsembleMLP(nn.Module):
    """
    An MLP whose ensemble members run in one batched pass. Hidden layers are
    Linear -> [Dropout] -> [LayerNorm] -> activation (DroQ's order); the output layer is linear.

    :param in_dim: input size
    :param out_dim: output size
    :param net_arch: hidden layer sizes
    :param n_members: number of independent members (ignored when ``subnet_spec`` is given)
    :param subnet_spec: ``(subnets, sparsity)`` to make the members masked views of one shared network
    :param layer_norm: add layer normalisation to every hidden layer
    :param dropout: dropout probability of every hidden layer (0 disables it)
    :param activation_fn: activation of the hidden layers
    :param init: weight initialisation (:data:`Init`)
    :param out_heads: the output is that many equal heads side by side, each initialised as a layer of its own
    """

    def __init__(
        self,
        in_dim: int,
        out_dim: int,
        net_arch: list[int],
        n_members: int = 1,
        subnet_spec: tuple[int | None, float] | None = None,
        layer_norm: bool = False,
        dropout: float = 0.0,
        activation_fn: type[nn.Module] = nn.ReLU,
        init: Init = "torch",
        out_heads: int = 1,
    ) -> None:
        super().__init__()
        sizes = [in_dim, *net_arch, out_dim]
        heads = [1] * len(net_arch) + [out_heads]
        if subnet_spec is None:
            linears: list[MemberLinear] = [
                StackedLinear(i, o, n_members, init, h) for (i, o), h in zip(pairwise(sizes), heads)
            ]
        else:
            linears = [MaskedLinear(i, o, *subnet_spec, init, h) for (i, o), h in zip(pairwise(sizes), heads)]
        self.linears = nn.ModuleList(linears)
        # shared networks share their LayerNorm too: one affine transform for all subnets
        norm_sets = n_members if subnet_spec is None else 1
        self.norms = nn.ModuleList([MemberLayerNorm(h, norm_sets) for h in net_arch]) if layer_norm else None
        self.dropout = float(dropout)
        # in place where the activation allows it: it always acts on a fresh intermediate that no backward needs
        inplace = "inplace" in inspect.signature(activation_fn).parameters
        self.activation = activation_fn(inplace=True) if inplace else activation_fn()

    @property
    def n_members(self) -> int:
        first: MemberLinear = self.linears[0]  # type: ignore[assignment]
        return first.n_members

    @property
    def masked(self) -> bool:
        """True when the members are masked views of one shared network (OMNet)."""
        return isinstance(self.linears[0], MaskedLinear)

    def masked_weights(self) -> list[tuple[nn.Parameter, SubnetMasks]]:
        """Each masked weight with its masks (empty for stacked members)."""
        return [(layer.weight, layer.subnet_masks) for layer in self.linears if isinstance(layer, MaskedLinear)]

    def resample_masks_(self) -> None:
        """Redraw every mask (infinite-subnet case)."""
        for _, masks in self.masked_weights():
            masks.resample_()

    def forward(self, x: th.Tensor, members: Members = None, detach: bool = False) -> th.Tensor:
        """
        :param x: inputs, ``(B, in)`` for all members or ``(K, B, in)`` with one slice per member
        :param members: member indices (``K`` of them); ``None`` for all members
        :param detach: use parameters cut from the autograd graph (gradients still flow to ``x``)
        :return: outputs of shape ``(K, B, out)``
        """
        return self.forward_with_latent(x, members, detach)[0]

    def hidden_activations(self, x: th.Tensor, members: Members = None) -> list[th.Tensor]:
        """:return: each hidden layer's output after its activation, ``(K, B, width)``, as :meth:`forward` computes them"""
        outputs = []
        for depth, linear in enumerate(cast("list[MemberLinear]", self.linears[:-1])):
            x = linear.transform(x, members)
            if self.dropout > 0.0:
                x = F.dropout(x, self.dropout, self.training)
            if self.norms is not None:
                x = self.norms[depth](x, members)
            x = self.activation(x)
            outputs.append(x.unsqueeze(0) if x.dim() == 2 else x)
        return outputs

    def forward_with_latent(self, x: th.Tensor, members: Members = None, detach: bool = False) -> tuple[th.Tensor, th.Tensor]:
        """
        :meth:`forward`, and the input of the output layer (the last hidden layer's activations: gSDE's latent features).

        :return: outputs ``(K, B, out)`` and latent features ``(K, B, net_arch[-1])`` (``(1, B, in)`` without hidden layers)
        """
        last = len(self.linears) - 1
        latent = x
        for depth, linear in enumerate(cast("list[MemberLinear]", self.linears)):
            if depth == last:
                latent = x
            x = linear.transform(x, members, detach)  # (B, out) for a single member: one unsqueeze, at the end
            if depth == last:
                break
            if self.dropout > 0.0:
                x = F.dropout(x, self.dropout, self.training)
            if self.norms is not None:
                x = self.norms[depth](x, members, detach)
            x = self.activation(x)
        return (x.unsqueeze(0) if x.dim() == 2 else x), (latent.unsqueeze(0) if latent.dim() == 2 else latent)
