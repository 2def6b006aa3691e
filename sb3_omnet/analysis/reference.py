"""
A fixed scale per task for rliable's aggregates, beside the paper's normalization.

The paper divides each task's returns by the best label's average on that task: the scale moves whenever a row is
added, and one label always sits at 1. rliable's aggregates over tasks read better on a scale that does not depend on
what is compared: here min-max between a uniform-random policy's return (0) and REDQ's published final average return
(1), ``(G - random) / (REDQ - random)``.

REDQ's returns: the scores reported by Chen et al. (2021, "Randomized Ensembled Double Q-Learning") on the Gym MuJoCo v2
tasks, as quoted in sony/nnabla-rl's reproduction README (reproductions/algorithms/mujoco/redq/README.md, column
"Reported score"): Hopper 3517 (REDQ's Hopper runs stop at 125K env steps), Walker2d 4589, Ant 5369, Humanoid 4674
(300K). The v4 tasks differ from v2 in details (v4's Ant has no contact forces in its observation by default, as
MBPO's truncated Ant that REDQ trained on). The random returns were measured here: ``python -m
sb3_omnet.analysis.reference`` prints them again (100 episodes, seed 0).
"""

from dataclasses import dataclass

import gymnasium as gym
import numpy as np


@dataclass(frozen=True)
class Reference:
    """
    :param random: mean return of a uniform-random policy (:func:`random_return`, 100 episodes, seed 0)
    :param reference: REDQ's published final average return (the module's docstring has the source)
    """

    random: float
    reference: float


REFERENCES: dict[str, Reference] = {
    "Hopper-v4": Reference(random=19.4, reference=3517.0),
    "Walker2d-v4": Reference(random=2.7, reference=4589.0),
    "Ant-v4": Reference(random=-54.3, reference=5369.0),
    "Humanoid-v4": Reference(random=118.8, reference=4674.0),
}
#: what the fixed scale is, for tables and figures
FIXED_SCALE = "(G - random) / (REDQ's published final return - random)"


def random_return(env_id: str, episodes: int = 100, seed: int = 0) -> float:
    """
    :param env_id: a gymnasium env id
    :param episodes: episodes of uniform-random actions
    :param seed: seed of the first reset and of the action space's sampler
    :return: the mean undiscounted episode return
    """
    env = gym.make(env_id)
    env.action_space.seed(seed)
    returns = []
    env.reset(seed=seed)
    for _ in range(episodes):
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
        env.reset()
    env.close()
    return float(np.mean(returns))


def fixed_scale(envs: list[str]) -> dict[str, tuple[float, float]] | None:
    """:return: per env, the ``(low, high)`` of the fixed scale; ``None`` unless every env has a reference"""
    if not all(env in REFERENCES for env in envs):
        return None
    return {env: (REFERENCES[env].random, REFERENCES[env].reference) for env in envs}


if __name__ == "__main__":
    for env_id in REFERENCES:
        print(f"{env_id}: random policy {random_return(env_id):.1f} (100 episodes, seed 0)")
