"""The stall readouts (issue 71; sb3_omnet.core.diagnostics.readouts and diagnose's one-step probe): each measures
what its name says on a network whose answer is known, training logs them at its diagnostics steps without changing
a single parameter of the run, and the probe restores the simulator exactly."""

import numpy as np
import pytest
import torch as th

import sb3_omnet.core.ensemble_sac as ensemble_sac
from sb3_omnet import SAC20, DroQ, OMNetSAC
from sb3_omnet.analysis.diagnose import one_step_probe
from sb3_omnet.core.diagnostics import SPREAD_ACTIONS, SPREAD_STATES, dead_units, q_action_spread, readouts

SMALL = dict(learning_starts=50, gradient_steps=2, batch_size=16, policy_delay=2, diagnostics_interval=1, seed=0)


def observations(model, n: int = 64) -> th.Tensor:
    return th.as_tensor(np.stack([model.observation_space.sample() for _ in range(n)]), dtype=th.float32)


def test_a_critic_that_ignores_the_action_has_no_spread_over_actions():
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[32, 32]), seed=0)
    obs = observations(model)
    assert q_action_spread(model.critic, obs)["q_action_spread"] > 0
    obs_dim = model.observation_space.shape[0]
    with th.no_grad():
        model.critic.q_net.linears[0].weight[obs_dim:] = 0.0  # the action's input columns
    assert q_action_spread(model.critic, obs)["q_action_spread"] == 0.0


def test_the_spread_over_actions_is_the_median_over_states_of_the_std_of_the_mean_q_over_random_actions():
    model = SAC20("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[32]), seed=0)
    obs = observations(model)
    generator = th.Generator().manual_seed(0)
    actions = th.rand(SPREAD_STATES * SPREAD_ACTIONS, 1, generator=generator) * 2 - 1
    expected = []
    for state in range(SPREAD_STATES):
        rows = slice(state * SPREAD_ACTIONS, (state + 1) * SPREAD_ACTIONS)
        with th.no_grad():
            q = model.critic.all_q_values(obs[state].expand(SPREAD_ACTIONS, -1), actions[rows]).mean(dim=0)[:, 0]
        expected.append(q.std())
    measured = q_action_spread(model.critic, obs)["q_action_spread"]
    assert measured == pytest.approx(th.stack(expected).median().item(), rel=1e-5)


def test_dead_units_count_the_units_silent_on_every_input():
    model = SAC20("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[64, 64]), seed=0)
    x = th.cat([observations(model, 256), th.rand(256, 1) * 2 - 1], dim=1)
    alive = dead_units(model.critic.q_net, x, "critic")
    with th.no_grad():
        model.critic.q_net.linears[0].bias[..., :3] = -1e4  # three first-layer units never fire, in every member
    killed = dead_units(model.critic.q_net, x, "critic")
    assert killed["critic_dead_units_0"].item() == pytest.approx(alive["critic_dead_units_0"].item() + 3 / 64)
    assert set(killed) == {"critic_dead_units_0", "critic_dead_units_1"}


def test_the_actor_subnets_spread_is_the_std_of_their_deterministic_actions():
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[32]), seed=0)
    obs = observations(model)
    per_subnet = []
    for subnet in range(model.actor.n_members):
        with th.no_grad():
            mean, _, _ = model.actor.dist_params(obs, [subnet])
        per_subnet.append(th.tanh(mean[0]))
    stats = readouts(model.critic, model.actor, obs, th.zeros(len(obs), 1), "mean")
    assert stats["actor_subnet_spread"].item() == pytest.approx(th.stack(per_subnet).std(dim=0).mean().item(), rel=1e-5)
    dense = SAC20("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[32]), seed=0)
    assert "actor_subnet_spread" not in readouts(dense.critic, dense.actor, obs, th.zeros(len(obs), 1), "mean")


@pytest.mark.parametrize("algorithm", [OMNetSAC, DroQ])
def test_training_logs_the_readouts_and_trains_exactly_as_without_them(algorithm, monkeypatch):
    policy = "OMNetSACPolicy" if algorithm is OMNetSAC else "MlpPolicy"
    logged = algorithm(policy, "Pendulum-v1", policy_kwargs=dict(net_arch=[16]), **SMALL)
    logged.learn(80)
    keys = set(logged.logger.name_to_value)
    assert {"train/q_action_spread", "train/critic_dead_units_0", "train/actor_dead_units_0"} <= keys
    assert ("train/actor_subnet_spread" in keys) == (algorithm is OMNetSAC)
    monkeypatch.setattr(ensemble_sac, "readouts", lambda *args: {})
    plain = algorithm(policy, "Pendulum-v1", policy_kwargs=dict(net_arch=[16]), **SMALL)
    plain.learn(80)
    assert "train/q_action_spread" not in plain.logger.name_to_value
    for key, value in logged.policy.state_dict().items():
        assert th.equal(value, plain.policy.state_dict()[key]), key


def test_the_probe_measures_the_same_on_a_second_call_and_skips_other_envs():
    model = OMNetSAC("OMNetSACPolicy", "Hopper-v4", policy_kwargs=dict(net_arch=[16]), seed=0)
    first = one_step_probe(model, "Hopper-v4", n_probes=3, horizon=30)
    assert set(first) == {"probe/return_change", "probe/return_to_go", "probe/q_change"}
    assert first == one_step_probe(model, "Hopper-v4", n_probes=3, horizon=30)  # set_state restores the simulator
    assert first["probe/return_change"] > 0
    assert one_step_probe(model, "Pendulum-v1") == {}
