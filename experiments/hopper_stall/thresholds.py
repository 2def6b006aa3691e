"""
Issue 71, step 3: the readouts of the stall criterion at the Hopper-v4 checkpoints that issue 58 committed (in the
history of experiments/hopper_125k/stash/), from which its thresholds are set before any run of this experiment.
For each checkpoint: the evaluation return there, the median length of the training episodes that ended in the 5K
env steps before it (from the checkpoint's replay buffer: its dones), and what `sb3-omnet diagnose` computes
(the critic's action-sensitivity train/q_action_spread, the action-gradient, the one-step probe, ...).

    python experiments/hopper_stall/thresholds.py OUT     (writes OUT/thresholds.md and OUT/thresholds.json)
"""

import json
import lzma
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TypeVar

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_omnet import SAC20, OMNetSAC
from sb3_omnet.analysis.diagnose import buffer_observations, model_diagnostics, one_step_probe

STASH = "experiments/hopper_125k/stash"
#: (run, env step, commit whose stash holds that checkpoint and its buffer)
CHECKPOINTS = [
    ("omnet-s0", 25000, "0240078"), ("omnet-s0", 65000, "c238abb"), ("omnet-s0", 70000, "12c0460"),
    ("omnet-s0", 110000, "3ba7340"), ("omnet-s2", 40000, "1154cec"), ("omnet-s2", 90000, "9ac5e64"),
    ("omnet-s1", 40000, "28fa707"), ("omnet-s1", 70000, "f0f2088"), ("omnet-s1", 120000, "d60ee5d"),
    ("sac20-s2", 15000, "653d3ad"), ("sac20-s0", 25000, "b559e21"), ("sac20-s0", 30000, "611e392"),
    ("sac20-s2", 30000, "7db82da"), ("sac20-s1", 45000, "9cd0299"), ("sac20-s0", 80000, "28fa707"),
]  # fmt: skip
Model = TypeVar("Model", bound=BaseAlgorithm)
KEYS = ("train/q_action_spread", "train/q_grad_norm", "train/q_grad_cosine", "train/entropy", "train/ent_coef",
        "train/critic_dead_units_0", "probe/return_change", "probe/q_change")  # fmt: skip


def git_blob(commit: str, path: str) -> bytes:
    return subprocess.run(["git", "show", f"{commit}:{path}"], capture_output=True, check=True).stdout


def stashed_buffer(commit: str, run: str, steps: int):
    """:return: the replay buffer of ``run`` at ``steps`` env steps, as the stash of ``commit`` holds it"""
    return pickle.loads(lzma.decompress(git_blob(commit, f"{STASH}/{run}/rl_model_replay_buffer_{steps}_steps.pkl.xz")))


def stashed_model(commit: str, run: str, steps: int, algorithm: type[Model]) -> Model:
    """:return: the model of ``run`` at ``steps`` env steps, as the stash of ``commit`` holds it, loaded on the CPU"""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.zip"
        path.write_bytes(git_blob(commit, f"{STASH}/{run}/rl_model_{steps}_steps.zip"))
        return algorithm.load(path, device="cpu")


def median_length(buffer, steps: int, window: int = 5000) -> float:
    """The median length of the training episodes that ended in the last ``window`` env steps before ``steps``."""
    ends = np.flatnonzero(buffer.dones[:steps, 0] > 0)
    lengths = np.diff(np.concatenate([[-1], ends]))
    recent = lengths[ends >= steps - window]
    return float(np.median(recent)) if len(recent) else float("nan")


def main(out: Path) -> None:
    th.set_num_threads(1)
    rows = []
    evaluations = {}
    for run, steps, commit in CHECKPOINTS:
        algorithm = OMNetSAC if run.startswith("omnet") else SAC20
        model, buffer = stashed_model(commit, run, steps, algorithm), stashed_buffer(commit, run, steps)
        if run not in evaluations:
            with np.load(f"{STASH}/{run}/evaluations.npz") as data:
                evaluations[run] = {int(t): float(r.mean()) for t, r in zip(data["timesteps"], data["results"])}
        th.manual_seed(0)
        observations = buffer_observations(buffer, steps, 2560, np.random.default_rng(0))
        values = model_diagnostics(model, observations)
        values.update(one_step_probe(model, "Hopper-v4", seed=0))
        row = {"run": run, "steps": steps, "eval": evaluations[run].get(steps), "median_length": median_length(buffer, steps)}
        row.update({key: values.get(key) for key in KEYS})
        rows.append(row)
        print(json.dumps(row), flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "thresholds.json").write_text(json.dumps(rows, indent=1) + "\n")
    header = ["run", "env step", "eval return", "median episode length (last 5K)", *KEYS]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for row in rows:
        cells = [row["run"], str(row["steps"]), f"{row['eval']:.1f}", f"{row['median_length']:.0f}"]
        cells += [f"{row[key]:.3g}" for key in KEYS]
        lines.append("| " + " | ".join(cells) + " |")
    (out / "thresholds.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
