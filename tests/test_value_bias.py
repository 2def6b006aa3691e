import gymnasium as gym
import numpy as np
import pytest
from sb3_contrib import TQC, CrossQ
from stable_baselines3 import SAC
from stable_baselines3.common.logger import configure

from sb3_omnet import SAC20, OMNetSAC
from sb3_omnet.callbacks.value_bias import ValueBiasCallback, soft_returns


def test_soft_returns_follow_the_entropy_bonus_recursion():
    rewards, log_probs, gamma, alpha = np.array([1.0, 2.0, 3.0]), np.array([-0.5, -1.0, 0.0]), 0.9, 0.2
    g2 = 3.0
    g1 = 2.0 + 0.9 * (g2 - 0.2 * 0.0)  # log pi(a_2|s_2) = next_log_probs[1]
    g0 = 1.0 + 0.9 * (g1 - 0.2 * -1.0)
    np.testing.assert_allclose(soft_returns(rewards, np.array([-1.0, 0.0, 99.0]), gamma, alpha), [g0, g1, g2])
    del log_probs


class FiveSteps(gym.Env):
    """Reward 1 at each of exactly 5 steps, then the episode terminates."""

    observation_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    action_space = gym.spaces.Box(-1, 1, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return np.zeros(2, np.float32), {}

    def step(self, action):
        self.t += 1
        return np.full(2, self.t / 10, np.float32), 1.0, self.t == 5, False, {}


def test_bias_is_critic_minus_soft_return_over_the_kept_states(tmp_path):
    model = SAC20("MlpPolicy", FiveSteps(), ent_coef=0.0, gamma=0.5, learning_starts=10, policy_kwargs=dict(net_arch=[8]))
    model.set_logger(configure(str(tmp_path), ["csv"]))
    callback = ValueBiasCallback(FiveSteps(), n_pairs=6, keep_first=3, log_path=str(tmp_path))
    callback.init_callback(model)
    callback.critic_estimate = lambda observations, actions: np.full(len(observations), 3.0)
    result = callback.measure()
    # with alpha 0 the returns are plain discounted returns of 5 unit rewards: G_0, G_1, G_2 kept per episode
    g = [sum(0.5**k for k in range(5 - t)) for t in range(3)]
    mean_g = np.mean(g)  # two episodes give the same three returns
    assert result["mean"] == pytest.approx(3.0 - mean_g)
    assert result["normalized_mean"] == pytest.approx((3.0 - mean_g) / 10.0)  # |mean G| < 10
    saved = np.load(tmp_path / "value_bias.npz")
    assert saved["mean"].tolist() == pytest.approx([3.0 - mean_g])


@pytest.mark.parametrize("cls", [OMNetSAC, SAC20, SAC, CrossQ, TQC])
def test_bias_callback_runs_for_every_kind_of_algorithm(cls, tmp_path):
    model = cls("MlpPolicy", "Pendulum-v1", learning_starts=50, batch_size=16, policy_kwargs=dict(net_arch=[8]), seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    callback = ValueBiasCallback("Pendulum-v1", eval_freq=60, n_pairs=20, keep_first=10)  # into the logger folder
    model.learn(220, callback=callback, log_interval=1)  # the logs are written at the end of the first episode
    saved = np.load(tmp_path / "value_bias.npz")
    assert saved["timesteps"].tolist() == [60, 120, 180] and np.all(np.isfinite(saved["normalized_std"]))
    assert "bias/normalized_mean" in (tmp_path / "progress.csv").read_text()


class Offset(gym.ObservationWrapper, gym.utils.RecordConstructorArgs):
    """Adds ``shift`` to every observation: an env whose observations show whether the wrapper was applied."""

    def __init__(self, env, shift=100.0):
        gym.utils.RecordConstructorArgs.__init__(self, shift=shift)
        super().__init__(env)
        self.shift = shift
        box = env.observation_space
        self.observation_space = gym.spaces.Box(box.low + shift, box.high + shift, box.shape, box.dtype)

    def observation(self, observation):
        return observation + self.shift


class Opaque(gym.ObservationWrapper):
    def observation(self, observation):
        return observation


def _measured_observations(model, callback):
    seen = []
    original = callback.critic_estimate

    def capture(observations, actions):
        seen.append(observations)
        return original(observations, actions)

    callback.critic_estimate = capture
    callback.init_callback(model)
    callback.measure()
    return np.concatenate(seen)


def test_bias_is_measured_on_an_env_built_as_the_training_env(tmp_path):
    """The training env's wrappers and env kwargs are kept (the old callback made a bare gym.make(id))."""
    from stable_baselines3.common.env_util import make_vec_env

    env = make_vec_env("Pendulum-v1", n_envs=1, seed=0, wrapper_class=Offset, wrapper_kwargs=dict(shift=100.0),
                       env_kwargs=dict(g=2.0))  # fmt: skip
    model = SAC20("MlpPolicy", env, learning_starts=10, batch_size=8, policy_kwargs=dict(net_arch=[8]), seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    callback = ValueBiasCallback(n_pairs=10, keep_first=10, log_path=str(tmp_path))
    observations = _measured_observations(model, callback)
    assert observations.shape == (10, 3)  # cos, sin in [-1, 1] and the angular velocity in [-8, 8], each + 100
    assert observations[:, :2].min() >= 99.0 - 1e-4 and observations[:, 2].min() >= 92.0 - 1e-4
    assert callback.eval_env.get_attr("unwrapped")[0].g == 2.0

    opaque = SAC20("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=1, wrapper_class=Opaque), policy_kwargs=dict(net_arch=[8]))
    opaque.set_logger(configure(str(tmp_path), ["csv"]))
    with pytest.raises(ValueError, match=r"wrapper.*Opaque do not record their arguments.*pass eval_env"):
        ValueBiasCallback().init_callback(opaque)


def test_bias_with_vec_normalize_sees_the_training_statistics_and_rewards(tmp_path):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    env = VecNormalize(make_vec_env("Pendulum-v1", n_envs=1, seed=0), norm_reward=True)
    model = SAC20("MlpPolicy", env, learning_starts=10, batch_size=8, policy_kwargs=dict(net_arch=[8]), seed=0)
    model.learn(60)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    callback = ValueBiasCallback(n_pairs=10, keep_first=10, log_path=str(tmp_path))
    observations = _measured_observations(model, callback)
    eval_env = callback.eval_env
    assert isinstance(eval_env, VecNormalize) and not eval_env.training and not eval_env.norm_reward
    np.testing.assert_array_equal(eval_env.obs_rms.mean, env.obs_rms.mean)  # synced at the measurement
    raw = eval_env.get_original_obs()  # the last raw observation: the normalised one was what the critic saw
    assert np.abs(observations).max() <= env.clip_obs and not np.allclose(observations[-1:], raw)


def test_cli_value_bias_env_has_the_training_wrappers(tmp_path, monkeypatch):
    """Under sb3-omnet train, rl_zoo3's env factory builds the env: the paper's observation-noise wrapper included."""
    from sb3_omnet import cli

    seen = []
    original = ValueBiasCallback.critic_estimate

    def capture(self, observations, actions):
        seen.append(observations)
        return original(self, observations, actions)

    monkeypatch.setattr(ValueBiasCallback, "critic_estimate", capture)
    monkeypatch.chdir(tmp_path)
    cli.main(["train", "--algo", "sac20", "--env", "Pendulum-v1", "-n", "120", "--seed", "0", "-params",
              "learning_starts:50", "gradient_steps:1", "policy_delay:1", "batch_size:16",
              "policy_kwargs:dict(net_arch=[8])",
              "env_wrapper:[{'sb3_omnet.envs.wrappers.EpisodeObservationNoise': {'sigma_max': 50.0}}]",
              "callback:[{'sb3_omnet.callbacks.ValueBiasCallback': {'eval_freq': 100, 'n_pairs': 20}}]",
              ])  # fmt: skip
    assert len(seen) == 1
    # Pendulum's observations lie in [-8, 8]; the episode's offset, drawn in [-50, 50] per dimension, shows
    assert np.abs(seen[0]).max() > 8.0
