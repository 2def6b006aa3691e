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

import importlib
import importlib.util
import sys
from collections.abc import Callable, Sequence
from typing import NamedTuple

from sb3_omnet.common.usage import EXTRAS, CommandError, fail, missing_extra


class Command(NamedTuple):
    """One command of ``sb3-omnet``: where its handler lives (imported when the command runs) and what it needs."""

    name: str
    handler: str  # "module:function"; the function takes the command's arguments and builds its own parser
    summary: str
    needs: tuple[str, ...] = ()  # optional modules checked before the handler is imported


#: every command of ``sb3-omnet``, in the order of its help
COMMANDS = (
    Command("train", "sb3_omnet.zoo.scripts:train", "train an agent (rl_zoo3's train)"),
    Command("enjoy", "sb3_omnet.zoo.scripts:enjoy", "watch a trained agent (rl_zoo3's enjoy)"),
    Command("record-video", "sb3_omnet.zoo.scripts:record_video", "record a trained agent to mp4", ("moviepy",)),
    Command("push-to-hub", "sb3_omnet.zoo.scripts:push_to_hub", "evaluate and upload to the Hugging Face Hub"),
    Command("load-from-hub", "sb3_omnet.zoo.scripts:load_from_hub", "download a shared model into a log folder"),
    Command("sweep", "sb3_omnet.cli.sweep:sweep", "run a grid of trainings on Ray"),
    Command("sweep-status", "sb3_omnet.cli.sweep:sweep_status", "show how far a sweep got"),
    Command("plot", "sb3_omnet.cli.analysis:plot", "learning curves, scores and verdicts of run folders", ("rliable",)),
    Command("maze-visitation", "sb3_omnet.cli.analysis:maze_visitation", "where maze runs went (the paper's Figure 3)"),
    Command("trajectories", "sb3_omnet.cli.analysis:trajectories", "each subnet's maze trajectories (Figure 1)"),
    Command("diagnose", "sb3_omnet.cli.analysis:diagnose", "per-checkpoint readouts of critic and actor"),
    Command("value-bias", "sb3_omnet.cli.analysis:value_bias", "the critic's value bias per checkpoint"),
    Command("run-cost", "sb3_omnet.cli.analysis:run_cost", "minutes per 1000 env steps of runs"),
)
BY_NAME = {command.name: command for command in COMMANDS}


def handler(command: Command) -> Callable[[list[str]], None]:
    """:return: the command's handler, imported now"""
    module, _, function = command.handler.partition(":")
    return getattr(importlib.import_module(module), function)


def _help() -> str:
    width = max(len(command.name) for command in COMMANDS)
    rows = "\n".join(f"  {command.name:{width}}  {command.summary}" for command in COMMANDS)
    return f"{__doc__}\ncommands:\n{rows}\n\n'sb3-omnet COMMAND --help' lists a command's options"


def main(argv: Sequence[str] | None = None) -> None:
    """Entry point of ``sb3-omnet`` and ``python -m sb3_omnet``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_help())
        raise SystemExit(0 if argv else 2)
    name, rest = argv[0], argv[1:]
    if name not in BY_NAME:
        fail(name, f"unknown command (allowed: {', '.join(BY_NAME)})")
    command = BY_NAME[name]
    for module in command.needs:
        if importlib.util.find_spec(module) is None:
            missing_extra(name, module)
    try:
        handler(command)(rest)
    except CommandError as error:
        fail(name, str(error))
    except ModuleNotFoundError as error:  # an optional package imported on the way
        top = (error.name or "").partition(".")[0]
        if top not in EXTRAS:
            raise
        missing_extra(name, top)


__all__ = ["COMMANDS", "Command", "main"]
