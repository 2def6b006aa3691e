"""
The paper's exploration figures on the 2-D maze (Section 4.2, Figures 5-7), at a chosen scale: the OMNet actor
against a dense actor (both with OMNet's critic), run as a sweep, then the visitation maps with the fraction of
cells visited, the success rates, and one run's per-subnet trajectory map.

    python examples/maze_exploration.py --scale tiny     # seconds: 2 seeds, 300 env steps (a smoke test)
    python examples/maze_exploration.py --scale small    # the shipped maze grid: 10 seeds, 3000 env steps
    python examples/maze_exploration.py --scale paper    # 10 seeds, 30K env steps

Equivalent commands: ``sb3-omnet sweep maze``, ``sb3-omnet maze-visitation``, ``sb3-omnet trajectories``.
"""

import argparse
from pathlib import Path

import yaml

from sb3_omnet.cli import main
from sb3_omnet.sweeps.grid import load_grid

SCALES = {  # grid overrides, and the K's of the visitation maps
    "tiny": ({"seeds": 2, "n_timesteps": 300, "hyperparams": {"learning_starts": 100, "gradient_steps": 2},
              "train_args": "--eval-freq 100 --eval-episodes 2 --save-freq 100"}, [50, 100, 200]),
    "small": ({}, [100, 500, 1000]),
    "paper": ({"n_timesteps": 30_000, "train_args": "--eval-freq 1000 --eval-episodes 5 --save-freq 2500"}, [100, 500, 1000]),
}  # fmt: skip


def run(scale: str, folder: Path, out: Path, cpus: int | None = None) -> None:
    overrides, steps = SCALES[scale]
    grid = load_grid("maze") | overrides | {"folder": str(folder)}
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "grid.yml").write_text(yaml.safe_dump(grid, sort_keys=False))
    sweep = ["sweep", str(folder / "grid.yml"), "--no-progress"] + (["--num-cpus", str(cpus)] if cpus else [])
    main(sweep)
    main(["maze-visitation", str(folder), "-o", str(out), "--steps", *map(str, steps), "--labels", "omnet", "omnet-dense"])
    main(["trajectories", str(folder / "omnet/omnet/PointMaze2D-v0_1"), "-o", str(out)])


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scale", choices=SCALES, default="tiny")
    parser.add_argument("--folder", type=Path, default=None, help="sweep folder (default: sweeps/maze_<scale>)")
    parser.add_argument("--out", type=Path, default=None, help="figures folder (default: <folder>/figures)")
    parser.add_argument("--num-cpus", type=int, default=None, help="CPUs of the local Ray (default: all)")
    args = parser.parse_args()
    folder = args.folder or Path(f"sweeps/maze_{args.scale}")
    run(args.scale, folder, args.out or folder / "figures", args.num_cpus)
