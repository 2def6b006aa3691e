"""OMNetSAC's update rules, rollouts and defaults, each checked against what the paper prescribes."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

from sb3_omnet import OMNetSAC, OMNetSACPolicy
from sb3_omnet.core.ensemble_sac import Draws, TrainRecord
from tests.conftest import Recorder, fill_buffer, reference_q

SMALL = dict(net_arch=[32, 32])


def small_model(env="Pendulum-v1", policy_kwargs=None, **kwargs) -> OMNetSAC:
    kwargs.setdefault("learning_starts", 100)
    kwargs.setdefault("batch_size", 32)
    kwargs.setdefault("seed", 0)
    return OMNetSAC("OMNetSACPolicy", env, policy_kwargs={**SMALL, **(policy_kwargs or {})}, **kwargs)


def test_paper_defaults():
    model = OMNetSAC("MlpPolicy", "Pendulum-v1")
    assert isinstance(model.policy, OMNetSACPolicy)
    assert (model.gradient_steps, model.policy_delay, model.batch_size, model.learning_starts) == (20, 20, 256, 5000)
    assert (model.learning_rate, model.tau, model.gamma, model.ent_coef) == (3e-4, 0.005, 0.99, "auto")
    assert (model.n_updated_members, model.n_target_members, model.actor_q_reduction) == (1, 2, "mean")
    assert model.critic.n_members == 5 and model.actor.n_members == 5
    for net in (model.critic.q_net, model.actor.mlp):
        assert net.norms is not None and [layer.out_features for layer in net.linears][:2] == [256, 256]
        for _, masks in net.masked_weights():
            assert masks.sparsity == 0.5
    # ONE critic network: as many trainable parameters as one dense critic of the same shape
    dense = sum(
        p.numel() for p in th.nn.Sequential(th.nn.Linear(4, 256), th.nn.Linear(256, 256), th.nn.Linear(256, 1)).parameters()
    )
    norms = 2 * 2 * 256
    assert sum(p.numel() for p in model.critic.parameters()) == dense + norms


def test_masks_are_frozen_by_training_and_shared_with_target():
    model = small_model()
    before = {k: v.clone() for k, v in model.policy.state_dict().items() if k.endswith("masks")}
    assert len(before) == 9  # actor, critic, target critic: 3 Linear layers each
    model.learn(300)
    after = model.policy.state_dict()
    for key, value in before.items():
        assert th.equal(after[key], value), key
    for (_, masks), (_, target_masks) in zip(model.critic.q_net.masked_weights(), model.critic_target.q_net.masked_weights()):
        assert th.equal(masks.masks, target_masks.masks)
    optimised = {
        id(p) for group in model.critic.optimizer.param_groups + model.actor.optimizer.param_groups for p in group["params"]
    }
    assert not any(id(b) in optimised for b in model.policy.buffers())


def _force_draws(model, updated=None, target=None, next_action=None, actor=None):
    def draw(gradient_steps):
        def rows(values):
            return None if values is None else th.tensor(values).view(1, -1).repeat(gradient_steps, 1)

        return Draws(rows(updated), rows(target), rows(next_action), rows(actor))

    model._draw_members = draw


@pytest.mark.parametrize("masked_updates", [True, False])
def test_critic_step_changes_only_the_trained_subnet(masked_updates):
    model = small_model(masked_updates=masked_updates, policy_delay=1000)
    fill_buffer(model)
    critic = model.critic.q_net
    # a first step on subnet 0 gives Adam non-zero moments everywhere inside mask 0
    _force_draws(model, updated=[0], target=[1, 2], next_action=[0], actor=[0])
    model.train(1, 32)
    before = [layer.weight.detach().clone() for layer in critic.linears]
    biases = [layer.bias.detach().clone() for layer in critic.linears]
    _force_draws(model, updated=[3], target=[1, 2], next_action=[0], actor=[0])
    model.train(1, 32)
    moved_outside = False
    for layer, old, old_bias in zip(critic.linears, before, biases):
        inside = layer.subnet_masks.masks[3].bool()
        changed = layer.weight.detach() != old
        assert changed[inside].any()
        assert not th.equal(layer.bias.detach(), old_bias)  # biases are shared by all subnets
        moved_outside |= bool((changed & ~inside).any())
    # strict semantics: nothing outside subnet 3 moves; plain Adam: its moments move weights of subnet 0
    assert moved_outside is (not masked_updates)


def test_masked_updates_keep_optimizer_moments_outside_the_subnet():
    model = small_model(policy_delay=1000)
    fill_buffer(model)
    _force_draws(model, updated=[1], target=[0, 2], next_action=[0], actor=[0])
    model.train(3, 32)
    for layer in model.critic.q_net.linears:
        state = model.critic.optimizer.state[layer.weight]
        outside = layer.subnet_masks.masks[1] == 0
        assert state["exp_avg"][outside].abs().max() == 0 and state["exp_avg_sq"][outside].abs().max() == 0


def test_target_uses_two_distinct_random_subnets_and_one_actor_subnet():
    model = small_model(policy_delay=1000)
    fill_buffer(model)
    target_calls = Recorder(model.critic_target, "all_q_values")
    critic_calls = Recorder(model.critic, "all_q_values")
    model.train(200, 16)
    pairs = [tuple(args[2]) for args, _ in target_calls.calls]
    assert len(pairs) == 200 and all(len(p) == 2 and p[0] != p[1] for p in pairs)
    assert len({frozenset(p) for p in pairs}) == 10  # all C(5, 2) pairs occur
    updated = [list(args[2]) for args, _ in critic_calls.calls]
    assert all(len(u) == 1 for u in updated) and {u[0] for u in updated} == set(range(5))


def test_td_target_matches_the_paper_formula():
    model = small_model(policy_delay=1000, ent_coef=0.2)
    fill_buffer(model)
    _force_draws(model, updated=[4], target=[1, 3], next_action=[2], actor=[0])
    batches = model._sample_batches(1, 16)
    model._sample_batches = lambda g, b, a=0: batches
    next_obs, obs, actions = batches.next_observations[0], batches.observations[0], batches.actions[0]
    seed = 123
    th.manual_seed(seed)
    with th.no_grad():
        next_a, next_logp = model.actor.action_log_prob(next_obs, th.tensor([2]))
        q1 = reference_q(model.critic_target, 1, next_obs, next_a)
        q3 = reference_q(model.critic_target, 3, next_obs, next_a)
        y = batches.rewards[0] + (1 - batches.dones[0]) * 0.99 * (th.minimum(q1, q3) - 0.2 * next_logp.view(-1, 1))
        expected = ((reference_q(model.critic, 4, obs, actions) - y) ** 2).mean()
    losses = Recorder(model, "_log_train")
    th.manual_seed(seed)
    model.train(1, 16)
    (record,), _ = losses.calls[0]
    th.testing.assert_close(record.critic_losses[0], expected)


def test_actor_loss_averages_all_subnets_without_critic_gradient():
    """The actor update: its loss on the mean Q of all 5 subnets, no gradient into the critic, and its optimizer step
    (in the same call) moving only subnet 3's weights."""
    model = small_model(ent_coef=0.1)
    fill_buffer(model)
    obs = th.as_tensor(model.replay_buffer.observations[:64, 0])
    model.critic.optimizer.zero_grad(set_to_none=True)
    th.manual_seed(7)
    with th.no_grad():  # the loss the update must compute, from the actor before its step
        actions, log_prob = model.actor.action_log_prob(obs, th.tensor([3]))
        q_all = th.stack([reference_q(model.critic, k, obs, actions) for k in range(5)])
        expected = (0.1 * log_prob.view(-1, 1) - q_all.mean(dim=0)).mean()
    before = [layer.weight.detach().clone() for layer in model.actor.mlp.linears]
    th.manual_seed(7)
    record = TrainRecord()
    model._actor_update(obs, [3], 0, record)
    (stats,) = record.actor_stats
    th.testing.assert_close(stats["train/actor_loss"], expected)
    for layer, old in zip(model.actor.mlp.linears, before):
        moved = (layer.weight.detach() - old).abs()
        assert moved[layer.subnet_masks.masks[3] == 0].max() == 0 and moved.sum() > 0
    th.testing.assert_close(stats["train/q_std"], q_all.std(dim=0).mean())
    assert all(p.grad is None for p in model.critic.parameters())
    grads = [layer.weight.grad for layer in model.actor.mlp.linears]
    for layer, grad in zip(model.actor.mlp.linears, grads):
        assert grad[layer.subnet_masks.masks[3] == 0].abs().max() == 0 and grad.abs().sum() > 0


