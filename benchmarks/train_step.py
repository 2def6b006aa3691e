"""
Time one training step of every algorithm against stock SB3 SAC (and SBX where installed), in one process, interleaved.

    python -m benchmarks.train_step --envs Hopper-v4 Humanoid-v4 --repeats 7 --memory
    python -m benchmarks.train_step --net-arch 1024 1024 --rows sac20 omnet   # wider networks, a subset of rows

For each algorithm and env: median milliseconds per gradient step (``train(gradient_steps, batch_size)`` on a replay
buffer of random transitions, so env time is excluded) and its ratio to stock SB3 ``SAC(gradient_steps=20)``; env
steps per second of ``learn`` at replay ratio 20 (env, action sampling and the 20 gradient steps) and the time per env
step relative to REDQ; FLOPs per gradient step counted by ``torch.utils.flop_counter.FlopCounterMode`` (matmuls;
elementwise operations are not counted; PyTorch rows only), with the ratio to REDQ; with ``--memory``, the memory of
the model's tensors and the peak memory of training (see :func:`memory_of`). Writes a markdown table and JSON per env;
runs with other networks, batch sizes or thread counts than the defaults get their own files (see :func:`run_name`).
"""

import argparse
import json
import shlex
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from torch.utils.flop_counter import FlopCounterMode

from benchmarks.machine import describe as describe_machine
from benchmarks.machine import summary as machine_summary
from sb3_omnet import ALGORITHMS

REFERENCE, REDQ = "sb3 SAC(gradient_steps=20)", "redq"
# row -> (library, algorithm, constructor arguments)
ROWS: dict[str, tuple[str, str, dict[str, Any]]] = (
    {REFERENCE: ("sb3_omnet", "sac", {"gradient_steps": 20})}
    | {name: ("sb3_omnet", name, {}) for name in ("sac20", "sinsac", "droq", "redq", "omnet")}
    | {name: ("sb3_omnet", name, {}) for name in ("crossq", "tqc")}
)  # sb3-contrib's, at their defaults (replay ratio 1)
SBX_ROWS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "sbx SAC(gradient_steps=20)": ("sbx", "SAC", {"gradient_steps": 20}),
    "sbx SAC(gradient_steps=20, policy_delay=20)": ("sbx", "SAC", {"gradient_steps": 20, "policy_delay": 20}),
    "sbx SAC(gradient_steps=20, policy_delay=20, n_critics=10)": (
        "sbx",
        "SAC",
        {"gradient_steps": 20, "policy_delay": 20, "policy_kwargs": {"n_critics": 10}},
    ),
}
# --ablations: where OMNet's time goes
ABLATIONS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "sinsac layer_norm=True": ("sb3_omnet", "sinsac", {"policy_kwargs": {"layer_norm": True}}),
    "omnet layer_norm=False": ("sb3_omnet", "omnet", {"policy_kwargs": {"layer_norm": False}}),
    "omnet masked_updates=False": ("sb3_omnet", "omnet", {"masked_updates": False}),
    "omnet subnets=None": ("sb3_omnet", "omnet", {"policy_kwargs": {"subnets": None}}),  # a fresh mask every pass
}


def sbx_installed() -> bool:
    try:
        import sbx  # noqa: F401
    except ImportError:
        return False
    return True


def build(
    library: str,
    algo: str,
    kwargs: dict,
    env_id: str,
    fill: int,
    device: str = "cpu",
    net_arch: list[int] | None = None,
    batch_size: int = 256,
) -> BaseAlgorithm:
    """
    A model whose replay buffer holds ``fill`` random transitions (and that has trained on none).

    :param net_arch: hidden layers of actor and critic (``None``: each library's default, 2 x 256)
    """
    if library == "sbx":
        import sbx

        algorithm = getattr(sbx, algo)
    else:
        algorithm, kwargs = ALGORITHMS[algo], {**kwargs, "device": device}
    if net_arch is not None:
        kwargs = {**kwargs, "policy_kwargs": {**kwargs.get("policy_kwargs", {}), "net_arch": list(net_arch)}}
    model: BaseAlgorithm = algorithm("MlpPolicy", env_id, learning_starts=fill + 1, batch_size=batch_size, seed=0, **kwargs)
    model.learn(fill)  # random transitions only
    model.learning_starts = 0  # type: ignore[attr-defined]  # from now on every env step of learn() trains
    return model


