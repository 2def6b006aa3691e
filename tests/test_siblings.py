"""The sibling algorithms: each one's update rule, and construction / learning / save-load for all."""

from itertools import pairwise

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from sb3_contrib import TQC, CrossQ
from stable_baselines3 import SAC

from sb3_omnet import (
    ALGORITHMS,
    CONTRIB_ALGORITHMS,
    PAPER_ALGORITHMS,
    REDQ,
    SAC20,
    SRSAC,
    DroQ,
    OMNetSAC,
    SinDroQ,
    SinSAC,
    SRSinSAC,
)
from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.presets import PAPER_ENVS, paper_hyperparams
from tests.conftest import Recorder, fill_buffer

OURS = {name: cls for name, cls in ALGORITHMS.items() if issubclass(cls, EnsembleSAC)}
SMALL = dict(net_arch=[32, 32])


def small(cls, env="Pendulum-v1", policy_kwargs=None, **kwargs):
    kwargs.setdefault("learning_starts", 100)
    kwargs.setdefault("batch_size", 32)
    kwargs.setdefault("seed", 0)
    return cls("MlpPolicy", env, policy_kwargs={**SMALL, **(policy_kwargs or {})}, **kwargs)


def test_every_algorithm_of_the_paper_is_exported():
    assert set(PAPER_ALGORITHMS) == {"omnet", "sac", "sac20", "redq", "droq", "srsac", "sinsac", "sindroq", "srsinsac"}
    assert PAPER_ALGORITHMS["sac"] is SAC  # SB3's own SAC, replay ratio 1
    assert {"crossq": CrossQ, "tqc": TQC} == CONTRIB_ALGORITHMS  # sb3-contrib's, re-exported
    assert ALGORITHMS == {**PAPER_ALGORITHMS, **CONTRIB_ALGORITHMS}


@pytest.mark.parametrize(
    "cls,n_critics,n_target,reduction",
    [(SAC20, 2, None, "mean"), (SinSAC, 1, None, "mean"), (REDQ, 10, 2, "mean"), (DroQ, 2, None, "mean"),
     (SinDroQ, 1, None, "mean"), (SRSAC, 2, None, "mean"), (SRSinSAC, 1, None, "mean"), (OMNetSAC, 5, 2, "mean")],
)  # fmt: skip
def test_defaults(cls, n_critics, n_target, reduction):
    model = cls("MlpPolicy", "Pendulum-v1")
    assert model.critic.n_members == n_critics
    assert (model.n_target_members, model.actor_q_reduction) == (n_target, reduction)
    assert (model.gradient_steps, model.policy_delay, model.batch_size, model.learning_starts) == (20, 20, 256, 5000)


@pytest.mark.parametrize("name", sorted(OURS))
def test_learn_save_load(name, tmp_path):
    cls = OURS[name]
    model = small(cls, learning_starts=60, gradient_steps=2, policy_delay=2)
    model.learn(120)
    assert model._n_updates == 120
    model.save(tmp_path / name)
    loaded = cls.load(tmp_path / name, env=gym.make("Pendulum-v1"))
    obs = np.random.default_rng(0).uniform(-1, 1, (6, 3)).astype(np.float32)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    for key, value in model.policy.state_dict().items():
        assert th.equal(loaded.policy.state_dict()[key], value), key


@pytest.mark.parametrize("name", sorted(OURS))
def test_actor_updates_once_per_policy_delay(name):
    model = small(OURS[name], learning_starts=50, gradient_steps=4, policy_delay=3)
    calls = Recorder(model, "_actor_update")
    model.learn(80)
    assert model._n_updates == 30 * 4 and len(calls.calls) == 120 // 3


def test_redq_target_uses_two_distinct_critics_and_all_ten_are_trained():
    model = small(REDQ, policy_delay=1000)
    fill_buffer(model)
    target_calls = Recorder(model.critic_target, "all_q_values")
    before = [layer.weight.detach().clone() for layer in model.critic.q_net.linears]
    model.train(50, 16)
    subsets = [list(args[2]) for args, _ in target_calls.calls]
    assert len(subsets) == 50 and all(len(s) == 2 and s[0] != s[1] for s in subsets)
    assert len({frozenset(s) for s in subsets}) > 20  # fresh subsets, out of C(10, 2) = 45
    for layer, old in zip(model.critic.q_net.linears, before):
        changed = (layer.weight.detach() != old).flatten(1).any(dim=1)
        assert changed.all() and changed.shape == (10,)
    # and in ONE step every critic receives gradient
    model.critic.optimizer.zero_grad()
    calls = Recorder(model.critic, "all_q_values")
    model.critic.optimizer.step = lambda: None  # keep the gradients of one step for inspection
    model.train(1, 16)
    assert calls.calls[0][0][2] is None  # all members in the TD loss
    grad = model.critic.q_net.linears[1].weight.grad
    assert (grad.flatten(1).abs().sum(dim=1) > 0).all()


