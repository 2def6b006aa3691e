"""``sb3-omnet sweep`` and ``sb3-omnet sweep-status``: a grid of trainings run on Ray, and how far it got."""

import argparse
from pathlib import Path

import yaml

from sb3_omnet.common.usage import fail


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