def time_train(model: BaseAlgorithm, gradient_steps: int) -> float:
    """:return: milliseconds per gradient step of one ``train`` call (which ends with a host copy of its losses)"""
    start = time.perf_counter()
    model.train(gradient_steps, model.batch_size)  # type: ignore[attr-defined]
    return (time.perf_counter() - start) / gradient_steps * 1000


def time_env_steps(model: BaseAlgorithm, env_steps: int) -> float:
    """:return: env steps per second of ``learn`` (each env step runs ``model.gradient_steps`` updates)"""
    start = time.perf_counter()
    model.learn(env_steps, reset_num_timesteps=False)
    return env_steps / (time.perf_counter() - start)


def flops_per_step(model: BaseAlgorithm, gradient_steps: int) -> float:
    with FlopCounterMode(display=False) as counter:
        model.train(gradient_steps, model.batch_size)  # type: ignore[attr-defined]
    return counter.get_total_flops() / gradient_steps


def tensor_megabytes(model: BaseAlgorithm) -> float:
    """Parameters, buffers (masks, target networks) and optimizer states of a PyTorch model, in MB."""
    policy = model.policy
    tensors = {t.data_ptr(): t for t in [*policy.parameters(), *policy.buffers()]}
    optimizers = [m.optimizer for m in policy.modules() if isinstance(getattr(m, "optimizer", None), th.optim.Optimizer)]
    for optimizer in optimizers:
        for state in optimizer.state.values():  # type: ignore[union-attr,operator]
            tensors.update({v.data_ptr(): v for v in state.values() if isinstance(v, th.Tensor)})
    return sum(t.numel() * t.element_size() for t in tensors.values()) / 1e6