@pytest.mark.parametrize("gradient_steps,policy_delay", [(20, 20), (5, 2), (1, 3)])
def test_actor_updates_once_per_policy_delay(gradient_steps, policy_delay):
    model = small_model(gradient_steps=gradient_steps, policy_delay=policy_delay, learning_starts=50)
    actor_calls = Recorder(model, "_actor_update")
    model.learn(110)
    assert model._n_updates == (110 - 50) * gradient_steps
    assert len(actor_calls.calls) == model._n_updates // policy_delay
    assert model.actor_update_counts.sum().item() == len(actor_calls.calls)
    assert model.critic_update_counts.sum().item() == model._n_updates


def test_truncation_keeps_the_bootstrap():
    model = small_model(learning_starts=1000)
    model.learn(450)  # Pendulum truncates at 200 steps: two truncations, no termination
    buffer = model.replay_buffer
    assert buffer.dones[:450].sum() == 2 and buffer.timeouts[:450].sum() == 2
    assert model._sample_batches(4, 200).dones.sum() == 0


class SubnetTrace(BaseCallback):
    def __init__(self):
        super().__init__()
        self.subnets, self.dones = [], []

    def _on_step(self):
        # called after the SubnetEpisodeCallback: a done env already holds its next episode's subnet
        self.subnets.append(self.model.actor.acting.rollout.clone().numpy())
        self.dones.append(self.locals["dones"].copy())
        return True


