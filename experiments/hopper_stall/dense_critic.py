"""
Issue 71, step 4b: is the stalled critic's weak action-dependence in the data, or in OMNet's critic? A fresh dense
two-critic (SAC-20's: 2 critics of 256 x 256, Xavier weights, no layer norm) is trained by the core's update on the
stalled run's replay buffer (OMNet seed 0 at 110K env steps, from git's history), the stalled actor frozen (it picks
the TD target's next actions, a random subnet per minibatch as in OMNet's own update) and the entropy coefficient fixed
at the stalled run's; every 10K gradient steps its readouts (``sb3-omnet diagnose``'s) beside OMNet's critic's, on the
same 2560 states of the buffer and at the same actor's actions.

    python experiments/hopper_stall/dense_critic.py OUT [GRADIENT_STEPS]    (default 100000; writes OUT/dense_critic.md)
"""

import json
import lzma
import sys
import tempfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.logger import configure
from thresholds import STASH, git_blob, stashed_model

from sb3_omnet import SAC20, OMNetSAC
from sb3_omnet.analysis.diagnose import buffer_observations, model_diagnostics

COMMIT, RUN, STEPS = "3ba7340", "omnet-s0", 110_000  # the stalled checkpoint and its buffer (thresholds.py's)
KEYS = ("train/q_action_spread", "train/q_grad_norm", "train/q_grad_cosine", "train/critic_dead_units_0",
        "train/critic_dead_units_1")  # fmt: skip


def main(out: Path, gradient_steps: int = 100_000) -> None:
    th.set_num_threads(1)
    omnet = stashed_model(COMMIT, RUN, STEPS, OMNetSAC)
    packed = git_blob(COMMIT, f"{STASH}/{RUN}/rl_model_replay_buffer_{STEPS}_steps.pkl.xz")
    with tempfile.TemporaryDirectory() as tmp:  # SB3's load_replay_buffer reads a file
        buffer_path = Path(tmp) / "buffer.pkl"
        buffer_path.write_bytes(lzma.decompress(packed))
        dense = SAC20("MlpPolicy", gym.make("Hopper-v4"), learning_starts=0, gradient_steps=20, batch_size=256,
                      policy_delay=gradient_steps + 1, ent_coef=float(omnet._ent_coef()), seed=0, device="cpu",
                      policy_kwargs=dict(init="xavier", n_critics=2, net_arch=[256, 256]))  # fmt: skip
        dense.load_replay_buffer(buffer_path)
    dense.actor = dense.policy.actor = omnet.actor  # frozen: policy_delay past the last step, so never updated
    dense.set_logger(configure(None, []))
    dense._current_progress_remaining = 1.0
    observations = buffer_observations(dense.replay_buffer, STEPS, 2560, np.random.default_rng(0))
    th.manual_seed(0)
    stalled = model_diagnostics(omnet, observations)
    rows = []
    for done in range(0, gradient_steps + 1, 10_000):
        if done:
            for _ in range(10):
                dense.train(1000, 256)
        th.manual_seed(0)
        rows.append({"gradient_steps": done, **{k: v for k, v in model_diagnostics(dense, observations).items() if k in KEYS}})
        print(json.dumps(rows[-1]), flush=True)
    header = ["critic", "gradient steps on the buffer", *KEYS]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]

    def cells(values: dict) -> str:
        return " | ".join(f"{values[k]:.3g}" for k in KEYS)

    lines.append(f"| OMNet's (the stalled run's, at 110K) | 2.1M (the run's) | {cells(stalled)} |")
    lines += [f"| fresh dense two-critic | {row['gradient_steps']} | {cells(row)} |" for row in rows]
    out.mkdir(parents=True, exist_ok=True)
    (out / "dense_critic.md").write_text("\n".join(lines) + "\n")
    data = {"stalled": {k: stalled[k] for k in KEYS}, "dense": rows}
    (out / "dense_critic.json").write_text(json.dumps(data, indent=1) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 100_000)
