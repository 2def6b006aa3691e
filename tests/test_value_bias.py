import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import SAC
from stable_baselines3.common.logger import configure

from sb3_omnet import SAC20, OMNetSAC
from sb3_omnet.common.value_bias import ValueBiasCallback, soft_returns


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


@pytest.mark.parametrize("cls", [OMNetSAC, SAC20, SAC])
def test_bias_callback_runs_for_every_kind_of_algorithm(cls, tmp_path):
    model = cls("MlpPolicy", "Pendulum-v1", learning_starts=50, batch_size=16, policy_kwargs=dict(net_arch=[8]), seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    callback = ValueBiasCallback("Pendulum-v1", eval_freq=60, n_pairs=20, keep_first=10)  # into the logger folder
    model.learn(220, callback=callback, log_interval=1)  # the logs are written at the end of the first episode
    saved = np.load(tmp_path / "value_bias.npz")
    assert saved["timesteps"].tolist() == [60, 120, 180] and np.all(np.isfinite(saved["normalized_std"]))
    assert "bias/normalized_mean" in (tmp_path / "progress.csv").read_text()
