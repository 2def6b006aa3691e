"""
Rebuild minimal run folders (rl_zoo3's layout) from the per-seed tables of a committed ``sb3-omnet plot`` summary, for
runs whose folders are gone: ``evaluations.npz`` holding each seed's mean return at each evaluation (the table's, to
0.1) and ``value_bias.npz`` holding its normalized bias (to 0.01) and, where the table has its column, the bias
Q - G itself. ``sb3-omnet plot`` reads them as it reads real
runs, so later runs can be compared with earlier ones at equal env steps; the per-episode returns are lost (every
episode of an evaluation holds the mean).

    python docs/results/rebuild_runs.py docs/results/hopper_decisive_30k/summary.md runs/rebuilt
"""

import re
import sys
from pathlib import Path

import numpy as np

# label | env | env steps | mean ± std | per seed [| Q - G per seed: the value-bias table since it has the column]
ROW = re.compile(r"^\| (\S+) \| (\S+) \| (\d+) \| [^|]+ \| ([^|]+) \|(?: ([^|]+) \|)?$")


def tables(summary: str) -> dict[str, dict[tuple[str, str], dict[int, list[float]]]]:
    """:return: "returns", "bias" and "raw bias" (Q - G): (label, env) -> env step -> the per-seed values"""
    found: dict[str, dict] = {"returns": {}, "bias": {}, "raw bias": {}}
    section = None
    for line in summary.splitlines():
        if line.startswith("Evaluation returns"):
            section = "returns"
        elif line.startswith("Normalized value bias"):
            section = "bias"
        match = ROW.match(line)
        if section and match:
            label, env, step, per_seed, raw = match.groups()
            found[section].setdefault((label, env), {})[int(step)] = [float(v) for v in per_seed.split(",")]
            if section == "bias" and raw is not None:
                found["raw bias"].setdefault((label, env), {})[int(step)] = [float(v) for v in raw.split(",")]
    return found


def main(summary_path: str, out: str) -> None:
    found = tables(Path(summary_path).read_text())
    for (label, env), by_step in found["returns"].items():
        steps = sorted(by_step)
        per_seed = np.array([by_step[s] for s in steps])  # (steps, seeds)
        bias = found["bias"].get((label, env), {})
        raw = found["raw bias"].get((label, env), {})
        for seed in range(per_seed.shape[1]):
            folder = Path(out) / label / label / f"{env}_{seed + 1}"
            (folder / env).mkdir(parents=True, exist_ok=True)
            (folder / env / "args.yml").write_text(
                f"!!python/object/apply:collections.OrderedDict\n- - - algo\n    - {label}\n  - - seed\n    - {seed}\n"
            )
            results = np.repeat(per_seed[:, seed : seed + 1], 10, axis=1)
            np.savez(folder / "evaluations.npz", timesteps=np.array(steps), results=results, ep_lengths=np.ones_like(results))
            if bias:
                bias_steps = sorted(bias)
                arrays = {"normalized_mean": np.array([bias[s][seed] for s in bias_steps])}
                if raw:
                    arrays["mean"] = np.array([raw[s][seed] for s in bias_steps])
                np.savez(folder / "value_bias.npz", timesteps=np.array(bias_steps, dtype=float), **arrays)
            print(folder)


if __name__ == "__main__":
    main(*sys.argv[1:3])
