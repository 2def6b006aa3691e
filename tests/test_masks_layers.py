import math

import pytest
import torch as th

from sb3_omnet.common.layers import EnsembleMLP, MaskedLinear
from sb3_omnet.common.masks import SubnetMasks
from tests.conftest import reference_forward


@pytest.mark.parametrize("sparsity", [0.0, 0.3, 0.5, 0.9])
def test_mask_density_within_binomial_bounds(sparsity):
    th.manual_seed(0)
    masks = SubnetMasks((256, 256), n_subnets=5, sparsity=sparsity).masks
    assert masks.dtype == th.bool and masks.shape == (5, 256, 256)
    n, p = 256 * 256, 1.0 - sparsity
    std = math.sqrt(n * p * (1 - p))
    for k in range(5):
        assert abs(masks[k].sum().item() - n * p) <= 5 * std + 1e-9
    # independent masks: two subnets share a weight with probability (1 - S)^2
    shared = (masks[0] & masks[1]).sum().item()
    q = p * p
    assert abs(shared - n * q) <= 5 * math.sqrt(n * q * (1 - q)) + 1e-9


def test_masks_are_buffers_not_parameters():
    layer = MaskedLinear(8, 4, n_subnets=3, sparsity=0.5)
    names = {name for name, _ in layer.named_parameters()}
    assert names == {"weight", "bias"}
    assert "subnet_masks.masks" in layer.state_dict()


def test_masks_follow_the_seed():
    th.manual_seed(3)
    a = SubnetMasks((16, 16), 4, 0.5).masks
    th.manual_seed(3)
    b = SubnetMasks((16, 16), 4, 0.5).masks
    th.manual_seed(4)
    c = SubnetMasks((16, 16), 4, 0.5).masks
    assert th.equal(a, b) and not th.equal(a, c)


@pytest.mark.parametrize("subnets", [(5, 0.5), None])
@pytest.mark.parametrize("layer_norm", [True, False])
def test_batched_members_match_one_by_one(subnets, layer_norm):
    th.manual_seed(0)
    net = EnsembleMLP(6, 3, [32, 16], n_members=4, subnets=subnets, layer_norm=layer_norm)
    if layer_norm:  # non-trivial affine parameters, so a wrong member's row would show
        for norm in net.norms:
            th.nn.init.normal_(norm.weight)
            th.nn.init.normal_(norm.bias)
    x = th.randn(10, 6)
    out = net(x)
    assert out.shape == (net.n_members, 10, 3)
    for k in range(net.n_members):
        th.testing.assert_close(out[k], reference_forward(net, k, x))
    members = th.tensor([3, 1])
    th.testing.assert_close(net(x, members), out[members])
    # one input per member
    xs = th.randn(2, 10, 6)
    per_member = net(xs, members)
    for row, k in enumerate(members.tolist()):
        th.testing.assert_close(per_member[row], reference_forward(net, k, xs[row]))


def test_gradient_of_one_subnet_stays_inside_its_mask():
    th.manual_seed(0)
    net = EnsembleMLP(5, 1, [16], subnets=(4, 0.5))
    net(th.randn(7, 5), th.tensor([2])).sum().backward()
    for linear in net.linears:
        outside = ~linear.subnet_masks.masks[2]
        assert linear.weight.grad[outside].abs().max() == 0
        assert linear.weight.grad[~outside].abs().sum() > 0


def test_detached_pass_gives_gradient_to_inputs_only():
    net = EnsembleMLP(5, 1, [16], subnets=(4, 0.5), layer_norm=True)
    x = th.randn(7, 5, requires_grad=True)
    net(x, detach=True).mean().backward()
    assert x.grad is not None and x.grad.abs().sum() > 0
    assert all(p.grad is None for p in net.parameters())


def test_resample_redraws_masks():
    masks = SubnetMasks((32, 32), None, 0.5)
    assert masks.infinite and masks.n_masks == 5
    before = masks.masks.clone()
    masks.resample_()
    assert not th.equal(before, masks.masks)
