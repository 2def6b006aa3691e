"""
Time one training step of every algorithm against stock SB3 SAC, in one process, interleaved.

    python -m benchmarks.train_step --env Hopper-v4 --repeats 7

For each algorithm: median milliseconds per gradient step (``train(gradient_steps, batch_size)`` on a replay
buffer filled with random transitions, so env time is excluded), the ratio to stock SB3 ``SAC(gradient_steps=20)``,
and FLOPs per gradient step counted by ``torch.utils.flop_counter.FlopCounterMode`` (matmuls; elementwise
operations are not counted), with the ratio to REDQ. Writes a markdown table and JSON.
"""

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np
import torch as th
from stable_baselines3 import SAC
from torch.utils.flop_counter import FlopCounterMode

from sb3_omnet import ALGORITHMS

ROWS = {"sb3 SAC(gradient_steps=20)": ("sac", {"gradient_steps": 20})} | {
    name: (name, {}) for name in ("sac20", "sinsac", "droq", "redq", "omnet")
}
# --ablations: where OMNet's time goes
ABLATIONS = {
    "sinsac layer_norm=True": ("sinsac", {"policy_kwargs": {"layer_norm": True}}),
    "omnet layer_norm=False": ("omnet", {"policy_kwargs": {"layer_norm": False}}),
    "omnet masked_updates=False": ("omnet", {"masked_updates": False}),
}


def build(algo: str, kwargs: dict, env_id: str, fill: int) -> SAC:
    model = ALGORITHMS[algo]("MlpPolicy", env_id, learning_starts=fill + 1, batch_size=256, seed=0, **kwargs)
    model.learn(fill)  # random transitions only
    return model


def time_train(model: SAC, gradient_steps: int) -> float:
    start = time.perf_counter()
    model.train(gradient_steps, model.batch_size)
    return (time.perf_counter() - start) / gradient_steps * 1000


def flops_per_step(model: SAC, gradient_steps: int) -> float:
    with FlopCounterMode(display=False) as counter:
        model.train(gradient_steps, model.batch_size)
    return counter.get_total_flops() / gradient_steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--gradient-steps", type=int, default=20)
    parser.add_argument("--fill", type=int, default=1000, help="random transitions in the buffer")
    parser.add_argument("--out", default="benchmarks/results")
    parser.add_argument("--ablations", action="store_true", help="add rows that show where OMNet's time goes")
    args = parser.parse_args()

    rows = ROWS | (ABLATIONS if args.ablations else {})
    models = {row: build(algo, kwargs, args.env, args.fill) for row, (algo, kwargs) in rows.items()}
    for model in models.values():  # warm-up
        time_train(model, args.gradient_steps)
    times: dict[str, list[float]] = {row: [] for row in models}
    for _ in range(args.repeats):  # interleaved, so drifts of the machine hit every row alike
        for row, model in models.items():
            times[row].append(time_train(model, args.gradient_steps))
    flops = {row: flops_per_step(model, args.gradient_steps) for row, model in models.items()}

    reference, redq = "sb3 SAC(gradient_steps=20)", "redq"
    results = {
        row: {
            "ms_per_gradient_step": float(np.median(times[row])),
            "vs_sb3_sac": float(np.median(times[row]) / np.median(times[reference])),
            "mflops_per_gradient_step": flops[row] / 1e6,
            "flops_vs_redq": flops[row] / flops[redq],
        }
        for row in models
    }
    machine = f"{platform.processor() or platform.machine()}, {th.get_num_threads()} torch threads, torch {th.__version__}"
    lines = [
        f"`python -m benchmarks.train_step --env {args.env} --repeats {args.repeats}{' --ablations' * args.ablations}` "
        f"on {machine}; batch 256, "
        f"2x256 networks, median of {args.repeats} interleaved repeats of {args.gradient_steps} gradient steps",
        "",
        "| algorithm | ms / gradient step | vs SB3 SAC | MFLOPs / gradient step | FLOPs vs REDQ |",
        "|---|---|---|---|---|",
    ]
    for row, r in results.items():
        lines.append(
            f"| {row} | {r['ms_per_gradient_step']:.2f} | {r['vs_sb3_sac']:.2f} | "
            f"{r['mflops_per_gradient_step']:.0f} | {r['flops_vs_redq']:.2f} |"
        )
    table = "\n".join(lines)
    print(table)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"train_step_{args.env}.md").write_text(table + "\n")
    (out / f"train_step_{args.env}.json").write_text(
        json.dumps({"machine": machine, "env": args.env, "results": results}, indent=2)
    )


if __name__ == "__main__":
    main()