def _episodes(trace, env):
    """Subnets used at each step of each episode of one env."""
    episodes, current = [], []
    previous = None
    for subnets, dones in zip(trace.subnets, trace.dones):
        acting = previous if previous is not None else subnets  # the subnet that chose this step's action
        current.append(int(acting[env]))
        if dones[env]:
            episodes.append(current)
            current = []
        previous = subnets
    return episodes


@pytest.mark.parametrize("learning_starts", [0, 10_000])  # policy rollouts, and random warm-up steps
def test_one_subnet_per_episode_per_env(random_length_env, learning_starts):
    env = make_vec_env(random_length_env, n_envs=2, seed=0)
    model = small_model(env, learning_starts=learning_starts, gradient_steps=1, policy_delay=1)
    used = Recorder(model.actor, "dist_params")
    trace = SubnetTrace()
    model.learn(300, callback=trace)
    for env_index in range(2):
        episodes = _episodes(trace, env_index)
        assert len(episodes) > 20
        assert all(len(set(e)) == 1 for e in episodes)  # constant within an episode
        assert len({e[0] for e in episodes}) == 5  # varies across episodes
    if learning_starts == 0:  # the rollout forward passes really used the per-env subnets
        rollout_members = [args[1] for args, _ in used.calls if args[1] is not None and len(args[1]) == 2]
        assert len(rollout_members) == 150  # 300 steps over 2 envs: one forward pass per vector step
    assert model.actor.acting.episode_counts.sum() == sum(len(_episodes(trace, e)) for e in range(2))


def test_rollout_action_comes_from_the_env_subnet():
    model = small_model()
    obs = th.randn(1, 3)
    model.actor.acting.rollout = th.tensor([2])
    with model.actor.acting.rollouts():
        action = model.actor(obs, deterministic=True)
    mean, _, _ = model.actor.dist_params(obs, th.tensor([2]))
    th.testing.assert_close(action, th.tanh(mean[0]))


