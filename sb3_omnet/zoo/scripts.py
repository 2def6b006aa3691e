"""
rl_zoo3's scripts (``train``, ``enjoy``, ``record_video``, ``push_to_hub``, ``load_from_hub``) with this package's
algorithms registered and its hyperparameter files as the default configuration, checked first: an error in what is
asked prints one line and exits with code 2 (:func:`~sb3_omnet.common.usage.fail`). The command line
(:mod:`sb3_omnet.cli`) names them in its table, and a sweep's trial (:mod:`sb3_omnet.sweeps.trials`) calls
:func:`train` directly.
"""

import argparse
import difflib
import importlib.util
import runpy
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import gymnasium as gym
import yaml

import sb3_omnet.envs  # noqa: F401  (registers this package's environments)
from sb3_omnet.common.checkpoints import latest_checkpoint
from sb3_omnet.common.usage import fail, missing_extra
from sb3_omnet.presets import HYPERPARAMS_DIR
from sb3_omnet.registry import ALGORITHMS

#: torch threads of ``sb3-omnet train`` unless ``--num-threads`` says otherwise (rl_zoo3: torch's default, one per core).
#: Measured (docs/benchmarks.md, "Torch threads", 2 cores): a second thread speeds a run that is alone by 1.4-1.9x, but
#: two runs side by side with two threads each take 1.3-4.5x as long per gradient step as with one thread each
TRAIN_TORCH_THREADS = 1


