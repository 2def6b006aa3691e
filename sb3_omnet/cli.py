"""
``sb3-omnet``: the command line. ``train``, ``enjoy``, ``record-video``, ``push-to-hub`` and ``load-from-hub`` are
rl_zoo3's own commands with this package's algorithms registered and its hyperparameter files as the default
configuration::

    sb3-omnet train --algo omnet --env Hopper-v4 --seed 0 -tb runs --eval-freq 5000 --save-freq 10000
    sb3-omnet train --algo omnet --env Hopper-v4 --resume logs/omnet/Hopper-v4_1/rl_model_100000_steps.zip
    sb3-omnet train --algo omnet --env Hopper-v4 --run-folder runs/omnet-seed0   # this exact run folder
    sb3-omnet enjoy --algo omnet --env Hopper-v4 -f logs --exp-id 1
    sb3-omnet record-video --algo omnet --env Hopper-v4 -f logs --exp-id 1 -n 1000
    sb3-omnet push-to-hub --algo omnet --env Hopper-v4 -f logs --exp-id 1 -orga ORGANIZATION
    sb3-omnet load-from-hub --algo omnet --env Hopper-v4 -f logs -orga ORGANIZATION

``sweep`` runs a grid of such trainings on Ray (an embedded local Ray, or a cluster with ``--address``);
``sweep-status`` shows how far a sweep got::

    sb3-omnet sweep main -f sweeps/main                      # a grid shipped with the package (sb3_omnet/grids)
    sb3-omnet sweep --algos omnet sac20 --envs Hopper-v4 --seeds 0 1 -n 30000 --axis policy_kwargs.sparsity=0.3,0.7
    sb3-omnet sweep-status sweeps/main

``plot``, ``maze-visitation`` and ``trajectories`` draw the paper's figures from run folders (PNG and PDF, with the
numbers behind them in markdown and JSON)::

    sb3-omnet plot sweeps/main -o figures/main
    sb3-omnet maze-visitation sweeps/maze -o figures/maze --steps 100 500 1000
    sb3-omnet trajectories sweeps/maze/omnet/omnet/PointMaze2D-v0_1 -o figures/maze

``run-cost`` reads what a run cost, in minutes per 1000 env steps after its warm-up, from its ``monitor.csv``::

    sb3-omnet run-cost runs/omnet-seed0 runs/sac20-seed0

Errors in what is asked (unknown algorithm or env, malformed hyperparameter file, a hyperparameter the
algorithm does not accept, a bad value) print one line and exit with code 2.
"""

import argparse
import importlib.util
import sys
from collections.abc import Sequence
from pathlib import Path

import yaml

from sb3_omnet.zoo_commands import EXTRAS, NEEDS, enjoy, fail, load_from_hub, missing_extra, push_to_hub, record_video, train

COMMANDS = (
    "train", "enjoy", "record-video", "push-to-hub", "load-from-hub", "sweep", "sweep-status", "plot", "maze-visitation",
    "trajectories", "diagnose", "value-bias", "run-cost",
)  # fmt: skip


def _sweep_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sb3-omnet sweep", description="Run a grid of trainings on Ray.")
    parser.add_argument("grid", nargs="?", help="a grid file, or the name of a shipped grid (main, sparsity, ...)")
    parser.add_argument("--algos", nargs="+", help="algorithms (with a grid file: run only these)")
    parser.add_argument("--envs", nargs="+", help="gymnasium env ids")
    parser.add_argument("--seeds", nargs="+", type=int, help="seeds (default: 0)")
    parser.add_argument("-n", "--n-timesteps", type=int, help="env steps per trial")
    parser.add_argument(
        "--axis",
        action="append",
        default=[],
        metavar="NAME=V1,V2",
        help="a hyperparameter axis (policy kwargs as policy_kwargs.NAME); repeat for a product",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a fixed hyperparameter for every trial (policy kwargs as policy_kwargs.NAME)",
    )
    parser.add_argument("--train-args", help="further sb3-omnet train arguments, e.g. '--eval-freq 5000'")
    parser.add_argument("-f", "--folder", help="sweep folder (default: the grid's 'folder', else sweeps/<grid name>)")
    parser.add_argument("--address", help="address of a running Ray cluster (default: start a local Ray)")
    parser.add_argument("--num-cpus", type=int, help="CPUs of the local Ray (default: all)")
    parser.add_argument("--cpus-per-trial", type=int, default=1)
    parser.add_argument("--gpus-per-trial", type=float, default=0.0)
    parser.add_argument("--max-retries", type=int, default=2, help="attempts after the first for a failing trial")
    parser.add_argument("--dry-run", action="store_true", help="list the trials and their state, run nothing")
    parser.add_argument("--no-progress", action="store_true")
    return parser  # fmt: skip


def _sweep_grid(args: argparse.Namespace) -> tuple[dict, str]:
    from sb3_omnet.sweeps.grid import GridError, load_grid

    try:
        grid = load_grid(args.grid) if args.grid else {}
    except GridError as error:
        fail("sweep", str(error))
    if args.envs:
        grid["envs"] = args.envs
    if args.seeds:
        grid["seeds"] = args.seeds
    if args.n_timesteps is not None:
        grid["n_timesteps"] = args.n_timesteps
    if args.train_args:
        grid["train_args"] = args.train_args
    if args.algos and "experiments" not in grid:
        grid["algos"] = args.algos
    for flag, items, key in (("--axis", args.axis, "axes"), ("--set", args.set, "hyperparams")):
        for item in items:
            name, _, values = item.partition("=")
            if not name or not values:
                fail(
                    "sweep",
                    f"{flag} {item!r}: use NAME=VALUE{',V2' if key == 'axes' else ''} (e.g. policy_kwargs.sparsity=0.3)",
                )
            try:
                grid.setdefault(key, {})[name] = yaml.safe_load(f"[{values}]" if key == "axes" else values)
            except yaml.YAMLError:
                fail("sweep", f"{flag} {item!r}: cannot read the value(s) {values!r}")
    name = Path(args.grid).stem if args.grid else "sweep"
    return grid, args.folder or grid.get("folder") or f"sweeps/{name}"


