"""The two OMNet knobs of issue 71's step 4c: layer norm in one of the two networks, and critic masks that keep the
action-input columns whole; each shapes the networks as it says, survives save and load, and refuses what it cannot do."""

import pytest
import torch as th

from sb3_omnet import OMNetSAC


def make(**policy_kwargs):
    return OMNetSAC("OMNetSACPolicy", "Pendulum-v1", learning_starts=20, gradient_steps=1, batch_size=8, seed=0,
                    policy_kwargs=dict(net_arch=[16, 16], **policy_kwargs))  # fmt: skip


def test_unmasked_action_columns_reach_every_critic_subnet_and_the_rest_stay_sparse(tmp_path):
    model = make(mask_critic_actions=False)
    masks = model.critic.q_net.linears[0].subnet_masks.masks  # (subnets, inputs, units)
    obs_dim = model.critic.features_dim
    assert th.all(masks[:, obs_dim:] == 1) and 0.3 < masks[:, :obs_dim].mean() < 0.7
    assert model.critic_target.q_net.linears[0].subnet_masks.masks is masks
    assert th.all(model.actor.mlp.linears[0].subnet_masks.masks.mean() < 0.7)  # the actor's masks are untouched
    model.learn(30)
    model.save(tmp_path / "m.zip")
    loaded = OMNetSAC.load(tmp_path / "m.zip")
    assert th.equal(loaded.critic.q_net.linears[0].subnet_masks.masks, masks)
    assert loaded.policy.mask_critic_actions is False


def test_the_default_masks_cover_the_action_columns_as_the_paper():
    model = make()
    action_rows = model.critic.q_net.linears[0].subnet_masks.masks[:, model.critic.features_dim :]  # 5 x 1 x 16 entries
    assert 0.3 < action_rows.mean() < 0.7


@pytest.mark.parametrize("critic,actor", [(True, False), (False, True)])
def test_layer_norm_in_one_network_only(tmp_path, critic, actor):
    model = make(layer_norm=critic, actor_layer_norm=actor)
    assert (model.critic.q_net.norms is not None) == critic and (model.actor.mlp.norms is not None) == actor
    model.save(tmp_path / "m.zip")
    loaded = OMNetSAC.load(tmp_path / "m.zip")
    assert (loaded.critic.q_net.norms is not None) == critic and (loaded.actor.mlp.norms is not None) == actor
    assert loaded.policy._get_constructor_parameters()["actor_layer_norm"] is actor


def test_unmasked_action_columns_need_fixed_subnets():
    with pytest.raises(ValueError, match="mask_critic_actions=False is not allowed"):
        make(subnets=None, mask_critic_actions=False)
