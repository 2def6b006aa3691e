"""
Issue 71, step 4d: how often each algorithm stalls, by the criterion of README.md ("The stall criterion"), over
every committed Hopper-v4 run whose episodes are committed: issue 58's nine 125K runs (OMNet, SAC-20, SAC; seeds
0-2) in experiments/hopper_125k/stash/ and its history.

- The criterion's first part (the median length of the training episodes that ended in the 5K env steps before T,
  under 300) at every T from 15K to 125K in steps of 5K. Up to the newest replay buffer in the history, from that
  buffer's dones, as `thresholds.py` read them; after it, from the run's monitor file. A resumed run appends to its
  monitor, so the file holds the episodes each attempt ran past its last checkpoint twice: only the last attempt is
  read, and it starts at the one multiple of 5K from which its episodes end within 1000 steps (one episode) of 125K.
  Where buffer and last attempt overlap, their episode ends must agree (checked, printed).
- The whole criterion (the first part and `train/q_action_spread` under 0.5, 2560 buffer states, seed 0) at each
  checkpoint committed with its buffer. SB3's SAC has no ensemble critic: its spread is of the min of its two
  Q-networks, the Q its actor maximises.

    python experiments/hopper_stall/how_often.py OUT     (reads OUT/thresholds.json; writes OUT/how_often.md, .json)
"""

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from thresholds import STASH, median_length, stashed_buffer, stashed_model

from sb3_omnet import SAC20, OMNetSAC
from sb3_omnet.analysis.diagnose import buffer_observations
from sb3_omnet.core.diagnostics import q_action_spread

RUNS = tuple(f"{algo}-s{seed}" for algo in ("omnet", "sac20", "sac") for seed in range(3))
N, SAVE_FREQ, MAX_EPISODE = 125_000, 5_000, 1_000
STEPS = tuple(range(15_000, N + 1, 5_000))
LENGTH_LINE, SPREAD_LINE = 300, 0.5  # the criterion's thresholds (README.md)
ALGORITHMS: dict[str, type[OffPolicyAlgorithm]] = {"omnet": OMNetSAC, "sac20": SAC20, "sac": SAC}