def test_deterministic_mean_predict_draws_no_random_numbers():
    model = small_model()
    obs = np.zeros((2, 3), np.float32)
    state = th.get_rng_state()
    model.predict(obs, episode_start=np.ones(2, bool), deterministic=True)
    assert th.equal(state, th.get_rng_state())


def test_deterministic_predict_modes():
    model = small_model()
    obs = np.random.default_rng(0).uniform(-1, 1, (4, 3)).astype(np.float32)
    mean, _, _ = model.actor.dist_params(th.as_tensor(obs), None)
    per_subnet = th.tanh(mean).detach().numpy() * 2.0  # Pendulum actions are in [-2, 2]
    action, _ = model.predict(obs, deterministic=True)  # default: mean over subnets
    np.testing.assert_allclose(action, per_subnet.mean(axis=0), rtol=1e-5, atol=1e-6)
    model.actor.acting.eval_subnets = "current"
    model.actor.acting.rollout = th.tensor([4])
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(action, per_subnet[4], rtol=1e-5, atol=1e-6)
    model.actor.acting.eval_subnets = "per_episode"
    first, _ = model.predict(obs, episode_start=np.ones(4, bool), deterministic=True)
    same, _ = model.predict(obs, episode_start=np.zeros(4, bool), deterministic=True)
    np.testing.assert_allclose(first, same)
    chosen = model.actor.acting.members(4, deterministic=True).numpy()
    np.testing.assert_allclose(first, per_subnet[chosen, np.arange(4)], rtol=1e-5, atol=1e-6)


def test_dense_actor_variant():
    model = small_model(policy_kwargs=dict(subnet_actor=False), learning_starts=50)
    assert not model.actor.has_subnets and model.actor.acting is None and model.actor.mlp.masked_weights() == []
    assert model.critic.n_members == 5
    model.learn(100)  # no acting subnets to choose: rollouts and predict use the one dense actor


def test_infinite_subnets_resample_masks():
    model = small_model(policy_kwargs=dict(subnets=None), learning_starts=50, gradient_steps=2)
    masks = model.critic.q_net.masked_weights()[1][1]
    before = masks.masks.clone()
    model.learn(60)
    assert not th.equal(before, masks.masks)
    target = model.critic_target.q_net.masked_weights()[1][1]
    assert th.equal(target.masks, masks.masks)
    assert model.actor.acting is None


def test_save_load_round_trip(tmp_path):
    model = small_model(learning_starts=50, gradient_steps=2, policy_delay=2)
    model.learn(120)
    model.save(tmp_path / "omnet")
    loaded = OMNetSAC.load(tmp_path / "omnet", env=gym.make("Pendulum-v1"))
    for key, value in model.policy.state_dict().items():
        assert th.equal(loaded.policy.state_dict()[key], value), key
    obs = np.random.default_rng(1).uniform(-1, 1, (8, 3)).astype(np.float32)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert th.equal(loaded.critic_update_counts, model.critic_update_counts)
    assert loaded.critic.optimizer.state_dict()["state"].keys() == model.critic.optimizer.state_dict()["state"].keys()
    loaded.learn(20, reset_num_timesteps=False)


def test_eval_subnets_set_on_the_actor_is_what_a_save_keeps(tmp_path):
    model = small_model(policy_kwargs=dict(eval_subnets="mean"))
    model.actor.acting.eval_subnets = "per_episode"
    model.save(tmp_path / "omnet")
    model.actor.save(tmp_path / "actor")
    model.policy.save(tmp_path / "policy")
    loaded = OMNetSAC.load(tmp_path / "omnet")
    assert loaded.actor.acting.eval_subnets == "per_episode"
    assert type(model.actor).load(tmp_path / "actor").acting.eval_subnets == "per_episode"
    assert OMNetSACPolicy.load(tmp_path / "policy").actor.acting.eval_subnets == "per_episode"
    dense = small_model(policy_kwargs=dict(subnet_actor=False, eval_subnets="current"))
    assert dense.actor.acting is None and dense.actor.eval_subnets == "current"