def sweep(argv: list[str]) -> None:
    """``sb3-omnet sweep``: expand a grid into trials and run the unfinished ones on Ray."""
    from sb3_omnet.sweeps.grid import GridError, expand
    from sb3_omnet.sweeps.runner import format_summary, run_sweep
    from sb3_omnet.sweeps.trials import trial_state

    args = _sweep_parser().parse_args(argv)
    if not args.grid and not args.algos:
        fail("sweep", "give a grid file (or a shipped grid's name) or --algos and --envs")
    for name in ("cpus_per_trial", "max_retries", "num_cpus"):
        value = getattr(args, name)
        if value is not None and value < (0 if name == "max_retries" else 1):
            fail("sweep", f"--{name.replace('_', '-')} {value}: must be >= {0 if name == 'max_retries' else 1}")
    if args.gpus_per_trial < 0:
        fail("sweep", f"--gpus-per-trial {args.gpus_per_trial}: must be >= 0")
    grid, folder = _sweep_grid(args)
    try:
        trials = expand(grid)
    except GridError as error:
        fail("sweep", str(error))
    if args.algos and "experiments" in grid:
        trials = [t for t in trials if t.algo in args.algos]
    if args.dry_run:
        for trial in trials:
            print(f"{trial_state(folder, trial):12} {trial.name}")
        return
    try:
        by_state = run_sweep(trials, folder, grid, args.address, args.num_cpus, args.cpus_per_trial, args.gpus_per_trial,
                             args.max_retries, progress=not args.no_progress)  # fmt: skip
    except GridError as error:
        fail("sweep", str(error))
    print(format_summary(by_state))
    if by_state["failed"] or by_state["interrupted"]:
        raise SystemExit(1)


def sweep_status(argv: list[str]) -> None:
    """``sb3-omnet sweep-status FOLDER``: the trials of a sweep by state, with their folders."""
    from sb3_omnet.sweeps.grid import GridError, Trial, expand, load_grid
    from sb3_omnet.sweeps.runner import GRID_COPY, format_summary, grid_copies, summarize, trials_on_disk
    from sb3_omnet.sweeps.trials import read_state

    parser = argparse.ArgumentParser(prog="sb3-omnet sweep-status", description="Show how far a sweep got.")
    parser.add_argument("folder", help="a sweep folder (holding sweep.yml), or a grid file")
    parser.add_argument("-v", "--verbose", action="store_true", help="list every trial's folder")
    args = parser.parse_args(argv)
    sources = grid_copies(args.folder) if Path(args.folder).is_dir() else [Path(args.folder)]
    if not sources or not sources[0].is_file():
        fail("sweep-status", f"{args.folder}: neither a sweep folder (no {GRID_COPY} in it) nor a grid file")
    trials_by_name: dict[str, Trial] = {}  # the trials of every grid run on the folder; the latest grid's settings first
    try:
        for source in sources:
            grid = load_grid(source)
            for trial in expand(grid):
                trials_by_name.setdefault(trial.name, trial)
    except GridError as error:
        fail("sweep-status", str(error))
    if Path(args.folder).is_dir():  # and the trials run there by grids whose copy is gone
        for trial in trials_on_disk(args.folder):
            trials_by_name.setdefault(trial.name, trial)
    trials = list(trials_by_name.values())
    folder = args.folder if Path(args.folder).is_dir() else grid.get("folder") or f"sweeps/{sources[0].stem}"
    by_state = summarize(trials, folder)
    print(f"sweep {folder}: " + format_summary(by_state, verbose=args.verbose))
    walls = [float(read_state(Path(run)).get("wall_s", 0.0)) for run in by_state["done"]]
    if walls:
        print(f"training time of the finished trials: {sum(walls) / 3600:.2f} h in all, {max(walls) / 60:.1f} min the longest")


def main(argv: Sequence[str] | None = None) -> None:
    """Entry point of ``sb3-omnet`` and ``python -m sb3_omnet``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        print(f"commands: {', '.join(COMMANDS)}; 'sb3-omnet COMMAND --help' lists a command's options")
        raise SystemExit(0 if argv else 2)
    command, rest = argv[0], argv[1:]
    from sb3_omnet.analysis import commands

    handlers = {"train": train, "enjoy": enjoy, "record-video": record_video, "push-to-hub": push_to_hub,
                "load-from-hub": load_from_hub, "sweep": sweep, "sweep-status": sweep_status,
                "plot": commands.plot, "maze-visitation": commands.maze_visitation,
                "trajectories": commands.trajectories, "diagnose": commands.diagnose,
                "value-bias": commands.value_bias, "run-cost": commands.run_cost}  # fmt: skip
    if command not in handlers:
        fail(command, f"unknown command (allowed: {', '.join(COMMANDS)})")
    for module in NEEDS.get(command, ()):
        if importlib.util.find_spec(module) is None:
            missing_extra(command, module)
    try:
        handlers[command](rest)
    except commands.CommandError as error:
        fail(command, str(error))
    except ModuleNotFoundError as error:  # an optional package imported on the way
        top = (error.name or "").partition(".")[0]
        if top not in EXTRAS:
            raise
        missing_extra(command, top)