def test_droq_dropout_is_active_in_target_and_actor_loss():
    model = small(DroQ, policy_kwargs=dict(dropout=0.5), policy_delay=1, diagnostics_interval=0)
    fill_buffer(model)
    modes = []
    for net in (model.critic_target, model.critic):  # record the training flag at every pass
        net.q_net.register_forward_pre_hook(lambda module, _: modes.append(module.training))
    model.train(2, 16)
    assert len(modes) == 2 * 3 and all(modes)  # per step: target, TD loss, actor loss
    obs, actions = th.zeros(4, 3), th.zeros(4, 1)
    model.critic_target.set_training_mode(True)
    assert not th.equal(model.critic_target.all_q_values(obs, actions), model.critic_target.all_q_values(obs, actions))
    layer_kinds = model.critic.q_net
    assert layer_kinds.dropout == 0.5 and layer_kinds.norms is not None
    assert model.actor.mlp.dropout == 0.0 and model.actor.mlp.norms is None  # DroQ's actor is SAC's
    model.policy.set_training_mode(False)  # evaluation: no dropout
    assert th.equal(model.critic_target.all_q_values(obs, actions), model.critic_target.all_q_values(obs, actions))


def test_single_critic_variants_hold_one_critic():
    for cls in (SinSAC, SinDroQ, SRSinSAC):
        model = small(cls)
        assert model.critic.n_members == 1 and model.critic_target.n_members == 1
        with pytest.raises(ValueError, match="defined with 1 critic"):
            small(cls, policy_kwargs=dict(n_critics=2))
    model = small(SinSAC, policy_delay=1000)
    fill_buffer(model)
    calls = Recorder(model.critic_target, "all_q_values")
    model.train(3, 16)
    assert all(args[2] is None for args, _ in calls.calls)  # the one critic is the target


def test_srsac_resets_at_the_interval_and_keeps_the_buffer():
    model = small(SRSAC, reset_interval=150, learning_starts=50, gradient_steps=1, policy_delay=1)
    snapshots = {}

    def snapshot(step):
        snapshots[step] = {k: v.clone() for k, v in model.policy.state_dict().items()}

    model.learn(149)
    snapshot(149)
    assert model.n_resets == 0 and len(model.critic.optimizer.state) > 0
    model.learn(1, reset_num_timesteps=False)  # the 150th env step triggers the reset, then trains once
    assert model.n_resets == 1 and model.replay_buffer.size() == 150
    changed = [k for k, v in model.policy.state_dict().items() if not th.equal(v, snapshots[149][k])]
    assert len(changed) == len(snapshots[149])
    step_counts = [s["step"].item() for s in model.critic.optimizer.state.values()]
    assert step_counts and max(step_counts) == 1  # fresh optimizer state, one update since the reset
    assert np.isclose(th.exp(model.log_ent_coef).item(), 1.0, atol=0.01)
    model.learn(150, reset_num_timesteps=False)
    assert model.n_resets == 2


def test_parameter_counts():
    omnet = small(OMNetSAC, policy_kwargs=dict(layer_norm=False))
    sac20 = small(SAC20)
    sin = small(SinSAC)

    def count(module):
        return sum(p.numel() for p in module.parameters() if p.requires_grad)

    assert count(omnet.critic) == count(sin.critic) == count(sac20.critic) // 2
    assert count(small(REDQ).critic) == 5 * count(sac20.critic)


def test_paper_hyperparams():
    # the OMNet paper's Appendix C dropout rates, and REDQ's 'mbpo' target entropies
    droq = {"Hopper-v4": 0.001, "Walker2d-v4": 0.003, "Ant-v4": 0.01, "Humanoid-v4": 0.03}
    sindroq = {"Hopper-v4": 0.001, "Walker2d-v4": 0.01, "Ant-v4": 0.1, "Humanoid-v4": 0.01}
    redq = {"Hopper-v4": -1.0, "Walker2d-v4": -3.0, "Ant-v4": -4.0, "Humanoid-v4": -2.0}
    for env in PAPER_ENVS:
        assert paper_hyperparams("droq", env)["policy_kwargs"]["dropout"] == droq[env]
        assert paper_hyperparams("sindroq", env)["policy_kwargs"]["dropout"] == sindroq[env]
        assert paper_hyperparams("redq", env)["target_entropy"] == redq[env]
        omnet = paper_hyperparams("omnet", env)
        assert omnet["policy_kwargs"]["subnets"] == 5 and omnet["policy_kwargs"]["sparsity"] == 0.5
        assert (omnet["gradient_steps"], omnet["policy_delay"], omnet["learning_starts"]) == (20, 20, 5000)
    assert paper_hyperparams("droq", "Pendulum-v1")["policy_kwargs"]["dropout"] == 0.01
    assert paper_hyperparams("redq", "MountainCarContinuous-v0")["target_entropy"] == "auto"
    assert paper_hyperparams("sac", "Hopper-v4")["gradient_steps"] == 1


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_every_hyperparameter_entry_builds(name):
    cls = ALGORITHMS[name]
    for env in ("Pendulum-v1", "default"):
        kwargs = paper_hyperparams(name, env)
        cls("MlpPolicy", "Pendulum-v1", **kwargs)  # every key is an argument the algorithm accepts