def test_learn_logs_subnet_statistics(tmp_path):
    from stable_baselines3.common.logger import configure

    model = small_model(learning_starts=50, gradient_steps=4, policy_delay=4)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(420, log_interval=1)
    import csv

    with open(tmp_path / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    keys = set(rows[-1])
    for key in (
        "train/critic_loss",
        "train/actor_loss",
        "train/ent_coef",
        "train/q_std",
        "subnets/critic_updates_0",
        "subnets/actor_updates_4",
        "subnets/rollout_episodes_0",
    ):
        assert key in keys, key
    last = rows[-1]
    assert sum(float(last[f"subnets/critic_updates_{k}"]) for k in range(5)) == float(last["train/n_updates"])
    assert sum(float(last[f"subnets/rollout_episodes_{k}"] or 0) for k in range(5)) == 2
    assert float(last["train/q_std"]) > 0


@pytest.mark.parametrize(
    "policy_kwargs,match",
    [
        (dict(sparsity=1.0), "sparsity=1.0"),
        (dict(sparsity=-0.1), "sparsity=-0.1"),
        (dict(subnets=1), "subnets=1"),
        (dict(subnets=2.5), "subnets=2.5"),
        (dict(subnet_actor="yes"), "subnet_actor='yes'"),
        (dict(eval_subnets="best"), "eval_subnets='best'"),
        (dict(net_arch=[64, -1]), "net_arch"),
        (dict(use_sde=True), "policy_kwargs use_sde=True is not allowed: pass use_sde to the algorithm"),
        (dict(clip_mean=-1.0), "clip_mean=-1.0"),
        (dict(full_std="no"), "full_std='no'"),
        (dict(bogus=1), "bogus"),
        (dict(n_critics=2), "n_critics=2"),
    ],
)
def test_bad_policy_kwargs_raise_value_error(policy_kwargs, match):
    with pytest.raises(ValueError, match=match):
        OMNetSAC("OMNetSACPolicy", "Pendulum-v1", policy_kwargs=policy_kwargs)


def test_bad_spaces_raise_value_error():
    with pytest.raises(AssertionError, match="as action spaces but Discrete"):  # SB3's supported_action_spaces check
        OMNetSAC("OMNetSACPolicy", "CartPole-v1")

    class DictObs(gym.Env):
        observation_space = gym.spaces.Dict({"a": gym.spaces.Box(-1, 1, (2,))})
        action_space = gym.spaces.Box(-1, 1, (1,))

    with pytest.raises(ValueError, match=r"observation_space=Dict.*use the 'MultiInputPolicy'"):
        OMNetSAC("OMNetSACPolicy", DictObs())

    class NestedObs(DictObs):
        observation_space = gym.spaces.Dict({"a": gym.spaces.Dict({"b": gym.spaces.Box(-1, 1, (2,))})})

    class TupleObs(DictObs):
        observation_space = gym.spaces.Tuple((gym.spaces.Box(-1, 1, (2,)),))

    for env in (NestedObs(), TupleObs()):
        with pytest.raises(ValueError, match=r"observation_space=.* is not supported: use Box, Discrete"):
            OMNetSAC("MultiInputPolicy", env)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(n_target_subnets=6), "n_target_members=6 is not allowed: the critic has 5 subnets"),
        (dict(n_target_members=6), "n_target_members=6 is not allowed: the critic has 5 subnets"),
        (dict(n_target_subnets=0), "n_target_members=0"),
        (dict(n_target_subnets=3, n_target_members=4), "n_target_subnets=3 and n_target_members=4 given to OMNetSAC"),
        (dict(gradient_steps=-2), "gradient_steps=-2"),
        (dict(sde_sample_freq=-2), "sde_sample_freq=-2"),
        (dict(use_sde="yes"), "use_sde='yes'"),
        (dict(policy_delay=0), "policy_delay=0"),
        (dict(tau=1.5), "tau=1.5"),
        (dict(batch_size=0), "batch_size=0"),
        (dict(ent_coef="auto_-1"), "ent_coef='auto_-1'"),
        (dict(learning_rate=-1), "learning_rate=-1"),
    ],
)
def test_bad_algorithm_args_raise_value_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        OMNetSAC("OMNetSACPolicy", "Pendulum-v1", **kwargs)


