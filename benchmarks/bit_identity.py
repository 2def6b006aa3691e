"""
A fingerprint of short trainings, to check that a refactoring leaves training bit-identical: OMNet (with an SR-SAC-style
``reset_networks`` and a further ``learn``), DroQ, SR-SAC and REDQ on Pendulum-v1, 400 env steps with diagnostics, one
torch thread; prints each algorithm's SHA-256 over every policy parameter and the entropy coefficient. Run it with
the package of two checkouts and compare the lines (issue 72's split of the core gave the same at ``e091527`` and
after, on this machine's CPU)::

    git worktree add --detach ../before REV
    PYTHONPATH=../before python benchmarks/bit_identity.py    # the package of REV
    python benchmarks/bit_identity.py                         # this checkout's
"""

import hashlib

import torch as th

from sb3_omnet import REDQ, SRSAC, DroQ, OMNetSAC


def fingerprint(model: OMNetSAC | DroQ | SRSAC | REDQ) -> str:
    digest = hashlib.sha256()
    for tensor in model.policy.state_dict().values():
        digest.update(tensor.detach().cpu().numpy().tobytes())
    if model.log_ent_coef is not None:
        digest.update(model.log_ent_coef.detach().cpu().numpy().tobytes())
    return digest.hexdigest()[:16]


def main() -> None:
    th.set_num_threads(1)
    lines = []
    for algorithm in (OMNetSAC, DroQ, SRSAC, REDQ):
        model = algorithm("MlpPolicy", "Pendulum-v1", learning_starts=200, gradient_steps=5, policy_delay=2,
                          diagnostics_interval=2, seed=3, buffer_size=2000, batch_size=32,
                          policy_kwargs=dict(net_arch=[32, 32]))  # fmt: skip
        model.learn(400)
        if algorithm is OMNetSAC:
            model.reset_networks()
            model.learn(100, reset_num_timesteps=False)
        lines.append(f"{algorithm.__name__} {fingerprint(model)}")
    print(" ".join(lines))


if __name__ == "__main__":
    main()
