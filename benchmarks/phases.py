"""
Where the time of one training step goes, phase by phase (TD target, critic forward, backward, optimizer steps, ...).

    pip install py-spy
    python -m benchmarks.phases --rows sac20 omnet --env Hopper-v4 --seconds 30

For each row, py-spy samples (without pausing it) a process that runs ``train(20, 256)`` in a loop; every sample taken inside
:meth:`~sb3_omnet.common.ensemble_sac.EnsembleSAC.train` goes to the phase of the statement of ``train`` it is under
(:data:`PHASES`), and a phase's milliseconds per gradient step are its share of the samples times the loop's own
measured time per gradient step. The rows run one after the other (not interleaved): compare shares, and times of
one run only. Writes a markdown table and JSON to ``--out``.
"""

import argparse
import ast
import collections
import inspect
import json
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import torch as th

from benchmarks.train_step import ALL_ROWS, build, networks, run_name
from sb3_omnet.common.ensemble_sac import EnsembleSAC

#: phase -> a piece of source that occurs in the statement(s) of ``EnsembleSAC.train`` of that phase (the actor update
#: has two, one per ``actor_update`` order)
PHASES = {
    "replay sampling (once per env step)": "self._sample_batches(",
    "a' and its log-probability (batched, once per actor update)": "self.actor.action_log_prob_steps(",
    "TD target: target critic pass": "self.critic_target.all_q_values(",
    "TD target: min over members, Bellman backup": "target_q = th.addcmul(",
    "critic forward": "self.critic.all_q_values(obs",
    "critic loss": "critic_loss = (",
    "critic backward": "critic_loss.backward()",
    "actor and entropy-coefficient update (once per 20)": "self._actor_update(",
    "critic optimizer step": "self._optimizer_step(self.critic.optimizer",
    "actor optimizer step (once per 20)": "self._optimizer_step(self.actor.optimizer",
    "Polyak update": "polyak_update_(",
    "logging (once per env step)": "self._log_train(",
}
OTHER = "other (zero_grad, member draws, bookkeeping)"
_TRAIN_FRAME = re.compile(r"\btrain \((?P<file>[^()]*ensemble_sac\.py):(?P<line>\d+)\)")


def phase_lines() -> dict[int, str]:
    """Every line number (in ``ensemble_sac.py``) of each phase's statement, mapped to the phase."""
    source, first = inspect.getsourcelines(EnsembleSAC.train)
    tree = ast.parse(textwrap.dedent("".join(source)))
    simple = [node for node in ast.walk(tree) if isinstance(node, ast.stmt) and not hasattr(node, "body")]
    lines: dict[int, str] = {}
    for phase, marker in PHASES.items():
        hits = [n for n in simple if marker in "".join(source[n.lineno - 1 : n.end_lineno])]
        if not hits:
            raise RuntimeError(f"phase {phase!r}: {marker!r} is in no statement of EnsembleSAC.train")
        for node in hits:
            assert node.end_lineno is not None
            lines.update({first + offset - 1: phase for offset in range(node.lineno, node.end_lineno + 1)})
    return lines


def phase_shares(raw_profile: str, lines: dict[int, str]) -> tuple[dict[str, float], int]:
    """
    :param raw_profile: py-spy's ``--format raw`` output: one ``frame;frame;... count`` line per distinct stack
    :param lines: :func:`phase_lines`
    :return: each phase's share of the samples inside ``train`` (phases in :data:`PHASES` order, then the rest),
        and the number of those samples
    """
    counts: collections.Counter[str] = collections.Counter()
    for entry in raw_profile.splitlines():
        stack, _, count = entry.rpartition(" ")
        frames = [m for m in map(_TRAIN_FRAME.search, stack.split(";")) if m is not None]
        if not frames or not count.isdigit():
            continue
        counts[lines.get(int(frames[0]["line"]), OTHER)] += int(count)
    total = sum(counts.values())
    return {phase: counts[phase] / total if total else 0.0 for phase in [*PHASES, OTHER]}, total


def run_loop(args: argparse.Namespace) -> None:
    """The sampled process: ``train`` in a loop for ``--seconds``, then its ms per gradient step, as JSON, to a file."""
    library, algo, kwargs = ALL_ROWS[args.loop]
    model = build(library, algo, kwargs, args.env, 1000, net_arch=args.net_arch, batch_size=args.batch_size)
    for _ in range(3):
        model.train(20, args.batch_size)  # type: ignore[attr-defined]
    calls, start = 0, time.perf_counter()
    while time.perf_counter() - start < args.seconds:
        model.train(20, args.batch_size)  # type: ignore[attr-defined]
        calls += 1
    ms = (time.perf_counter() - start) / (calls * 20) * 1000
    Path(args.result).write_text(json.dumps({"ms_per_gradient_step": ms}))


