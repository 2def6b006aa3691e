"""The paper's 2-D maze: registration, the env checker, and the geometry."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sb3_omnet
from sb3_omnet.envs.maze import GOAL, INNER_WALLS, first_wall_hit


def make():
    env = gym.make("PointMaze2D-v0")
    env.reset(seed=0)
    return env


def run(env, actions):
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(np.array(action, dtype=np.float32))
    return obs, reward, terminated, truncated, info


def test_registered_and_passes_the_env_checker():
    env = gym.make("PointMaze2D-v0")
    assert env.spec.max_episode_steps == 50
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=1)
    np.testing.assert_allclose(obs, [0.5, 0.5])
    np.testing.assert_allclose(env.action_space.low, [-0.2, -0.2])
    np.testing.assert_allclose(env.action_space.high, [0.2, 0.2])


def test_the_straight_path_to_the_goal_is_blocked():
    env = make()
    obs, reward, terminated, _, info = run(env, [(0.2, 0.2)] * 5)
    assert obs[0] < 2 / 3 and obs[1] < 2 / 3 and info["blocked"] and reward == 0 and not terminated
    env = make()
    obs, *_ = run(env, [(0.2, 0.0)] * 3)  # right: stopped by the enclosure's right wall
    assert obs[0] < 2 / 3 and abs(obs[0] - 2 / 3) < 1e-5
    env = make()
    obs, *_ = run(env, [(0.0, 0.2)] * 3)  # up: stopped by its top wall
    assert obs[1] < 2 / 3 and abs(obs[1] - 2 / 3) < 1e-5


def test_going_around_over_the_left_and_top_reaches_the_goal():
    env = make()
    obs, reward, terminated, truncated, _ = run(
        env, [(-0.2, 0.0), (0.0, 0.2), (0.0, 0.2), (0.2, -0.05), (0.2, 0.0), (0.13, 0.0)]
    )
    assert terminated and not truncated and reward == 100.0
    assert np.linalg.norm(obs - np.array(GOAL)) < 0.1


def test_no_move_passes_through_a_wall_even_end_to_end():
    # a move that would cross the right wall from one side to the other, both ends clear of it
    position, move = np.array([0.6, 0.5]), np.array([0.15, 0.0])
    assert 0 < first_wall_hit(position, move) < 1
    env = make()
    env.unwrapped.position = position.copy()
    obs, *_ = env.step(move.astype(np.float32))
    assert obs[0] < 2 / 3
    rng = np.random.default_rng(0)
    walls = np.array(INNER_WALLS)
    blocked = 0
    for _ in range(3000):  # random moves: the path actually travelled never touches an inner wall
        start = rng.uniform(0, 1, 2)
        env.unwrapped.position = start.copy()
        _, _, _, _, info = env.step(rng.uniform(-0.2, 0.2, 2).astype(np.float32))
        end = env.unwrapped.position
        assert first_wall_hit(start, end - start, walls) == 1.0
        assert np.all(end >= 0) and np.all(end <= 1)
        blocked += info["blocked"]
    assert blocked > 100  # many of those moves did run into a wall


def test_perimeter_stops_moves_and_time_limit_truncates():
    env = make()
    obs, reward, terminated, truncated, _ = run(env, [(0.0, -0.2)] * 2)  # down, inside the enclosure: bottom wall
    assert obs[1] > 1 / 3
    env = make()
    for _ in range(50):
        obs, reward, terminated, truncated, _ = env.step(np.array([-0.2, 0.0], np.float32))
        assert obs[0] >= 0
    assert truncated and not terminated and reward == 0


@pytest.mark.parametrize("algo", ["omnet"])
def test_algorithms_run_on_the_maze(algo):
    model = sb3_omnet.ALGORITHMS[algo]("MlpPolicy", "PointMaze2D-v0", learning_starts=50, gradient_steps=1,
                                       policy_delay=1, batch_size=16, policy_kwargs=dict(net_arch=[16]), seed=0)  # fmt: skip
    model.learn(120)
    assert model.num_timesteps == 120