def test_same_seed_same_run():
    def run():
        model = small_model(learning_starts=50, gradient_steps=2, policy_delay=2)
        model.learn(150)
        return model.policy.state_dict()

    first, second = run(), run()
    for key in first:
        assert th.equal(first[key], second[key]), key


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_learns_pendulum(seed):
    from stable_baselines3.common.evaluation import evaluate_policy

    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", learning_starts=1000, seed=seed)
    model.learn(5000)
    mean_return, _ = evaluate_policy(model, gym.make("Pendulum-v1"), n_eval_episodes=10, deterministic=True)
    assert mean_return > -400, mean_return


def test_model_saved_before_the_renaming_loads(tmp_path, random_length_env):
    """A file as 0.1.0 wrote it before docs/core.md's vocabulary: n_*_critics attributes, actor.subnet, counts in data."""
    from stable_baselines3.common.save_util import load_from_zip_file, save_to_zip_file

    model = small_model(random_length_env(), learning_starts=50, n_target_subnets=3, gradient_steps=1)
    model.learn(120)  # episodes of 3 to 7 steps
    model.save(tmp_path / "new.zip")
    data, params, variables = load_from_zip_file(tmp_path / "new.zip")
    data["n_target_critics"], data["n_updated_critics"] = data.pop("n_target_members"), data.pop("n_updated_members")
    data["rollout_episode_counts"] = variables.pop("actor.acting.episode_counts").numpy()
    variables["actor.subnet"] = variables.pop("actor.acting.rollout")
    save_to_zip_file(tmp_path / "old.zip", data=data, params=params, pytorch_variables=variables)

    loaded = OMNetSAC.load(tmp_path / "old.zip", env=model.get_env())
    assert (loaded.n_target_members, loaded.n_updated_members) == (3, 1)
    assert not {"n_target_critics", "n_updated_critics", "rollout_episode_counts"} & set(vars(loaded))
    assert th.equal(loaded.actor.acting.rollout, model.actor.acting.rollout) and not hasattr(loaded.actor, "subnet")
    assert th.equal(loaded.actor.acting.episode_counts, model.actor.acting.episode_counts)
    assert loaded.actor.acting.episode_counts.sum() > 0
    loaded.learn(20, reset_num_timesteps=False)  # and it trains on


def test_a_model_saved_with_n_subnets_loads_and_keeps_its_subnets():
    """tests/data/omnet_saved_with_n_subnets.zip was written by the code before the rename (commit 4f3f9f5):
    policy_kwargs=dict(n_subnets=3, sparsity=0.4, net_arch=[8, 8]) on Pendulum-v1, 100 env steps."""
    from pathlib import Path

    path = Path(__file__).parent / "data" / "omnet_saved_with_n_subnets.zip"
    with pytest.warns(DeprecationWarning, match="n_subnets is now called subnets"):
        loaded = OMNetSAC.load(path, env=gym.make("Pendulum-v1"))
    assert loaded.policy.subnets == 3 and loaded.critic.n_members == 3 and loaded.actor.n_members == 3
    for net in (loaded.critic.q_net, loaded.actor.mlp):
        for _, masks in net.masked_weights():
            assert (masks.subnets, masks.sparsity, masks.n_masks) == (3, 0.4, 3)
    assert loaded.policy._get_constructor_parameters()["subnets"] == 3
    loaded.learn(20, reset_num_timesteps=False)


def test_n_subnets_is_read_as_subnets_and_a_conflict_is_an_error():
    with pytest.warns(DeprecationWarning, match="give subnets="):
        assert small_model(policy_kwargs=dict(n_subnets=4)).critic.n_members == 4
    with pytest.raises(ValueError, match="subnets=3 and n_subnets=4: the same parameter twice"):
        small_model(policy_kwargs=dict(subnets=3, n_subnets=4))