def profile(row: str, args: argparse.Namespace, py_spy: str) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        raw, measured = Path(folder) / "profile.txt", Path(folder) / "loop.json"
        command = [py_spy, "record", "--format", "raw", "--nonblocking", "--rate", str(args.rate), "--output", str(raw), "--"]
        command += [sys.executable, "-m", "benchmarks.phases", "--loop", row, "--env", args.env, "--result", str(measured)]
        command += ["--seconds", str(args.seconds), "--threads", str(th.get_num_threads())]
        command += ["--net-arch", *map(str, args.net_arch)] if args.net_arch else []
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0 or not raw.exists() or not measured.exists():
            raise SystemExit(f"py-spy failed on row {row!r} (it needs permission to trace processes):\n{result.stderr}")
        ms = json.loads(measured.read_text())["ms_per_gradient_step"]
        shares, samples = phase_shares(raw.read_text(), phase_lines())
    return {"ms_per_gradient_step": ms, "samples": samples, "shares": shares}


def table(command: str, args: argparse.Namespace, results: dict[str, dict]) -> str:
    rows = list(results)
    lines = [
        f"`{command}`; {args.env}, batch {args.batch_size}, {networks(args)} networks, {th.get_num_threads()} torch threads, "
        f"torch {th.__version__}; ms per gradient step = share of py-spy's samples inside train x the loop's ms per "
        "gradient step",
        "",
        "| phase | " + " | ".join(f"{row} ms | {row} share" for row in rows) + " |",
        "|---|" + "---|---|" * len(rows),
    ]
    for phase in [*PHASES, OTHER]:
        cells = [f"{r['shares'][phase] * r['ms_per_gradient_step']:.2f} | {r['shares'][phase]:.1%}" for r in results.values()]
        lines.append(f"| {phase} | " + " | ".join(cells) + " |")
    totals = [f"**{r['ms_per_gradient_step']:.2f}** | {r['samples']} samples" for r in results.values()]
    lines.append("| total | " + " | ".join(totals) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rows", nargs="+", default=["sac20", "omnet"], help="PyTorch rows of benchmarks.train_step")
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--seconds", type=float, default=30.0, help="how long each row's loop runs")
    parser.add_argument("--rate", type=int, default=200, help="py-spy samples per second")
    parser.add_argument("--net-arch", nargs="+", type=int, metavar="SIZE", help="hidden layers of every network (2 x 256)")
    parser.add_argument("--threads", type=int, help="torch threads (default: torch's choice)")
    parser.add_argument("--out", default="benchmarks/results")
    parser.add_argument("--loop", metavar="ROW", help=argparse.SUPPRESS)  # internal: the sampled process
    parser.add_argument("--result", help=argparse.SUPPRESS)  # internal: where the sampled process writes its timing
    parser.set_defaults(batch_size=256)  # the loop's train(20, 256), as in benchmarks.train_step
    args = parser.parse_args(argv)
    if args.threads is not None:
        th.set_num_threads(args.threads)
    if args.loop:
        run_loop(args)
        return
    torch_rows = [row for row, (library, _, _) in ALL_ROWS.items() if library != "sbx"]
    unknown = [row for row in args.rows if row not in torch_rows]
    if unknown:
        parser.error(f"--rows: not a PyTorch row: {', '.join(map(repr, unknown))}; those are {', '.join(torch_rows)}")
    if args.seconds <= 0:
        parser.error(f"--seconds {args.seconds}: use a number > 0")
    py_spy = shutil.which("py-spy")
    if py_spy is None:
        message = 'needs py-spy: pip install "sb3-omnet[profile]" (or -e ".[profile]")'
        print(f"python -m benchmarks.phases: error: {message}", file=sys.stderr)
        raise SystemExit(2)
    results = {row: profile(row, args, py_spy) for row in args.rows}
    command = "python -m benchmarks.phases " + shlex.join(argv if argv is not None else sys.argv[1:])
    text = table(command, args, results)
    print(text)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    name = run_name(args.env, args)
    (out / f"phases_{name}.md").write_text(text + "\n")
    (out / f"phases_{name}.json").write_text(json.dumps({"command": command, "results": results}, indent=2))


if __name__ == "__main__":
    main()
