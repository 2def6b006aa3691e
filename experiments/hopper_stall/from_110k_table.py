"""
Issue 71, step 4a: the readouts of every run resumed from OMNet seed 0's stalled 110K checkpoint, at 115K-130K, read
exactly as the thresholds were (`thresholds.py`: 2560 buffer states, seed 0, the one-step probe), and each run's
verdict by the rule committed in README.md before the runs: a change *frees the stall* when the criterion is false at
125K and 130K while the control's is true; it *moves the critic* when q_action_spread reaches 0.5 at 130K.

    python experiments/hopper_stall/from_110k_table.py RUNS OUT   (RUNS/Hopper-v4/<label>-s0; writes OUT/from_110k.md, .json)
"""

import json
import pickle
import sys
from pathlib import Path

import numpy as np
import torch as th
from thresholds import KEYS, median_length

from sb3_omnet import OMNetSAC
from sb3_omnet.analysis.diagnose import buffer_observations, model_diagnostics, one_step_probe

LABELS = ("control", "ent0", "update-all", "adam", "delay5", "reset")
STEPS = (115_000, 120_000, 125_000, 130_000)
LENGTH_LINE, SPREAD_LINE = 300, 0.5  # the criterion's thresholds (README.md, "The stall criterion")


def stalled(row: dict) -> bool:
    return row["median_length"] < LENGTH_LINE and row["train/q_action_spread"] < SPREAD_LINE


def read_run(folder: Path, steps_read: tuple[int, ...] = STEPS) -> list[dict]:
    """:return: the readouts of the run in ``folder`` at each of ``steps_read`` that has a checkpoint, in order"""
    rows: list[dict] = []
    # the checkpoints keep only the newest buffer; it holds every earlier one (append-only, it never wraps)
    buffers = list(folder.glob("rl_model_replay_buffer_*_steps.pkl"))
    if not buffers or not (folder / "evaluations.npz").is_file():  # a run started, not yet at its first checkpoint
        return rows
    with np.load(folder / "evaluations.npz") as data:
        evaluations = {int(t): float(r.mean()) for t, r in zip(data["timesteps"], data["results"])}
    newest = max(buffers, key=lambda p: int(p.name.split("_")[-2]))
    with open(newest, "rb") as file:
        buffer = pickle.load(file)
    for steps in steps_read:
        model_path = folder / f"rl_model_{steps}_steps.zip"
        if not model_path.is_file() or steps > buffer.pos * buffer.n_envs:
            break
        model = OMNetSAC.load(model_path, device="cpu")
        th.manual_seed(0)
        values = model_diagnostics(model, buffer_observations(buffer, steps, 2560, np.random.default_rng(0)))
        values.update(one_step_probe(model, "Hopper-v4", seed=0))
        row = {"run": folder.name, "steps": steps, "eval": evaluations.get(steps)}
        row["median_length"] = median_length(buffer, steps)
        row.update({key: values.get(key) for key in KEYS})
        row["stalled"] = stalled(row)
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def verdicts(rows: list[dict]) -> dict[str, str]:
    by_run: dict[str, dict[int, dict]] = {}
    for row in rows:
        by_run.setdefault(row["run"].removesuffix("-s0"), {})[row["steps"]] = row
    control = by_run.get("control", {})
    control_stalled = all(s in control and control[s]["stalled"] for s in (125_000, 130_000))
    out = {}
    for label, at in by_run.items():
        if not all(s in at for s in (125_000, 130_000)):
            out[label] = "incomplete (no 125K and 130K checkpoints)"
            continue
        frees = not at[125_000]["stalled"] and not at[130_000]["stalled"]
        moves = at[130_000]["train/q_action_spread"] >= SPREAD_LINE
        if label == "control":
            out[label] = "stalled at 125K and 130K" if control_stalled else "the control left the stall: no change is judged"
            continue
        parts = [("frees the stall" if control_stalled else "not stalled at 125K and 130K (the control is not stalled)")
                 if frees else "does not free the stall",
                 "moves the critic (q_action_spread >= 0.5 at 130K)" if moves else "does not move the critic"]  # fmt: skip
        out[label] = "; ".join(parts)
    return out


def read_runs(runs: Path, labels: tuple[str, ...], steps_read: tuple[int, ...]) -> list[dict]:
    """:return: the readouts of every run ``runs/Hopper-v4/<label>-s0`` there is, label by label"""
    th.set_num_threads(1)
    rows = []
    for label in labels:
        folder = runs / "Hopper-v4" / f"{label}-s0"
        if folder.is_dir():
            rows += read_run(folder, steps_read)
    return rows


def main(runs: Path, out: Path) -> None:
    rows = read_runs(runs, LABELS, STEPS)
    write_tables(rows, verdicts(rows), out / "from_110k", "change")


def write_tables(rows: list[dict], judged: dict[str, str], stem: Path, what: str) -> None:
    """Write ``stem``.md (the readouts per run and checkpoint, then each run's verdict) and ``stem``.json."""
    header = ["run", "env step", "eval return", "median episode length (last 5K)", *KEYS, "stalled"]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for row in rows:
        cells = [row["run"], str(row["steps"]), f"{row['eval']:.1f}", f"{row['median_length']:.0f}"]
        cells += [f"{row[key]:.3g}" for key in KEYS] + ["yes" if row["stalled"] else "no"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", f"| {what} | verdict (README.md's rule) |", "|---|---|"]
    lines += [f"| {label} | {verdict} |" for label, verdict in judged.items()]
    stem.parent.mkdir(parents=True, exist_ok=True)
    stem.with_suffix(".json").write_text(json.dumps({"rows": rows, "verdicts": judged}, indent=1) + "\n")
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