def _rss_mb(field: str) -> float:
    """``VmRSS`` (resident now) or ``VmHWM`` (peak resident) of this process, from ``/proc`` (Linux)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"/proc/self/status has no {field}")


def memory_of(row: str, env_id: str, args: argparse.Namespace) -> dict[str, float | None]:
    """
    Memory of one row, measured in a fresh process after a first ``train`` call: the model's tensors (PyTorch rows),
    and the peak memory of three more ``train`` calls: on CUDA ``torch.cuda.max_memory_allocated``; on the CPU how
    far the resident memory peaks above its level before them (the step's working memory; Linux only).
    """
    command = [sys.executable, "-m", "benchmarks.train_step", "--memory-of", row, "--envs", env_id, "--fill", str(args.fill)]
    command += ["--gradient-steps", str(args.gradient_steps), "--device", args.device, "--batch-size", str(args.batch_size)]
    command += ["--threads", str(th.get_num_threads())] + (["--net-arch", *map(str, args.net_arch)] if args.net_arch else [])
    result = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def _measure_memory_here(row: str, env_id: str, args: argparse.Namespace) -> dict[str, float | None]:
    library, algo, kwargs = ALL_ROWS[row]
    gradient_steps, device = args.gradient_steps, args.device
    model = build(library, algo, kwargs, env_id, args.fill, device, args.net_arch, args.batch_size)
    time_train(model, gradient_steps)
    record: dict[str, float | None] = {"train_peak_mb": None}  # None: not measured (no /proc, not Linux)
    if device == "cuda":
        th.cuda.synchronize()
        th.cuda.reset_peak_memory_stats()
        allocated = th.cuda.memory_allocated()
        for _ in range(3):
            time_train(model, gradient_steps)
        record["train_peak_mb"] = (th.cuda.max_memory_allocated() - allocated) / 1e6
    elif Path("/proc/self/clear_refs").exists():
        Path("/proc/self/clear_refs").write_text("5")  # resets VmHWM, the peak resident memory, to VmRSS
        resident = _rss_mb("VmRSS")
        for _ in range(3):
            time_train(model, gradient_steps)
        # The kernel's resident-memory counters are batched per CPU or thread (approximate by up to some hundred kB),
        # so a step that needs no new memory can read slightly below ``resident``: that is no growth, not less.
        record["train_peak_mb"] = max(0.0, _rss_mb("VmHWM") - resident)
    if library != "sbx":
        record["model_tensors_mb"] = tensor_megabytes(model)
    return record


ALL_ROWS = ROWS | SBX_ROWS | ABLATIONS


def interleaved(models: dict[str, BaseAlgorithm], repeats: int, measure: Callable[[BaseAlgorithm], float]) -> dict[str, float]:
    """Median of ``repeats`` measurements per row, the rows interleaved so that drifts of the machine hit all alike."""
    values: dict[str, list[float]] = {row: [] for row in models}
    for _ in range(repeats):
        for row, model in models.items():
            values[row].append(measure(model))
    return {row: float(np.median(v)) for row, v in values.items()}


def benchmark_env(args: argparse.Namespace, env_id: str, rows: dict[str, tuple[str, str, dict[str, Any]]]) -> dict:
    models = {
        row: build(lib, algo, kwargs, env_id, args.fill, args.device, args.net_arch, args.batch_size)
        for row, (lib, algo, kwargs) in rows.items()
    }
    for model in models.values():  # warm-up (and SBX's jit compilation)
        time_train(model, args.gradient_steps)
        time_env_steps(model, 2)
    ms = interleaved(models, args.repeats, lambda m: time_train(m, args.gradient_steps))
    env_rate = interleaved(models, max(1, args.repeats // 2), lambda m: time_env_steps(m, args.env_steps))
    flops = {row: flops_per_step(m, args.gradient_steps) for row, m in models.items() if rows[row][0] != "sbx"}
    memory = {row: memory_of(row, env_id, args) for row in rows} if args.memory else {}
    results = {}
    for row in models:
        record: dict[str, float | None] = {
            "ms_per_gradient_step": ms[row],
            "vs_sb3_sac": ms[row] / ms[REFERENCE],
            "env_steps_per_second": env_rate[row],
            "env_step_time_vs_redq": env_rate[REDQ] / env_rate[row],
            "mflops_per_gradient_step": flops[row] / 1e6 if row in flops else None,
            "flops_vs_redq": flops[row] / flops[REDQ] if row in flops else None,
        }
        results[row] = {**record, **memory.get(row, {})}
    return results


def profile_row(row: str, env_id: str, args: argparse.Namespace, out: Path) -> str:
    """The ``torch.profiler`` table (operators by self CPU time) of two ``train`` calls of one row, written to a file."""
    from torch.profiler import ProfilerActivity, profile

    library, algo, kwargs = ALL_ROWS[row]
    model = build(library, algo, kwargs, env_id, args.fill, args.device, args.net_arch, args.batch_size)
    for _ in range(3):
        time_train(model, args.gradient_steps)
    activities = [ProfilerActivity.CPU] + ([ProfilerActivity.CUDA] if args.device == "cuda" else [])
    with profile(activities=activities) as prof:
        for _ in range(2):
            time_train(model, args.gradient_steps)
    text = prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=30)
    path = out / f"profile_{row.replace(' ', '_')}_{run_name(env_id, args)}.txt"
    path.write_text(
        f"{row} on {env_id}: 2 x train({args.gradient_steps}, {args.batch_size}), {networks(args)} networks, "
        f"{th.get_num_threads()} torch threads\n{text}\n"
    )
    return text


def networks(args: argparse.Namespace) -> str:
    """The hidden layers of the run, as ``2x256``."""
    sizes = args.net_arch or [256, 256]
    return f"{len(sizes)}x{sizes[0]}" if len(set(sizes)) == 1 else "-".join(map(str, sizes))


def run_name(env_id: str, args: argparse.Namespace) -> str:
    """The env id, plus what differs from the default run (networks, batch size, threads): the name of its files."""
    name = env_id
    if args.net_arch and list(args.net_arch) != [256, 256]:
        name += f"_{networks(args)}"
    if args.batch_size != 256:
        name += f"_batch{args.batch_size}"
    if args.threads is not None:
        name += f"_threads{args.threads}"
    return name


def _fmt(value: float | None, digits: int) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def table(command: str, machine: str, args: argparse.Namespace, env_id: str, results: dict) -> str:
    memory_head = " | model MB | train peak MB |" if args.memory else " |"
    lines = [
        f"`{command}` on {machine}; {env_id}, batch {args.batch_size}, {networks(args)} networks, medians of "
        f"{args.repeats} interleaved repeats "
        f"of {args.gradient_steps} gradient steps (env steps/s: {max(1, args.repeats // 2)} repeats of "
        f"{args.env_steps} env steps at replay ratio 20)",
        "",
        "| algorithm | ms / gradient step | vs SB3 SAC | env steps / s | env-step time vs REDQ | MFLOPs / gradient step "
        f"| FLOPs vs REDQ{memory_head}",
        "|---|---|---|---|---|---|---|" + ("---|---|" if args.memory else ""),
    ]
    for row, r in results.items():
        line = (
            f"| {row} | {r['ms_per_gradient_step']:.2f} | {r['vs_sb3_sac']:.2f} | {r['env_steps_per_second']:.1f} | "
            f"{r['env_step_time_vs_redq']:.2f} | {_fmt(r['mflops_per_gradient_step'], 0)} | {_fmt(r['flops_vs_redq'], 2)} |"
        )
        if args.memory:
            line += f" {_fmt(r.get('model_tensors_mb'), 1)} | {_fmt(r.get('train_peak_mb'), 1)} |"
        lines.append(line)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", nargs="+", default=["Hopper-v4"])
    parser.add_argument("--env", dest="envs", nargs=1, help=argparse.SUPPRESS)  # the earlier spelling
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--gradient-steps", type=int, default=20)
    parser.add_argument("--env-steps", type=int, default=20, help="env steps per env-step-rate measurement")
    parser.add_argument("--fill", type=int, default=1000, help="random transitions in the buffer")
    parser.add_argument("--device", default="cpu", choices=["cpu", "cuda"])
    parser.add_argument("--out", default="benchmarks/results")
    parser.add_argument("--ablations", action="store_true", help="add rows that show where OMNet's time goes")
    parser.add_argument("--no-sbx", action="store_true", help="leave out the SBX rows even where SBX is installed")
    parser.add_argument("--memory", action="store_true", help="measure memory, each row in a fresh process")
    parser.add_argument("--profile", metavar="ROW", help="only profile this row (e.g. omnet) with torch.profiler")
    parser.add_argument("--rows", nargs="+", metavar="ROW", help="only these rows (the SB3 SAC and REDQ rows are always in)")
    parser.add_argument("--net-arch", nargs="+", type=int, metavar="SIZE", help="hidden layers of every network (2 x 256)")
    parser.add_argument("--batch-size", type=int, default=256)
    parser.add_argument("--threads", type=int, help="torch threads (default: torch's choice, one per core)")
    parser.add_argument("--memory-of", help=argparse.SUPPRESS)  # internal: measure one row's memory, print JSON
    args = parser.parse_args(argv)
    for name, value in (("--batch-size", args.batch_size), ("--threads", args.threads), ("--repeats", args.repeats)):
        if value is not None and value < 1:
            parser.error(f"{name} {value}: use an int >= 1")
    if args.net_arch is not None and min(args.net_arch) < 1:
        parser.error(f"--net-arch {' '.join(map(str, args.net_arch))}: every layer needs a size >= 1")
    if args.threads is not None:
        th.set_num_threads(args.threads)
    if args.memory_of:
        print(json.dumps(_measure_memory_here(args.memory_of, args.envs[0], args)))
        return
    if args.device == "cuda" and not th.cuda.is_available():
        parser.error("--device cuda: no CUDA device is available")

    rows = ROWS | (SBX_ROWS if sbx_installed() and not args.no_sbx else {}) | (ABLATIONS if args.ablations else {})
    if args.rows:
        unknown = [row for row in args.rows if row not in ALL_ROWS]
        if unknown:
            parser.error(f"--rows: unknown {', '.join(map(repr, unknown))}; the rows are {', '.join(map(repr, ALL_ROWS))}")
        rows = {row: spec for row, spec in ALL_ROWS.items() if row in {REFERENCE, REDQ, *args.rows}}
    command = "python -m benchmarks.train_step " + shlex.join(argv if argv is not None else sys.argv[1:])
    hardware = describe_machine(args.device)
    machine = machine_summary(hardware)
    if any(library == "sbx" for library, _, _ in rows.values()):
        import jax

        machine += f", jax {jax.__version__} ({jax.default_backend()})"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.profile:
        torch_rows = [row for row, (library, _, _) in ALL_ROWS.items() if library != "sbx"]
        if args.profile not in torch_rows:
            parser.error(f"--profile {args.profile!r}: not a PyTorch row; those are {', '.join(torch_rows)}")
        for env_id in args.envs:
            print(profile_row(args.profile, env_id, args, out))
        return
    for env_id in args.envs:
        results = benchmark_env(args, env_id, rows)
        text = table(command, machine, args, env_id, results)
        print(text + "\n")
        name = run_name(env_id, args)
        (out / f"train_step_{name}.md").write_text(text + "\n")
        record = {
            "command": command,
            "machine": machine,
            "hardware": hardware,
            "env": env_id,
            "batch_size": args.batch_size,
            "net_arch": args.net_arch or [256, 256],
            "results": results,
        }
        (out / f"train_step_{name}.json").write_text(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