class _TwoQ(th.nn.Module):
    """SB3's SAC critic seen as the members of an ensemble (what :func:`q_action_spread` reads)."""

    def __init__(self, critic: th.nn.Module) -> None:
        super().__init__()
        self.critic = critic
        self.action_space, self.device = critic.action_space, critic.device

    def all_q_values(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        return th.stack(self.critic(obs, actions))


def committed(run: str) -> dict[int, str]:
    """:return: env step -> a commit whose stash holds that step's checkpoint and buffer"""
    log = subprocess.run(["git", "log", "--all", "--diff-filter=AM", "--no-renames", "--format=commit %h", "--name-only", "--",
                          f"{STASH}/{run}"],
                         capture_output=True, check=True, text=True).stdout  # fmt: skip
    found: dict[int, str] = {}
    commit = ""
    for line in log.splitlines():
        if line.startswith("commit "):
            commit = line.split()[1]
        elif match := re.search(r"rl_model_replay_buffer_(\d+)_steps\.pkl\.xz$", line):
            found.setdefault(int(match.group(1)), commit)
    return dict(sorted(found.items()))


def last_attempt(monitor: Path) -> tuple[int, np.ndarray, np.ndarray]:
    """:return: the env step the monitor's last attempt started at, its episodes' end steps and lengths"""
    with monitor.open() as file:
        rows = list(csv.DictReader(line for line in file if not line.startswith("#")))
    lengths = np.array([int(row["l"]) for row in rows])
    clock = np.array([float(row["t"]) for row in rows])
    restarts = np.flatnonzero(np.diff(clock) < 0) + 1
    if not len(restarts):  # one attempt, from env step 0
        if not N - MAX_EPISODE < lengths.sum() <= N:
            raise ValueError(f"{monitor}: its episodes end at env step {lengths.sum()}, not within one episode of {N}")
        return 0, np.cumsum(lengths), lengths
    lengths = lengths[restarts[-1] :]
    total = int(lengths.sum())
    starts = [s for s in range(0, N, SAVE_FREQ) if N - MAX_EPISODE < s + total <= N]
    if len(starts) != 1:
        raise ValueError(f"{monitor}: the last attempt ({total} env steps) fits {len(starts)} checkpoints, not one")
    return starts[0], starts[0] + np.cumsum(lengths), lengths


def spread(run: str, model, observations: th.Tensor) -> float:
    if run.startswith("sac-"):
        return float(q_action_spread(_TwoQ(model.critic), observations, "min")["q_action_spread"])
    return float(q_action_spread(model.critic, observations, model.actor_q_reduction)["q_action_spread"])


def read_run(run: str) -> dict:
    checkpoints = committed(run)
    start, ends, lengths = last_attempt(Path(STASH) / run / "0.monitor.csv")
    newest, buffer = 0, None
    if checkpoints:
        newest = max(checkpoints)
        buffer = stashed_buffer(checkpoints[newest], run, newest)
    overlap = ends[ends <= newest]
    if buffer is not None and len(overlap):
        buffer_ends = np.flatnonzero(buffer.dones[start:newest, 0] > 0) + start + 1
        if not np.array_equal(buffer_ends, overlap):
            raise ValueError(f"{run}: the buffer's and the monitor's episode ends differ after env step {start}")
    medians: dict[int, float | None] = {}
    for steps in STEPS:
        if steps <= newest:
            medians[steps] = median_length(buffer, steps)
        elif steps - SAVE_FREQ >= start:
            medians[steps] = float(np.median(lengths[(ends > steps - SAVE_FREQ) & (ends <= steps)]))
        else:  # after the newest buffer, before the last attempt's window: no committed record
            medians[steps] = None
    whole = {}
    for steps, commit in checkpoints.items():
        at = stashed_buffer(commit, run, steps)
        model = stashed_model(commit, run, steps, ALGORITHMS[run.split("-")[0]])
        th.manual_seed(0)
        value = spread(run, model, buffer_observations(at, steps, 2560, np.random.default_rng(0)))
        whole[steps] = {"median_length": median_length(at, steps), "train/q_action_spread": value}
        whole[steps]["stalled"] = whole[steps]["median_length"] < LENGTH_LINE and value < SPREAD_LINE
    first_part = {s: None if m is None else bool(m < LENGTH_LINE) for s, m in medians.items()}
    row = {"run": run, "buffer_to": newest, "monitor_from": start, "checked_overlap_episodes": len(overlap),
           "median_length": medians, "first_part": first_part, "checkpoints": whole}  # fmt: skip
    print(json.dumps(row), flush=True)
    return row


def spans(steps: list[int]) -> str:
    """15000, 20000, 25000, 40000 -> '15K-25K, 40K'"""
    if not steps:
        return "none"
    parts, first, last = [], steps[0], steps[0]
    for step in [*steps[1:], None]:
        if step is not None and step == last + 5_000:
            last = step
            continue
        parts.append(f"{first // 1000}K" if first == last else f"{first // 1000}K-{last // 1000}K")
        if step is not None:
            first = last = step
    return ", ".join(parts)


def main(out: Path) -> None:
    th.set_num_threads(1)
    rows = [read_run(run) for run in RUNS]
    # the checkpoints thresholds.py read give the same spread here (the same states, the same actions)
    for earlier in json.loads((out / "thresholds.json").read_text()):
        now = next(r for r in rows if r["run"] == earlier["run"])["checkpoints"][earlier["steps"]]
        if abs(now["train/q_action_spread"] - earlier["train/q_action_spread"]) > 1e-6:
            raise ValueError(f"{earlier['run']} at {earlier['steps']}: q_action_spread differs from thresholds.json")
    lines = ["Every committed Hopper-v4 run with its episodes (issue 58's, 125K env steps). First part: the median "
             "length of the training episodes that ended in the 5K env steps before T under 300, at T = 15K, 20K, "
             "..., 125K (23 points). Whole criterion: also `train/q_action_spread` under 0.5, at the checkpoints "
             "committed with their buffers. Written by `python experiments/hopper_stall/how_often.py "
             "docs/results/hopper_stall`.", "",
             "| run | first part holds at | points | median length at 125K | checkpoints: q_action_spread (stalled?) "
             "| lengths from |", "|---|---|---|---|---|---|"]  # fmt: skip
    for row in rows:
        held = [s for s, v in row["first_part"].items() if v]
        missing = [s for s, v in row["first_part"].items() if v is None]
        gap = f" (no record at {spans(missing)})" if missing else ""
        cells = [f"{s // 1000}K {c['train/q_action_spread']:.3g} ({'yes' if c['stalled'] else 'no'})"
                 for s, c in row["checkpoints"].items()] or ["none committed"]  # fmt: skip
        source = f"buffer to {row['buffer_to'] // 1000}K, monitor after" if row["buffer_to"] else "monitor"
        points = f"{len(held)}/{len(STEPS) - len(missing)}{gap}"
        lines.append(f"| {row['run']} | {spans(held)} | {points} | {row['median_length'][N]:.0f} | {', '.join(cells)} "
                     f"| {source} |")  # fmt: skip
    lines += ["", "| algorithm | runs | first part at 125K | runs stalled at a committed checkpoint "
              "| committed checkpoints stalled |", "|---|---|---|---|---|"]  # fmt: skip
    summary = {}
    for algo in ALGORITHMS:
        mine = [r for r in rows if r["run"].split("-")[0] == algo]
        points = [c["stalled"] for r in mine for c in r["checkpoints"].values()]
        summary[algo] = {
            "runs": len(mine),
            "first_part_at_125k": sum(r["first_part"][N] for r in mine),
            "stalled_runs": sum(any(c["stalled"] for c in r["checkpoints"].values()) for r in mine),
            "stalled_checkpoints": [sum(points), len(points)],
        }
        s = summary[algo]
        stalled, read = s["stalled_checkpoints"]
        lines.append(f"| {algo} | {s['runs']} | {s['first_part_at_125k']} | {s['stalled_runs']} | {stalled} of {read} |")
    out.mkdir(parents=True, exist_ok=True)
    (out / "how_often.json").write_text(json.dumps({"runs": rows, "by_algorithm": summary}, indent=1) + "\n")
    (out / "how_often.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