def check_common(command: str, args: argparse.Namespace) -> None:
    algos = ALGORITHMS
    if args.algo not in algos:
        fail(command, f"unknown algorithm {args.algo!r} (allowed: {', '.join(algos)})")
    for module in args.gym_packages:
        try:
            __import__(module)
        except ImportError as error:
            fail(command, f"--gym-packages: cannot import {module!r}: {error}")
    if args.env not in gym.registry:
        close = difflib.get_close_matches(args.env, list(gym.registry), n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        fail(command, f"unknown environment {args.env!r}: not a registered gymnasium id{hint}")


def check_hyperparameters(args: argparse.Namespace) -> None:
    from sb3_omnet.presets import fallback_message, preset_entry
    from sb3_omnet.zoo.algos import accepted_hyperparameters

    path = Path(args.conf_file) if args.conf_file else HYPERPARAMS_DIR / f"{args.algo}.yml"
    if path.suffix in (".yml", ".yaml"):
        if not path.is_file():
            fail("train", f"hyperparameter file {path} does not exist")
        try:
            with open(path) as file:
                table = yaml.safe_load(file)
        except yaml.YAMLError as error:
            where = getattr(error, "problem_mark", None)
            line = f" (line {where.line + 1})" if where is not None else ""
            fail("train", f"malformed hyperparameter file {path}{line}: {getattr(error, 'problem', error)}")
        if not isinstance(table, dict) or not all(isinstance(v, dict) for v in table.values()):
            fail("train", f"malformed hyperparameter file {path}: expected a mapping of env id -> hyperparameters")
        found, fell_back = preset_entry(table, args.env)
        if found is None:
            fail("train", f"hyperparameter file {path} has no entry for {args.env!r} and no 'default' entry")
        if fell_back:
            print(f"sb3-omnet train: {fallback_message(args.algo, args.env, str(path))}", file=sys.stderr)
        given = dict(found)
    else:
        given = {}
    for item in args.hyperparams or []:
        if ":" not in item:
            fail("train", f"-params {item!r}: use name:value")
        given[item.split(":", 1)[0]] = None
    allowed = accepted_hyperparameters(args.algo)
    for key in given:
        if key not in allowed:
            fail("train", f"hyperparameter {key!r} is not accepted by {args.algo} (allowed: {', '.join(sorted(allowed))})")


def preparse(command: str, argv: Sequence[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--algo", default="omnet")
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--gym-packages", nargs="+", default=[])
    parser.add_argument("-conf", "--conf-file", default=None)
    parser.add_argument("-params", "--hyperparams", nargs="+", default=None)
    parser.add_argument("-i", "--trained-agent", default="")
    args, _ = parser.parse_known_args(argv)
    return args


def run_zoo(command: str, argv: list[str], entry: Callable[[], object]) -> None:
    from sb3_omnet.core.ensemble_sac import NonFiniteError
    from sb3_omnet.zoo.algos import register
    from sb3_omnet.zoo.exp_manager import UsageError

    register()
    saved = sys.argv
    sys.argv = [f"sb3-omnet {command}", *argv]
    try:
        entry()
    except UsageError as error:
        fail(command, str(error).splitlines()[0] if str(error) else type(error.__cause__).__name__)
    except NonFiniteError as error:  # the model and replay buffer were saved; say where, without a traceback
        print(f"sb3-omnet {command}: error: {error}", file=sys.stderr)
        raise SystemExit(1) from None
    except (AssertionError, ValueError) as error:  # rl_zoo3 finds no model folder, experiment or file: say which, in one line
        if not _raised_in(error, "get_model_path"):
            raise
        fail(command, f"{error} (give -f FOLDER, --algo and --exp-id as sb3-omnet train wrote them)")
    finally:
        sys.argv = saved


def _raised_in(error: BaseException, function: str) -> bool:
    """Whether ``error`` was raised inside a function of that name (the innermost frame of its traceback)."""
    trace = error.__traceback__
    while trace is not None and trace.tb_next is not None:
        trace = trace.tb_next
    return trace is not None and trace.tb_frame.f_code.co_name == function


def train(argv: list[str]) -> None:
    """``sb3-omnet train``: rl_zoo3's ``train`` with this package's algorithms and hyperparameter files."""
    argv = ["-i" if a == "--resume" else a for a in argv]
    run_folder = None
    if "--run-folder" in argv:  # ours, not rl_zoo3's: the run's exact folder
        where = argv.index("--run-folder")
        if where + 1 >= len(argv):
            fail("train", "--run-folder needs a folder")
        run_folder = argv[where + 1]
        del argv[where : where + 2]
    if "-i" in argv and argv.index("-i") + 1 < len(argv) and Path(argv[argv.index("-i") + 1]).is_dir():
        folder = argv[argv.index("-i") + 1]  # a run folder: its newest complete checkpoint
        newest = latest_checkpoint(folder)
        if newest is None:
            fail("train", f"--resume {folder}: no complete checkpoint (model zip with its replay buffer) in that folder")
        argv[argv.index("-i") + 1] = str(newest)
    if "--track" in argv and importlib.util.find_spec("wandb") is None:
        missing_extra("train", "wandb")
    args = preparse("train", argv)
    if "--help" not in argv and "-h" not in argv:
        check_common("train", args)
        check_hyperparameters(args)
        if args.trained_agent and (not args.trained_agent.endswith(".zip") or not Path(args.trained_agent).is_file()):
            fail("train", f"--resume {args.trained_agent!r}: not a checkpoint .zip file")
    if not args.conf_file:
        argv = [*argv, "-conf", str(HYPERPARAMS_DIR / f"{args.algo}.yml")]
    if "--algo" not in argv:
        argv = [*argv, "--algo", args.algo]
    if "--num-threads" not in argv:
        argv = [*argv, "--num-threads", str(TRAIN_TORCH_THREADS)]
    if sys.stdout.isatty() and not {"-P", "--progress"} & set(argv):
        argv.append("-P")  # a progress bar with ETA on interactive runs

    import rl_zoo3.train

    from sb3_omnet.zoo.exp_manager import OMNetExperimentManager

    rl_zoo3.train.ExperimentManager = OMNetExperimentManager  # type: ignore[misc]
    OMNetExperimentManager.run_folder = run_folder
    run_zoo("train", argv, rl_zoo3.train.train)


def enjoy(argv: list[str]) -> None:
    """``sb3-omnet enjoy``: rl_zoo3's ``enjoy`` (watch a trained agent)."""
    if "--help" not in argv and "-h" not in argv:
        check_common("enjoy", preparse("enjoy", argv))
    from rl_zoo3.enjoy import enjoy as zoo_enjoy

    run_zoo("enjoy", argv, zoo_enjoy)


def record_video(argv: list[str]) -> None:
    """``sb3-omnet record-video``: rl_zoo3's ``record_video`` (record a trained agent to mp4)."""
    if "--help" not in argv and "-h" not in argv:
        check_common("record-video", preparse("record-video", argv))
    run_zoo("record-video", argv, lambda: runpy.run_module("rl_zoo3.record_video", run_name="__main__"))


def push_to_hub(argv: list[str]) -> None:
    """``sb3-omnet push-to-hub``: rl_zoo3's ``push_to_hub`` (evaluate, model card, upload to the Hugging Face Hub)."""
    if "--help" not in argv and "-h" not in argv:
        check_common("push-to-hub", preparse("push-to-hub", argv))
    from sb3_omnet.zoo import hub

    run_zoo("push-to-hub", argv, hub.push_to_hub)


def load_from_hub(argv: list[str]) -> None:
    """``sb3-omnet load-from-hub``: rl_zoo3's ``load_from_hub`` (a shared model into rl_zoo3's log layout)."""
    if "--help" not in argv and "-h" not in argv:
        check_common("load-from-hub", preparse("load-from-hub", argv))
    from sb3_omnet.zoo import hub

    run_zoo("load-from-hub", argv, hub.load_from_hub)
