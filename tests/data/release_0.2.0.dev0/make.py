"""
Writes the models of this folder with the code of 0.2.0.dev0 as it landed before issues 71-73 (the package of commit
ee39493, the last landed main of 2026-12-24), so that tests/test_release_models.py can check that later code loads them
and acts the same. Run once, with that commit's package first on the path; its output is committed:

    PYTHONPATH=<a checkout of ee39493> python tests/data/release_0.2.0.dev0/make.py
"""

from pathlib import Path

import numpy as np
import torch as th

from sb3_omnet import REDQ, SAC20, DroQ, OMNetSAC

HERE = Path(__file__).parent
#: the saved algorithms and their small settings (Pendulum-v1, 8 x 8 networks, a few gradient steps)
MODELS = {"omnet": OMNetSAC, "redq": REDQ, "droq": DroQ, "sac20": SAC20}


def observations() -> np.ndarray:
    """:return: 16 fixed Pendulum-v1 observations (cos, sin, angular velocity)"""
    angles = np.random.default_rng(0).uniform(-np.pi, np.pi, 16)
    velocities = np.random.default_rng(1).uniform(-8, 8, 16)
    return np.stack([np.cos(angles), np.sin(angles), velocities], axis=1).astype(np.float32)


def behaviour(model) -> tuple[np.ndarray, np.ndarray]:
    """:return: the deterministic actions at :func:`observations` and every critic member's Q of them"""
    obs = observations()
    actions, _ = model.predict(obs, deterministic=True)
    with th.no_grad():
        scaled = th.as_tensor(model.policy.scale_action(actions))
        q = model.critic.all_q_values(th.as_tensor(obs), scaled)
    return actions, q.numpy()


def main() -> None:
    expected = {}
    for name, cls in MODELS.items():
        model = cls("MlpPolicy", "Pendulum-v1", learning_starts=50, batch_size=16, gradient_steps=2,
                    policy_kwargs=dict(net_arch=[8, 8]), seed=0)  # fmt: skip
        model.learn(100)
        model.save(HERE / f"{name}.zip")
        expected[f"{name}_actions"], expected[f"{name}_q"] = behaviour(model)
    np.savez(HERE / "expected.npz", **expected)


if __name__ == "__main__":
    main()