@pytest.mark.parametrize(
    "algorithm,alias,name",
    [(REDQ, "n_target_critics", "n_target_members"), (OMNetSAC, "n_target_subnets", "n_target_members"),
     (OMNetSAC, "n_updated_subnets", "n_updated_members")],
)  # fmt: skip
def test_a_papers_name_is_an_alias_of_the_cores(algorithm, alias, name):
    """One knob, one attribute: the core's name and the paper's alias set the same thing; both at odds is refused."""
    kwargs = dict(policy_kwargs=dict(net_arch=[8]), learning_starts=10)
    assert getattr(algorithm("MlpPolicy", "Pendulum-v1", **{alias: 3}, **kwargs), name) == 3
    assert getattr(algorithm("MlpPolicy", "Pendulum-v1", **{name: 3}, **kwargs), name) == 3
    assert getattr(algorithm("MlpPolicy", "Pendulum-v1", **{alias: 3, name: 3}, **kwargs), name) == 3
    with pytest.raises(ValueError, match=f"{alias}=3 and {name}=4 given to {algorithm.__name__}"):
        algorithm("MlpPolicy", "Pendulum-v1", **{alias: 3, name: 4}, **kwargs)
    assert alias not in vars(algorithm("MlpPolicy", "Pendulum-v1", **kwargs))  # no second attribute


def test_bad_sibling_args():
    with pytest.raises(ValueError, match="reset_interval=0"):
        SRSAC("MlpPolicy", "Pendulum-v1", reset_interval=0)
    with pytest.raises(ValueError, match="n_target_members=11"):
        REDQ("MlpPolicy", "Pendulum-v1", n_target_critics=11)
    with pytest.raises(ValueError, match=r"dropout=1\.5"):
        DroQ("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(dropout=1.5))


@pytest.mark.parametrize("cls", [OMNetSAC, SAC20, REDQ])
@pytest.mark.parametrize("policy_delay, segments", [(2, [2, 2, 2]), (4, [4, 2]), (20, [6])])
def test_next_actions_are_sampled_once_per_actor_version(cls, policy_delay, segments):
    """The TD targets' a' of the steps up to the next actor update come from one batched pass of the actor as it is
    at the first of those steps: after an actor update, the next step samples again from the updated actor."""
    model = small(cls, policy_delay=policy_delay)
    fill_buffer(model)
    first_layer = model.actor.mlp.linears[0].weight
    calls = []
    original = model.actor.action_log_prob_steps

    def record(obs, subnets):
        calls.append((obs.shape[0], first_layer.detach().clone(), subnets))
        return original(obs, subnets)

    model.actor.action_log_prob_steps = record
    model.train(6, 16)
    assert [n for n, _, _ in calls] == segments
    for (_, before, _), (_, after, _) in pairwise(calls):
        assert not th.equal(before, after)  # each segment sees the actor updated at the end of the one before
    if cls is OMNetSAC:
        assert all(len(subnets) == n for n, _, subnets in calls)
    else:
        assert all(subnets is None for _, _, subnets in calls)


@pytest.mark.parametrize("cls", [OMNetSAC, SAC20])
def test_batched_next_actions_match_one_step_at_a_time(cls):
    model = small(cls)
    fill_buffer(model)
    obs = th.as_tensor(model.replay_buffer.observations[:48, 0]).view(3, 16, -1)
    subnets = [4, 1, 4] if cls is OMNetSAC else None
    # replace the sampling by its deterministic part: what remains to compare is the network's per-step pass
    model.actor.action_dist.log_prob_from_params = lambda mean, log_std: (th.tanh(mean), log_std.sum(dim=-1))
    actions, log_probs = model.actor.action_log_prob_steps(obs, subnets)
    for step in range(3):
        one_actions, one_log_probs = model.actor.action_log_prob(obs[step], None if subnets is None else [subnets[step]])
        th.testing.assert_close(actions[step], one_actions)
        th.testing.assert_close(log_probs[step], one_log_probs)
