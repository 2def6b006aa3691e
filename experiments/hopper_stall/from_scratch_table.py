"""
Issue 71, step 4c: the readouts of OMNet seed 0's runs from scratch on Hopper-v4 (the unchanged preset and one change
each: layer norm in the critic only, in the actor only, sparsity 0, the masks off the critic's action-input columns)
at 15K, 20K and 25K, read exactly as the thresholds were (`thresholds.py`: 2560 buffer states, seed 0, the one-step
probe), and each variant's verdict by the rule committed in README.md before the runs: a variant *avoids the stall*
when the criterion is false at 20K and 25K where the unchanged run's is true at both.

    python experiments/hopper_stall/from_scratch_table.py RUNS OUT
    (reads RUNS/Hopper-v4/<label>-s0; writes OUT/from_scratch.md and OUT/from_scratch.json)
"""

import sys
from pathlib import Path

from from_110k_table import read_runs, write_tables

LABELS = ("unchanged", "ln-critic", "ln-actor", "dense", "actions-unmasked")
STEPS = (15_000, 20_000, 25_000)
JUDGED = (20_000, 25_000)


def verdicts(rows: list[dict]) -> dict[str, str]:
    by_run: dict[str, dict[int, dict]] = {}
    for row in rows:
        by_run.setdefault(row["run"].removesuffix("-s0"), {})[row["steps"]] = row
    unchanged = by_run.get("unchanged", {})
    baseline_stalled = all(s in unchanged and unchanged[s]["stalled"] for s in JUDGED)
    out = {}
    for label, at in by_run.items():
        if not all(s in at for s in JUDGED):
            out[label] = "incomplete (no 20K and 25K checkpoints)"
        elif label == "unchanged":
            out[label] = "stalled at 20K and 25K" if baseline_stalled else "not stalled at both: no variant is judged"
        elif any(at[s]["stalled"] for s in JUDGED):
            out[label] = "does not avoid the stall"
        else:
            out[label] = "avoids the stall" if baseline_stalled else "not judged (the unchanged run is not stalled at both)"
    return out


def main(runs: Path, out: Path) -> None:
    rows = read_runs(runs, LABELS, STEPS)
    write_tables(rows, verdicts(rows), out / "from_scratch", "variant")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
