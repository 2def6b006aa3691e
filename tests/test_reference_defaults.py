"""The baseline code's defaults (initialisation, target entropy, DroQ's update order) and the policy diagnostics."""

import math

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3 import SAC
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution
from stable_baselines3.common.torch_layers import FlattenExtractor

import sb3_omnet.core.ensemble_sac as ensemble_sac
from sb3_omnet import ALGORITHMS, PAPER_ALGORITHMS, SRSAC, DroQ, OMNetSAC, SinDroQ
from sb3_omnet.common.tensorboard import LAYOUT
from sb3_omnet.core.diagnostics import action_gradient_stats, policy_stats
from sb3_omnet.core.layers import EnsembleMLP
from sb3_omnet.core.policies import EnsembleCritic
from sb3_omnet.presets import PAPER_ENVS, paper_hyperparams
from tests.conftest import Recorder, fill_buffer
from tests.test_siblings import OURS, small

# REDQ's redq/algos/core.py, mbpo_target_entropy_dict (lines 11-13)
MBPO_TARGET_ENTROPY = {"Hopper-v4": -1.0, "Walker2d-v4": -3.0, "Ant-v4": -4.0, "Humanoid-v4": -2.0}


# --- initialisation ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("subnets", [None, (5, 0.5)])
def test_xavier_init_of_stacked_and_masked_layers(subnets):
    th.manual_seed(0)
    net = EnsembleMLP(40, 6, [300, 200], n_members=3, subnet_spec=subnets, init="xavier", out_heads=2)
    for layer in net.linears:
        bound = math.sqrt(6.0 / (layer.in_features + layer.out_features // layer.heads))
        weight = layer.weight.detach()
        assert weight.abs().max() <= bound and weight.abs().max() > 0.98 * bound
        # uniform(-b, b) has variance b^2 / 3
        assert abs(weight.var().item() / (bound**2 / 3) - 1) < 0.05
        assert layer.bias.abs().max() == 0
    assert net.linears[-1].heads == 2 and net.linears[0].heads == 1


def test_torch_init_is_the_default_and_unchanged():
    th.manual_seed(0)
    net = EnsembleMLP(40, 6, [300], subnet_spec=(5, 0.5))
    for layer in net.linears:
        bound = 1.0 / math.sqrt(layer.in_features)  # torch.nn.Linear's bound, for weights and biases
        assert layer.init == "torch" and layer.weight.abs().max() <= bound and layer.bias.abs().max() > 0


@pytest.mark.parametrize("name", sorted(OURS))
def test_init_reaches_actor_and_critic_of_every_algorithm(name):
    model = small(OURS[name], policy_kwargs=dict(init="xavier"))
    for net in (model.actor.mlp, model.critic.q_net, model.critic_target.q_net):
        assert all(layer.init == "xavier" and layer.bias.abs().max() == 0 for layer in net.linears)
    assert model.policy._get_constructor_parameters()["init"] == "xavier"  # saved with the model


def test_reset_keeps_the_initialisation():
    model = small(SRSAC, policy_kwargs=dict(init="xavier"), learning_starts=10, gradient_steps=2, policy_delay=2)
    model.learn(30)
    assert any(layer.bias.abs().max() > 0 for layer in model.critic.q_net.linears)  # training moved the biases
    model.reset_networks()
    assert all(layer.bias.abs().max() == 0 for layer in [*model.critic.q_net.linears, *model.actor.mlp.linears])


def test_reset_sets_the_gsde_log_std_back():
    model = small(SRSAC, use_sde=True, policy_kwargs=dict(log_std_init=-2.0), learning_starts=10, gradient_steps=2,
                  policy_delay=1)  # fmt: skip
    model.learn(30)
    assert not th.all(model.actor.log_std == -2.0)
    model.reset_networks()
    assert th.all(model.actor.log_std == -2.0)


def test_unknown_init_is_refused():
    with pytest.raises(ValueError, match="init='kaiming' is not allowed"):
        small(OMNetSAC, policy_kwargs=dict(init="kaiming"))


# --- presets: the baseline code's defaults on the paper's MuJoCo envs ----------------------------------------------


@pytest.mark.parametrize("algo", sorted(PAPER_ALGORITHMS))
def test_presets_use_the_baseline_code_defaults_on_the_paper_envs(algo):
    for env_id in PAPER_ENVS:
        kwargs = paper_hyperparams(algo, env_id)
        assert kwargs["target_entropy"] == MBPO_TARGET_ENTROPY[env_id]
        if PAPER_ALGORITHMS[algo] is not SAC:  # SB3's own SAC policy has no init option
            assert kwargs["policy_kwargs"]["init"] == "xavier"
    for env_id in ("Pendulum-v1", "PointMaze2D-v0", "SomeOther-v0"):  # elsewhere: SB3's defaults, as before
        kwargs = paper_hyperparams(algo, env_id)
        assert kwargs["target_entropy"] == "auto" and "init" not in (kwargs.get("policy_kwargs") or {})


def test_python_constructors_keep_sb3_defaults():
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1")
    assert model.target_entropy == -1.0  # SB3's -action_dim (Pendulum has one action)
    assert all(layer.init == "torch" for layer in model.critic.q_net.linears)
    assert model.actor_update == "with_critic"


# --- the actor's update order ---------------------------------------------------------------------------------------


def test_droq_defaults_to_its_reference_order():
    assert DroQ("MlpPolicy", "Pendulum-v1").actor_update == "after_critic"
    assert SinDroQ("MlpPolicy", "Pendulum-v1").actor_update == "after_critic"
    assert DroQ("MlpPolicy", "Pendulum-v1", actor_update="with_critic").actor_update == "with_critic"


@pytest.mark.parametrize("order", ["with_critic", "after_critic"])
def test_actor_update_order(order):
    model = small(DroQ, actor_update=order, policy_delay=2, diagnostics_interval=0)
    fill_buffer(model)
    seen = []  # per actor update: its observations and the critic's first weight as the actor saw it
    original = model._actor_update

    def record(obs, subnet, step, train_record, diagnostics):
        seen.append((obs.clone(), model.critic.q_net.linears[0].weight.detach().clone()))
        return original(obs, subnet, step, train_record, diagnostics)

    model._actor_update = record
    steps = []  # the critic's minibatch and weight after each critic step
    critic_step = model.critic.optimizer.step

    def step_and_record(*args, **kwargs):
        result = critic_step(*args, **kwargs)
        steps.append(model.critic.q_net.linears[0].weight.detach().clone())
        return result

    model.critic.optimizer.step = step_and_record
    sampled = model._sample_batches
    batches = []
    model._sample_batches = lambda g, b, a=0: batches.append(sampled(g, b, a)) or batches[-1]
    model.train(4, 16)
    (batch,) = batches
    assert len(seen) == 2 and len(steps) == 4
    for k, (obs, weight) in enumerate(seen):
        critic_step_index = 2 * k + 1  # actor updates are due after critic updates 2 and 4
        if order == "with_critic":  # REDQ: the critic minibatch, the critic before its step
            assert batch.actor_observations is None
            assert th.equal(obs, batch.observations[critic_step_index])
            before = steps[critic_step_index - 1]
            assert th.equal(weight, before) and not th.equal(weight, steps[critic_step_index])
        else:  # DroQ: a minibatch of its own, the critic after its step
            assert batch.actor_observations is not None and batch.actor_observations.shape[:2] == (2, 16)
            assert th.equal(obs, batch.actor_observations[k])
            assert not any(th.equal(obs, o) for o in batch.observations)
            assert th.equal(weight, steps[critic_step_index])


def test_unknown_actor_update_is_refused():
    with pytest.raises(ValueError, match="actor_update='before' is not allowed"):
        small(OMNetSAC, actor_update="before")


# --- OMNet: every subnet trained (ablation) -------------------------------------------------------------------------


def test_n_updated_subnets():
    model = small(OMNetSAC, n_updated_subnets=3, policy_delay=1000)
    fill_buffer(model)
    calls = Recorder(model.critic, "all_q_values")
    model.train(20, 16)
    updated = [args[2] for args, _ in calls.calls]
    assert all(len(u) == 3 and len(set(u)) == 3 for u in updated)
    assert model.critic_update_counts.sum().item() == 60
    with pytest.raises(ValueError, match="n_updated_members=6 is not allowed: the critic has 5 subnets"):
        small(OMNetSAC, n_updated_subnets=6)
    with pytest.raises(ValueError, match="n_updated_members=0 is not allowed"):
        small(OMNetSAC, n_updated_subnets=0)


# --- diagnostics ----------------------------------------------------------------------------------------------------


def test_policy_stats_on_a_known_gaussian():
    dist = SquashedDiagGaussianDistribution(2)
    mean = th.tensor([[3.0, 0.0], [-5.0, 0.1]])
    log_std = th.log(th.tensor([[0.5, 1.0], [2.0, 0.5]]))
    _, log_prob = dist.log_prob_from_params(mean, log_std)
    stats = policy_stats(log_prob, dist)
    th.testing.assert_close(stats["action_std"], th.tensor(1.0))
    th.testing.assert_close(stats["saturated_actions"], th.tensor(0.5))  # tanh(3) and tanh(-5) are past 0.99
    th.testing.assert_close(stats["entropy"], -log_prob.mean())


def _linear_critic(action_weights: list[list[float]]) -> EnsembleCritic:
    """A critic with no hidden layer: member k's Q is linear, with action-gradient ``action_weights[k]``."""
    obs_space = spaces.Box(-1, 1, (3,), np.float32)
    action_space = spaces.Box(-1, 1, (2,), np.float32)
    critic = EnsembleCritic(obs_space, action_space, [], FlattenExtractor(obs_space), 3, n_critics=len(action_weights))
    with th.no_grad():
        layer = critic.q_net.linears[0]
        layer.weight[:, :3, 0] = th.randn(len(action_weights), 3)
        layer.weight[:, 3:, 0] = th.tensor(action_weights)
    return critic


@pytest.mark.parametrize(
    "weights,norm,ratio,cosine",
    [
        ([[1.0, 0.0], [0.0, 1.0]], math.sqrt(0.5), math.sqrt(0.5), 0.0),  # orthogonal
        ([[3.0, 4.0], [3.0, 4.0]], 5.0, 1.0, 1.0),  # identical
        ([[1.0, 0.0], [-1.0, 0.0]], 0.0, 0.0, -1.0),  # opposite: they cancel in the mean
        ([[1.0, 0.0], [0.0, 2.0], [-1.0, 0.0]], 2 / 3, 0.5, (0 - 1 + 0) / 3),
    ],
)
def test_action_gradient_stats_on_known_gradients(weights, norm, ratio, cosine):
    critic = _linear_critic(weights)
    obs, actions = th.randn(7, 3), th.rand(7, 2)
    stats = action_gradient_stats(critic, obs, actions)
    for key, expected in (("q_grad_norm", norm), ("q_grad_ratio", ratio), ("q_grad_cosine", cosine)):
        assert stats[key].item() == pytest.approx(expected, abs=1e-5), key
    assert all(p.grad is None for p in critic.parameters())


def test_action_gradient_stats_with_the_min_and_one_member():
    critic = _linear_critic([[1.0, 0.0], [0.0, 2.0]])
    obs, actions = th.randn(9, 3), th.rand(9, 2)
    q = critic.all_q_values(obs, actions).detach()
    expected = th.where(q[0, :, 0] <= q[1, :, 0], 1.0, 2.0).mean()  # the norm of the argmin member's gradient
    th.testing.assert_close(action_gradient_stats(critic, obs, actions, "min")["q_grad_norm"], expected)
    single = action_gradient_stats(_linear_critic([[0.6, 0.8]]), obs, actions)
    assert set(single) == {"q_grad_norm"} and single["q_grad_norm"].item() == pytest.approx(1.0)


def test_action_gradient_stats_on_masked_subnets_match_autograd_per_subnet():
    th.manual_seed(0)
    obs_space = spaces.Box(-1, 1, (3,), np.float32)
    critic = EnsembleCritic(
        obs_space, spaces.Box(-1, 1, (2,), np.float32), [16], FlattenExtractor(obs_space), 3, subnet_spec=(4, 0.5)
    )
    obs, actions = th.randn(5, 3), th.rand(5, 2)
    grads = []
    for k in range(4):
        a = actions.clone().requires_grad_(True)
        (grad,) = th.autograd.grad(critic.all_q_values(obs, a, [k]).sum(), a)
        grads.append(grad)
    grads_t = th.stack(grads)
    mean_norm = grads_t.mean(dim=0).norm(dim=-1).mean()
    stats = action_gradient_stats(critic, obs, actions)
    th.testing.assert_close(stats["q_grad_norm"], mean_norm)
    th.testing.assert_close(stats["q_grad_ratio"], mean_norm / grads_t.norm(dim=-1).mean())


def test_training_logs_the_diagnostics_every_interval(monkeypatch):
    model = small(OMNetSAC, policy_delay=1, diagnostics_interval=3)
    fill_buffer(model)
    calls = []
    original = ensemble_sac.action_gradient_stats
    monkeypatch.setattr(ensemble_sac, "action_gradient_stats", lambda *a: calls.append(a) or original(*a))
    model.train(7, 16)  # actor updates 0..6: diagnostics at 0, 3 and 6
    assert len(calls) == 3
    logged = model.logger.name_to_value
    for key in ("entropy", "action_std", "saturated_actions", "q_grad_norm", "q_grad_ratio", "q_grad_cosine"):
        assert np.isfinite(logged[f"train/{key}"]), key
    assert logged["train/target_entropy"] == -1.0
    assert 0 <= logged["train/saturated_actions"] <= 1 and logged["train/action_std"] > 0
    model.diagnostics_interval = 0
    model.train(7, 16)
    assert len(calls) == 3


def test_dashboard_shows_the_diagnostics():
    import re

    patterns = [p for charts in LAYOUT.values() for _, tags in charts.values() for p in tags]
    keys = ("entropy", "target_entropy", "action_std", "saturated_actions", "q_grad_norm", "q_grad_ratio", "q_grad_cosine")
    for key in keys:
        assert any(re.fullmatch(p, f"train/{key}") for p in patterns), key


@pytest.mark.parametrize("algo", sorted(ALGORITHMS))
def test_gymnasium_v5_envs_get_the_paper_presets_of_v4(algo):
    for env in PAPER_ENVS:
        v5 = env.replace("-v4", "-v5")
        assert paper_hyperparams(algo, v5) == paper_hyperparams(algo, env)
        assert paper_hyperparams(algo, v5) != paper_hyperparams(algo, "default") or algo in ("crossq", "tqc")


def test_the_command_line_trains_a_v5_env_with_the_paper_preset(tmp_path):
    import yaml

    from tests.test_cli import cli

    cli("train", "--algo", "omnet", "--env", "Hopper-v5", "-n", "10", "--seed", "0", "-f", "logs", "--eval-freq", "-1",
        cwd=tmp_path)  # fmt: skip
    (config,) = (tmp_path / "logs" / "omnet").glob("Hopper-v5_*/Hopper-v5/config.yml")
    hyperparams = dict(yaml.load(config.read_text(), Loader=yaml.UnsafeLoader))
    assert hyperparams["target_entropy"] == -1.0 and "init='xavier'" in hyperparams["policy_kwargs"]
