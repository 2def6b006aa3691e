"""
``sb3-omnet``: the command line. ``train``, ``enjoy`` and ``record-video`` are rl_zoo3's own commands with this
package's algorithms registered and its hyperparameter files as the default configuration::

    sb3-omnet train --algo omnet --env Hopper-v4 --seed 0 -tb runs --eval-freq 5000 --save-freq 10000
    sb3-omnet train --algo omnet --env Hopper-v4 --resume logs/omnet/Hopper-v4_1/rl_model_100000_steps.zip
    sb3-omnet enjoy --algo omnet --env Hopper-v4 -f logs --exp-id 1
    sb3-omnet record-video --algo omnet --env Hopper-v4 -f logs --exp-id 1 -n 1000

Errors in what is asked (unknown algorithm or env, malformed hyperparameter file, a hyperparameter the
algorithm does not accept, a bad value) print one line and exit with code 2.
"""

import argparse
import difflib
import runpy
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import gymnasium as gym
import yaml

import sb3_omnet  # registers this package's environments
from sb3_omnet.common.checkpoints import latest_checkpoint
from sb3_omnet.presets import HYPERPARAMS_DIR

COMMANDS = ("train", "enjoy", "record-video")


def _fail(command: str, message: str) -> None:
    print(f"sb3-omnet {command}: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _check_common(command: str, args: argparse.Namespace) -> None:
    algos = sb3_omnet.ALGORITHMS
    if args.algo not in algos:
        _fail(command, f"unknown algorithm {args.algo!r} (allowed: {', '.join(algos)})")
    for module in args.gym_packages:
        try:
            __import__(module)
        except ImportError as error:
            _fail(command, f"--gym-packages: cannot import {module!r}: {error}")
    if args.env not in gym.registry:
        close = difflib.get_close_matches(args.env, list(gym.registry), n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        _fail(command, f"unknown environment {args.env!r}: not a registered gymnasium id{hint}")


def _check_hyperparameters(args: argparse.Namespace) -> None:
    from sb3_omnet.zoo import accepted_hyperparameters

    path = Path(args.conf_file) if args.conf_file else HYPERPARAMS_DIR / f"{args.algo}.yml"
    if path.suffix in (".yml", ".yaml"):
        if not path.is_file():
            _fail("train", f"hyperparameter file {path} does not exist")
        try:
            with open(path) as file:
                table = yaml.safe_load(file)
        except yaml.YAMLError as error:
            where = getattr(error, "problem_mark", None)
            line = f" (line {where.line + 1})" if where is not None else ""
            _fail("train", f"malformed hyperparameter file {path}{line}: {getattr(error, 'problem', error)}")
        if not isinstance(table, dict) or not all(isinstance(v, dict) for v in table.values()):
            _fail("train", f"malformed hyperparameter file {path}: expected a mapping of env id -> hyperparameters")
        if args.env not in table and "default" not in table:
            _fail("train", f"hyperparameter file {path} has no entry for {args.env!r} and no 'default' entry")
        given = dict(table.get(args.env, table.get("default")))
    else:
        given = {}
    for item in args.hyperparams or []:
        if ":" not in item:
            _fail("train", f"-params {item!r}: use name:value")
        given[item.split(":", 1)[0]] = None
    allowed = accepted_hyperparameters(args.algo)
    for key in given:
        if key not in allowed:
            _fail("train", f"hyperparameter {key!r} is not accepted by {args.algo} (allowed: {', '.join(sorted(allowed))})")


def _preparse(command: str, argv: Sequence[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--algo", default="omnet")
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--gym-packages", nargs="+", default=[])
    parser.add_argument("-conf", "--conf-file", default=None)
    parser.add_argument("-params", "--hyperparams", nargs="+", default=None)
    parser.add_argument("-i", "--trained-agent", default="")
    args, _ = parser.parse_known_args(argv)
    return args


def _run_zoo(command: str, argv: list[str], entry: Callable[[], object]) -> None:
    from sb3_omnet.common.ensemble_sac import NonFiniteError
    from sb3_omnet.zoo import UsageError, register

    register()
    saved = sys.argv
    sys.argv = [f"sb3-omnet {command}", *argv]
    try:
        entry()
    except UsageError as error:
        _fail(command, str(error).splitlines()[0] if str(error) else type(error.__cause__).__name__)
    except NonFiniteError as error:  # the model and replay buffer were saved; say where, without a traceback
        print(f"sb3-omnet {command}: error: {error}", file=sys.stderr)
        raise SystemExit(1) from None
    finally:
        sys.argv = saved


def train(argv: list[str]) -> None:
    """``sb3-omnet train``: rl_zoo3's ``train`` with this package's algorithms and hyperparameter files."""
    argv = ["-i" if a == "--resume" else a for a in argv]
    if "-i" in argv and argv.index("-i") + 1 < len(argv) and Path(argv[argv.index("-i") + 1]).is_dir():
        folder = argv[argv.index("-i") + 1]  # a run folder: its newest complete checkpoint
        newest = latest_checkpoint(folder)
        if newest is None:
            _fail("train", f"--resume {folder}: no complete checkpoint (model zip with its replay buffer) in that folder")
        argv[argv.index("-i") + 1] = str(newest)
    args = _preparse("train", argv)
    if "--help" not in argv and "-h" not in argv:
        _check_common("train", args)
        _check_hyperparameters(args)
        if args.trained_agent and (not args.trained_agent.endswith(".zip") or not Path(args.trained_agent).is_file()):
            _fail("train", f"--resume {args.trained_agent!r}: not a checkpoint .zip file")
    if not args.conf_file:
        argv = [*argv, "-conf", str(HYPERPARAMS_DIR / f"{args.algo}.yml")]
    if "--algo" not in argv:
        argv = [*argv, "--algo", args.algo]
    if sys.stdout.isatty() and not {"-P", "--progress"} & set(argv):
        argv.append("-P")  # a progress bar with ETA on interactive runs

    import rl_zoo3.train

    from sb3_omnet.zoo import OMNetExperimentManager

    rl_zoo3.train.ExperimentManager = OMNetExperimentManager  # type: ignore[misc]
    _run_zoo("train", argv, rl_zoo3.train.train)


def enjoy(argv: list[str]) -> None:
    """``sb3-omnet enjoy``: rl_zoo3's ``enjoy`` (watch a trained agent)."""
    if "--help" not in argv and "-h" not in argv:
        _check_common("enjoy", _preparse("enjoy", argv))
    from rl_zoo3.enjoy import enjoy as zoo_enjoy

    _run_zoo("enjoy", argv, zoo_enjoy)


def record_video(argv: list[str]) -> None:
    """``sb3-omnet record-video``: rl_zoo3's ``record_video`` (record a trained agent to mp4)."""
    if "--help" not in argv and "-h" not in argv:
        _check_common("record-video", _preparse("record-video", argv))
    _run_zoo("record-video", argv, lambda: runpy.run_module("rl_zoo3.record_video", run_name="__main__"))


def main(argv: Sequence[str] | None = None) -> None:
    """Entry point of ``sb3-omnet`` and ``python -m sb3_omnet``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        print(f"commands: {', '.join(COMMANDS)}; 'sb3-omnet COMMAND --help' lists a command's options")
        raise SystemExit(0 if argv else 2)
    command, rest = argv[0], argv[1:]
    handlers = {"train": train, "enjoy": enjoy, "record-video": record_video}
    if command not in handlers:
        _fail(command, f"unknown command (allowed: {', '.join(COMMANDS)})")
    handlers[command](rest)
