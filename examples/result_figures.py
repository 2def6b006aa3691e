"""
The paper's result figures (Figures 2, 3, 4 and 9) at a chosen scale: a sweep, then
``sb3-omnet plot`` (learning curves with confidence bands, the normalized-score table, the FLOPs-vs-score
scatter, normalized-score curves, value-bias curves).

    python examples/result_figures.py --scale tiny     # seconds: Pendulum-v1, 3 algorithms, 2 seeds, 300 env steps
    python examples/result_figures.py --scale small    # experiments/early_sweeps' hopper_small grid: Hopper-v4, 30K env steps
    python examples/result_figures.py --scale paper    # the shipped main grid: 4 MuJoCo envs, 10 seeds, 300K steps

Equivalent commands: ``sb3-omnet sweep main`` then ``sb3-omnet plot sweeps/main``.
"""

import argparse
from pathlib import Path

import yaml

from sb3_omnet.cli import main
from sb3_omnet.sweeps.grid import load_grid

TINY = {
    "envs": ["Pendulum-v1"], "seeds": 2, "n_timesteps": 300, "algos": ["omnet", "sac20", "redq"],
    "hyperparams": {"learning_starts": 100, "gradient_steps": 2,
                    "callback": [{"sb3_omnet.callbacks.ValueBiasCallback": {"eval_freq": 150, "n_pairs": 200}}]},
    "train_args": "--eval-freq 100 --eval-episodes 2",
}  # fmt: skip
#: a grid shipped with the package (by name) or an experiment's grid file (by path)
SMALL_GRID = Path(__file__).resolve().parents[1] / "experiments" / "early_sweeps" / "grids" / "hopper_small.yml"
SCALES = {"tiny": ("main", TINY, 100), "small": (SMALL_GRID, {}, 10_000), "paper": ("main", {}, 50_000)}


def run(scale: str, folder: Path, out: Path, cpus: int | None = None) -> None:
    shipped, overrides, last_steps = SCALES[scale]
    grid = load_grid(shipped) | overrides | {"folder": str(folder)}
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "grid.yml").write_text(yaml.safe_dump(grid, sort_keys=False))
    main(["sweep", str(folder / "grid.yml"), "--no-progress"] + (["--num-cpus", str(cpus)] if cpus else []))
    main(["plot", str(folder), "-o", str(out), "--last-steps", str(last_steps)])


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scale", choices=SCALES, default="tiny")
    parser.add_argument("--folder", type=Path, default=None, help="sweep folder (default: sweeps/results_<scale>)")
    parser.add_argument("--out", type=Path, default=None, help="figures folder (default: <folder>/figures)")
    parser.add_argument("--num-cpus", type=int, default=None, help="CPUs of the local Ray (default: all)")
    args = parser.parse_args()
    folder = args.folder or Path(f"sweeps/results_{args.scale}")
    run(args.scale, folder, args.out or folder / "figures", args.num_cpus)
