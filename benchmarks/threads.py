"""
Torch threads against processes: milliseconds per gradient step with 1, 2, ... torch threads, one process alone and
two identical processes side by side (what a user running two seeds at once gets).

    python -m benchmarks.threads --algos omnet sac20 redq --configs Hopper-v4 Humanoid-v4 Hopper-v4:1024 --threads 1 2

Each measurement is a fresh process (spawned) that builds the model on a buffer of random transitions (as
:func:`benchmarks.train_step.build`), warms up, waits for its partner where there is one, then times ``train(20)``
``--repeats`` times; the table gives the median per process (side by side: the mean of the two medians, and the
slower one). A config is ``ENV`` (the paper's 2 x 256 networks) or ``ENV:WIDTH`` (2 x WIDTH).
"""

import argparse
import json
import multiprocessing as mp
import shlex
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch as th

from benchmarks.machine import describe as describe_machine
from benchmarks.train_step import build, time_train


def _measure(
    algo: str, env_id: str, width: int | None, threads: int, repeats: int, gradient_steps: int, barrier: Any, results: Any
) -> None:
    th.set_num_threads(threads)
    model = build("sb3_omnet", algo, {}, env_id, 1000, net_arch=[width, width] if width else None)
    time_train(model, gradient_steps)
    time_train(model, gradient_steps)
    if barrier is not None:
        barrier.wait()
    results.put(float(np.median([time_train(model, gradient_steps) for _ in range(repeats)])))


def measure(algo: str, config: str, threads: int, processes: int, repeats: int, gradient_steps: int) -> list[float]:
    """:return: the median ms per gradient step of each of ``processes`` identical processes started together"""
    env_id, _, width = config.partition(":")
    context = mp.get_context("spawn")
    barrier, results = (context.Barrier(processes) if processes > 1 else None), context.Queue()
    arguments = (algo, env_id, int(width) if width else None, threads, repeats, gradient_steps, barrier, results)
    workers = [context.Process(target=_measure, args=arguments) for _ in range(processes)]
    for worker in workers:
        worker.start()
    medians = [results.get() for _ in workers]
    for worker in workers:
        worker.join()
        if worker.exitcode != 0:
            raise RuntimeError(f"{algo} on {config} with {threads} threads: a measuring process exited with {worker.exitcode}")
    return medians


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", nargs="+", default=["omnet", "sac20", "redq"])
    parser.add_argument("--configs", nargs="+", default=["Hopper-v4", "Humanoid-v4", "Hopper-v4:1024"])
    parser.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--gradient-steps", type=int, default=20)
    parser.add_argument("--out", default="benchmarks/results")
    args = parser.parse_args(argv)
    if min(args.threads) < 1:
        parser.error(f"--threads {' '.join(map(str, args.threads))}: every count must be >= 1")
    command = "python -m benchmarks.threads " + shlex.join(argv if argv is not None else sys.argv[1:])
    hardware = describe_machine("cpu")
    machine = f"{hardware['cpu']} ({hardware['vector_extension']}), {mp.cpu_count()} cores, torch {hardware['torch']}"
    lines = [
        f"`{command}` on {machine}; ms per gradient step (train({args.gradient_steps}, 256), median of {args.repeats})",
        "",
        "| algorithm | config | torch threads | alone | two side by side (mean of the two) | slower of the two | x alone |",
        "|---|---|---|---|---|---|---|",
    ]
    records = []
    for config in args.configs:
        for algo in args.algos:
            for threads in args.threads:
                alone = measure(algo, config, threads, 1, args.repeats, args.gradient_steps)[0]
                pair = measure(algo, config, threads, 2, args.repeats, args.gradient_steps)
                records.append({"algo": algo, "config": config, "threads": threads, "alone": alone, "pair": pair})
                line = (
                    f"| {algo} | {config} | {threads} | {alone:.2f} | {np.mean(pair):.2f} | {max(pair):.2f} | "
                    f"{np.mean(pair) / alone:.2f} |"
                )
                print(line, flush=True)
                lines.append(line)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "threads.md").write_text("\n".join(lines) + "\n")
    (out / "threads.json").write_text(json.dumps({"command": command, "machine": machine, "results": records}, indent=2))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
