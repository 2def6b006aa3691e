"""
``sb3-omnet plot``, ``sb3-omnet maze-visitation`` and ``sb3-omnet trajectories``: the paper's figures and the
numbers behind them from run folders. Each writes PNG and PDF figures, a markdown summary and a JSON file.
"""

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from sb3_omnet.analysis import report
from sb3_omnet.analysis.runs import (
    Run,
    find_runs,
    group_runs,
    is_run_folder,
    normalized_scores,
    read_run_folder,
    until,
    value_bias_curves,
)
from sb3_omnet.analysis.summaries import RETURNS_TITLE, rebuild_runs
from sb3_omnet.common.usage import CommandError


def _runs(folders: str | list[str], labels: list[str] | None, env: str | None = None) -> list[Run]:
    """The runs of each input: a folder of runs, one ``train --run-folder`` run, or a ``summary.md`` to rebuild."""
    runs: list[Run] = []
    for folder in [folders] if isinstance(folders, str) else folders:
        try:
            if Path(folder).is_file():
                runs += rebuild_runs(folder)
            else:
                runs += [read_run_folder(folder)] if is_run_folder(folder) else find_runs(folder)
        except ValueError as error:
            raise CommandError(str(error)) from None
    _reject_repeated_runs(runs)
    named = ", ".join(folders) if isinstance(folders, list) else folders
    if labels:
        unknown = sorted(set(labels) - {r.label for r in runs})
        if unknown:
            raise CommandError(f"no runs labelled {unknown} in {named} (found: {sorted({r.label for r in runs})})")
        runs = [r for r in runs if r.label in labels]
    if env is not None:
        runs = [r for r in runs if r.env == env]
        if not runs:
            raise CommandError(f"{named}: no {env} runs")
    return sorted(runs, key=lambda r: (r.label, r.env, r.seed, str(r.path)))


def _reject_repeated_runs(runs: list[Run]) -> None:
    """
    A run folder given beside a summary that already holds it would count twice. A summary keeps no seed, so a
    repeat is recognised by its returns: same label and env, and every evaluation's mean within the table's
    rounding (0.05) of one of the summary's seed columns.
    """
    rebuilt = [r for r in runs if r.path.is_file()]
    for run in runs:
        if run.path.is_file():
            continue
        for earlier in rebuilt:
            if (earlier.label, earlier.env) != (run.label, run.env) or not np.array_equal(earlier.timesteps, run.timesteps):
                continue
            if np.allclose(earlier.mean_returns, run.mean_returns, rtol=0, atol=0.051):
                raise CommandError(
                    f"{run.path} is already in {earlier.path} ({run.label} on {run.env}, its seed column {earlier.seed}): "
                    "give each run once"
                )


def _write(out: Path, name: str, markdown: str, data: dict[str, Any]) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{name}.md").write_text(markdown + "\n")
    (out / f"{name}.json").write_text(json.dumps(data, indent=1, default=float) + "\n")


def plot(argv: list[str]) -> None:
    """``sb3-omnet plot RUNS -o OUT``: learning curves, normalized scores, FLOPs scatter, value bias."""
    from sb3_omnet.analysis import figures, reference, tables

    parser = argparse.ArgumentParser(prog="sb3-omnet plot", description="The paper's result figures from run folders.")
    parser.add_argument("folders", nargs="+", metavar="RUNS",
                        help="folders of runs (sb3-omnet train -f, a sweep folder), single runs (sb3-omnet train "
                             "--run-folder: labelled by their folder's name without -s<seed>), or summary.md files of an "
                             "earlier sb3-omnet plot whose runs are gone (rebuilt from its per-seed tables)")  # fmt: skip
    parser.add_argument("-o", "--out", default=None, help="output folder (default: <first folder>/figures)")
    parser.add_argument("--labels", nargs="+", help="only these labels (default: all)")
    parser.add_argument("--last-steps", type=int, default=50_000, help="window of the normalized score (paper: 50K)")
    parser.add_argument("--steps", nargs="+", type=int, help="env steps of the returns table (default: all)")
    parser.add_argument("--no-flops", action="store_true", help="skip the FLOPs count and scatter")
    parser.add_argument("-max", "--max-timesteps", type=int, default=None,
                        help="drop the evaluations after this env step (runs of different budgets; default: all)")  # fmt: skip
    parser.add_argument("--bias-from", type=int, default=None, metavar="STEP",
                        help="drop the value-bias measurements before this env step, from its tables, figure and "
                             "statistics (e.g. those taken before the first gradient step; default: keep all)")  # fmt: skip
    parser.add_argument("--of", metavar="LABEL",
                        help="the label whose probability of improvement over each other label is estimated, returns and "
                             "value bias (default: the first label whose algorithm is omnet)")  # fmt: skip
    parser.add_argument("--published", nargs="+", metavar="ENV=RETURN",
                        help="published average returns to judge each label against by docs/RESULTS.md's published-number "
                             "rule (e.g. Hopper-v4=3517): its seeds' mean over the last --published-steps, Student's t "
                             "interval, reached at >= 0.9 of the number")  # fmt: skip
    parser.add_argument("--published-steps", type=int, default=15000,
                        help="window of the published-number rule, ending at --published-at (default 15000: 115K-125K of "
                             "125K, every 5K)")  # fmt: skip
    parser.add_argument("--published-at", type=int, default=125_000,
                        help="env step of the published numbers (default 125000: REDQ's Hopper budget); a label with a "
                             "run whose evaluations end before it gets no score and no verdict")  # fmt: skip
    parser.add_argument("--verdicts", action="store_true",
                        help="also the verdict rule's inputs and verdicts (docs/RESULTS.md, How verdicts are decided): each "
                             "probability with each task left out in turn, the one-task Mann-Whitney p-values")  # fmt: skip
    args = parser.parse_args(argv)
    if args.last_steps < 1:
        raise CommandError(f"--last-steps {args.last_steps}: must be >= 1")
    if args.max_timesteps is not None and args.max_timesteps < 1:
        raise CommandError(f"--max-timesteps {args.max_timesteps}: must be >= 1")
    if args.bias_from is not None and args.bias_from < 0:
        raise CommandError(f"--bias-from {args.bias_from}: must be >= 0")
    published = _published_numbers(args.published or [])
    if args.published_steps < 1:
        raise CommandError(f"--published-steps {args.published_steps}: must be >= 1")
    if args.published_at < 1:
        raise CommandError(f"--published-at {args.published_at}: must be >= 1")
    if args.out is None and Path(args.folders[0]).is_file():
        raise CommandError(f"{args.folders[0]} is a file: give the output folder with -o")
    found = runs = _runs(args.folders, args.labels)
    if args.of is not None and args.of not in {run.label for run in runs}:
        raise CommandError(f"--of {args.of}: no such label; the labels are {', '.join(sorted({r.label for r in runs}))}")
    if args.max_timesteps is not None:
        runs = until(found, args.max_timesteps)
        if not runs:
            raise CommandError(
                f"{', '.join(args.folders)}: no run has an evaluation at or before env step {args.max_timesteps}"
            )
    out = Path(args.out or Path(args.folders[0]) / "figures")
    groups = group_runs(runs)
    written = figures.plot_learning_curves(groups, out, published)
    table = normalized_scores(groups, args.last_steps)
    curves = figures.plot_normalized_curves(groups, out, args.last_steps)
    written += curves or []
    flops: dict[str, float] = {}
    if not args.no_flops:
        flops = report.flops_vs_redq(groups)
        if flops and all(np.isfinite(table[label]["mean"]) for label in flops):
            written += figures.plot_flops_scatter(table, flops, out)
    bias_curves = value_bias_curves(runs, args.max_timesteps, min_timesteps=args.bias_from)
    written += figures.plot_value_bias(bias_curves, out) or []
    envs = sorted({env for _, env in groups})
    best = {env: max(entry["raw"][env] for entry in table.values() if env in entry["raw"]) for env in envs}
    paper_scale = None if any(b <= 0 for b in best.values()) else {env: (0.0, b) for env, b in best.items()}
    paper_name = "the paper's scale (1: the best label's average)"
    stats = report.rliable_statistics(groups, runs, args.last_steps, paper_scale, paper_name, "a best average return <= 0",
                                      args.of, verdicts=args.verdicts)  # fmt: skip
    fixed_name = f"a fixed scale {reference.FIXED_SCALE}"
    fixed = report.rliable_statistics(groups, runs, args.last_steps, reference.fixed_scale(envs), fixed_name,
                                "an env without a reference", args.of, improvements=False)  # fmt: skip
    for entry, suffix in ((stats, ""), (fixed, "_fixed")):
        if not isinstance(entry, str):
            written += figures.plot_statistics(entry["aggregates"], {k: np.array(v) for k, v in entry["profiles"].items()},
                                               np.array(entry["taus"]), entry["improvements"], entry["of"], out,
                                               suffix=suffix, scale=entry["scale"])  # fmt: skip
    against_published = report.published_verdicts(groups, published, args.published_steps, args.published_at)
    raw_bias = value_bias_curves(runs, args.max_timesteps, key="mean", min_timesteps=args.bias_from)
    bias_improvements = report.value_bias_statistics(bias_curves, runs, args.of, args.verdicts, args.bias_from)
    # summary.md, section by section in this order (an empty section is left out); rebuild_runs reads its tables back
    sections = {
        "runs": f"Runs: {', '.join(report.shown(folder, out) for folder in args.folders)} ({len(runs)} runs)"
        + report.budget_line(found, args.max_timesteps),
        "scores": tables.scores_markdown(table, args.last_steps, flops or None),
        "published": report.published_markdown(against_published, args.published_steps, args.published_at)
        if against_published
        else "",
        "rliable": report.statistics_markdown(stats),
        "rliable_fixed_scale": report.statistics_markdown(fixed),
        "returns": f"{RETURNS_TITLE}:\n\n{tables.returns_markdown(groups, args.steps)}",
        "value_bias": tables.value_bias_markdown(bias_curves, raw_bias),
        "value_bias_improvements": bias_improvements.pop("markdown", ""),
    }
    per_run, per_run_rows = report.per_run_scores(groups, bias_curves, args.last_steps, out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "per_run.md").write_text(per_run + "\n")  # beside summary.md, which a rebuild from its tables reproduces
    markdown = "\n\n".join(part for part in sections.values() if part)
    if curves is None:
        markdown += "\n\nThe normalized score is not defined here (a best average return <= 0): no normalized-score curves."
    data = {"normalized_scores": table, "flops_vs_redq": flops, "rliable": None if isinstance(stats, str) else stats,
            "rliable_fixed_scale": None if isinstance(fixed, str) else fixed,
            "value_bias_improvements": bias_improvements or None, "published": against_published or None,
            "runs": [report.shown(r.path, out) for r in runs], "per_run": per_run_rows,
            "tables": report.per_seed_tables(groups, bias_curves, raw_bias)}  # fmt: skip
    _write(out, "summary", markdown, data)
    print(markdown)
    print(f"wrote {', '.join(str(p) for p in written)} and {out / 'summary.md'}, {out / 'summary.json'}, {out / 'per_run.md'}")


def _published_numbers(items: list[str]) -> dict[str, float]:
    """:return: ``plot --published``'s ``ENV=RETURN`` items as a mapping, or a :class:`CommandError` naming a bad one"""
    found = {}
    for item in items:
        env, _, value = item.partition("=")
        try:
            found[env] = float(value)
        except ValueError:
            raise CommandError(f"--published {item!r}: use ENV=RETURN, e.g. Hopper-v4=3517") from None
        if not env:
            raise CommandError(f"--published {item!r}: use ENV=RETURN, e.g. Hopper-v4=3517")
    return found


def maze_visitation(argv: list[str]) -> None:
    """``sb3-omnet maze-visitation RUNS -o OUT``: visitation maps and visited-cell fractions, success rates."""
    from sb3_omnet.analysis import maze_maps
    from sb3_omnet.analysis.visitation import POSITIONS_FILE

    parser = argparse.ArgumentParser(prog="sb3-omnet maze-visitation", description="Visitation maps of maze runs.")
    parser.add_argument("folder", help="a folder of PointMaze2D-v0 runs that recorded positions.npz")
    parser.add_argument("-o", "--out", default=None, help="output folder (default: <folder>/figures)")
    parser.add_argument("--steps", nargs="+", type=int, default=[100, 500, 1000], help="K: env steps after the warm-up")
    parser.add_argument("--bins", type=int, default=30, help="grid cells per side")
    parser.add_argument("--labels", nargs="+", help="only these labels, in this order (default: all)")
    args = parser.parse_args(argv)
    if args.bins < 1 or min(args.steps) < 1:
        raise CommandError("--bins and --steps must be >= 1")
    runs = _runs(args.folder, args.labels, env="PointMaze2D-v0")
    recorded = [r for r in runs if (r.path / POSITIONS_FILE).is_file()]
    if not recorded:
        raise CommandError(f"{args.folder}: no maze run recorded {POSITIONS_FILE} (the PositionRecorder callback)")
    complete: list[Run] = []
    skipped: list[Run] = []
    for run in recorded:
        with np.load(run.path / POSITIONS_FILE) as data:
            enough = data["timesteps"].size and data["timesteps"].max() >= int(data["learning_starts"]) + max(args.steps)
        (complete if enough else skipped).append(run)
    if not complete:
        raise CommandError(f"{args.folder}: no run has {max(args.steps)} env steps after its warm-up yet")
    order = args.labels or sorted({r.label for r in complete})
    groups = {key: group for key, group in group_runs(complete).items() if key[0] in order}
    groups = dict(sorted(groups.items(), key=lambda item: order.index(item[0][0])))
    out = Path(args.out or Path(args.folder) / "figures")
    maps = maze_maps.visitation(groups, args.steps, args.bins)
    rates = maze_maps.success_rates(group_runs(runs))
    written = maze_maps.plot_visitation(maps, out) + maze_maps.plot_success(rates, out)
    header = "| label | seeds | " + " | ".join(f"K = {k}" for k in args.steps) + " |"
    lines = [
        f"Fraction of the {args.bins}x{args.bins} cells visited in the first K env steps after the warm-up "
        "(mean ± std across seeds; per seed in brackets)",
        "",
        header,
        "|---|---|" + "---|" * len(args.steps),
    ]
    for label, per_k in maps.items():
        cells = [f"{e['mean']:.3f} ± {e['std']:.3f} [{', '.join(f'{f:.3f}' for f in e['fractions'])}]" for e in per_k.values()]
        lines.append(f"| {label} | {next(iter(per_k.values()))['seeds']} | " + " | ".join(cells) + " |")
    every_step = sorted({int(s) for steps, _ in rates.values() for s in steps})
    header = "| label | seeds | " + " | ".join(str(s) for s in every_step) + " |"
    lines += ["", "Success rate of the deterministic evaluations (mean across seeds) at each evaluation step:", "",
              header, "|---|---|" + "---|" * len(every_step)]  # fmt: skip
    for label, (steps, values) in rates.items():
        at = dict(zip(steps.tolist(), values.mean(axis=0)))
        lines.append(
            f"| {label} | {len(values)} | " + " | ".join(f"{at[s]:.2f}" if s in at else "-" for s in every_step) + " |"
        )
    fractions = {label: {str(k): e["fractions"] for k, e in per_k.items()} for label, per_k in maps.items()}
    of = next(iter(maps))
    improvements = maze_maps.coverage_improvements(fractions, of) if len(maps) > 1 else {}
    if improvements and all(len(f) > 1 for per_k in fractions.values() for f in per_k.values()):
        lines += ["", f"Probability that a run of {of} visits more cells than a run of each other label "
                  "(95% stratified-bootstrap CI):", "", maze_maps.coverage_markdown(improvements, of)]  # fmt: skip
    if skipped:
        lines += [
            "",
            f"Skipped (fewer than {max(args.steps)} steps after the warm-up): "
            + ", ".join(report.shown(r.path, out) for r in skipped),
        ]
    markdown = "\n".join(lines)
    data = {label: {str(k): {key: e[key] for key in ("fractions", "mean", "std", "seeds")} for k, e in per_k.items()}
            for label, per_k in maps.items()}  # fmt: skip
    data_all = {"visited_fraction": data, "success_rate": {label: {"steps": s.tolist(), "per_seed": v.tolist()}
                                                           for label, (s, v) in rates.items()},
                "visited_fraction_improvements": {"of": of, "improvements": improvements}}  # fmt: skip
    _write(out, "visitation", markdown, data_all)
    print(markdown)
    print(f"wrote {', '.join(str(p) for p in written)} and {out / 'visitation.md'}, {out / 'visitation.json'}")


def trajectories(argv: list[str]) -> None:
    """``sb3-omnet trajectories RUN -o OUT``: each actor subnet's deterministic path at saved checkpoints."""
    import sb3_omnet
    from sb3_omnet.analysis import maze_maps

    parser = argparse.ArgumentParser(prog="sb3-omnet trajectories", description="Per-subnet paths of a maze run.")
    parser.add_argument("run", help="a PointMaze2D-v0 run folder with checkpoints (rl_model_<N>_steps.zip)")
    parser.add_argument("-o", "--out", default=None, help="output folder (default: <run>/figures)")
    parser.add_argument(
        "--grad-steps", nargs="+", type=int, help="gradient steps to show (nearest checkpoints; default: 4 spread)"
    )
    args = parser.parse_args(argv)
    run = Path(args.run)
    if not (run / "evaluations.npz").is_file() and not list(run.glob("*.zip")):
        raise CommandError(f"{run}: not a run folder (no evaluations.npz or model zip)")
    algo = run.parent.name
    if algo not in sb3_omnet.ALGORITHMS:
        raise CommandError(f"{run}: its parent folder {algo!r} is not an algorithm of this package")
    models = [(path, sb3_omnet.ALGORITHMS[algo].load(path, device="cpu")) for path in maze_maps.checkpoints_of(run)]
    if not models:
        raise CommandError(f"{run}: no checkpoints (train with --save-freq) and no final model")
    by_updates = {int(model._n_updates): (path, model) for path, model in models}
    updates = sorted(by_updates)
    if args.grad_steps:
        chosen = sorted({min(updates, key=lambda u: abs(u - wanted)) for wanted in args.grad_steps})
    else:
        chosen = sorted({updates[int(i)] for i in np.linspace(0, len(updates) - 1, min(4, len(updates)))})
    out = Path(args.out or run / "figures")
    panels, data = [], {}
    for grad_steps in chosen:
        path, model = by_updates[grad_steps]
        paths = maze_maps.subnet_paths(model)
        panels.append((f"{grad_steps} gradient steps\n(env step {model.num_timesteps})", paths))
        data[str(grad_steps)] = {"checkpoint": report.shown(path, out), "env_step": int(model.num_timesteps),
                                 "paths": paths.tolist()}  # fmt: skip
    written = maze_maps.plot_trajectories(panels, out)
    ends = ["| gradient steps | env step | subnets at the goal | final positions |", "|---|---|---|---|"]
    from sb3_omnet.envs.maze import GOAL, GOAL_RADIUS

    for grad_steps_key, entry in data.items():
        final = np.array(entry["paths"])[:, -1]
        reached = int((np.linalg.norm(final - np.array(GOAL), axis=1) < GOAL_RADIUS).sum())
        positions = "; ".join(f"({x:.2f}, {y:.2f})" for x, y in final)
        ends.append(f"| {grad_steps_key} | {entry['env_step']} | {reached} of {len(final)} | {positions} |")
    _write(out, "trajectories", "\n".join(ends), data)
    print("\n".join(ends))
    print(f"wrote {', '.join(str(p) for p in written)}")


def _checkpoint_runs_parser(prog: str, description: str, what: str) -> argparse.ArgumentParser:
    """The arguments of the commands that read runs' checkpoints: runs, their algorithms, labels, steps, seed, -o."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("runs", nargs="+", help=f"run folders with checkpoints (rl_model_<N>_steps.zip){what}")
    parser.add_argument(
        "--algo", nargs="+", help="the algorithm that trained each run, or one for all (default: each run's parent folder)"
    )
    parser.add_argument("--labels", nargs="+", help="a name per run in the table (default: the folders as given)")
    parser.add_argument("--steps", nargs="+", type=int, help="env steps to report (default: every checkpoint)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the policy's samples (and of what the command draws)")
    parser.add_argument("-o", "--out", default=None, help="output folder (default: <run>/figures for one run)")
    return parser


def _checkpoint_runs(args: argparse.Namespace) -> tuple[list[tuple[Path, str, str]], Path]:
    """:return: (run folder, algorithm name, label) of each run of a :func:`_checkpoint_runs_parser` command, and the
    output folder"""
    runs = [Path(run) for run in args.runs]
    out = Path(args.out or runs[0] / "figures")
    algos = args.algo or [run.parent.name for run in runs]
    labels = args.labels or [report.shown(run, out) for run in runs]
    if len(algos) == 1:
        algos = algos * len(runs)
    for name, values in (("--algo", algos), ("--labels", labels)):
        if len(values) != len(runs):
            raise CommandError(f"{name}: give one value per run ({len(runs)}), or none")
    if args.out is None and len(runs) > 1:
        raise CommandError("-o is needed with several runs")
    return list(zip(runs, algos, labels)), out


def diagnose(argv: list[str]) -> None:
    """``sb3-omnet diagnose RUN [RUN ...]``: policy entropy, action spread and the critic's action-gradients per checkpoint."""
    import sb3_omnet
    from sb3_omnet.analysis import diagnose as diagnostics
    from sb3_omnet.core.ensemble_sac import EnsembleSAC

    parser = _checkpoint_runs_parser(
        "sb3-omnet diagnose", "Policy diagnostics of runs' checkpoints, on their replay buffers.", " and a replay buffer"
    )
    parser.add_argument("--n", type=int, default=2560, help="observations per checkpoint (default: 2560)")
    parser.add_argument(
        "--append", action="store_true", help="keep the runs already in <out>/diagnostics.json (a run given again is replaced)"
    )
    args = parser.parse_args(argv)
    runs, out = _checkpoint_runs(args)
    if args.n < 2:
        raise CommandError(f"--n={args.n} is not allowed: use an int >= 2")
    results: dict[str, dict[int, dict[str, float]]] = {}
    if args.append and (out / "diagnostics.json").is_file():  # the rows of runs whose folders may be gone
        earlier = json.loads((out / "diagnostics.json").read_text())
        results = {label: {int(step): values for step, values in by_step.items()} for label, by_step in earlier.items()}
    for run, algo, label in runs:
        algorithm = sb3_omnet.ALGORITHMS.get(algo)
        if algorithm is None or not issubclass(algorithm, EnsembleSAC):
            raise CommandError(f"{run}: algorithm {algo!r} is not one of this package's ensemble algorithms (pass --algo)")
        try:
            results[label] = diagnostics.diagnose_run(run, algorithm, args.steps, args.n, args.seed)
        except ValueError as error:
            raise CommandError(str(error)) from None
    table = diagnostics.markdown_table(results)
    data = {label: {str(step): values for step, values in by_step.items()} for label, by_step in results.items()}
    _write(out, "diagnostics", table, data)
    print(table)


def value_bias(argv: list[str]) -> None:
    """``sb3-omnet value-bias RUN [RUN ...]``: the value bias of runs' checkpoints, written as their ``value_bias.npz``."""
    import sb3_omnet
    from sb3_omnet.analysis import checkpoint_bias

    parser = _checkpoint_runs_parser(
        "sb3-omnet value-bias", "The value bias of runs' checkpoints, measured afterwards as the value-bias callback does.", ""
    )
    parser.add_argument("--env", default=None, help="env id to roll out (default: the run's, from its <env>/args.yml)")
    parser.add_argument("--n-pairs", type=int, default=1000, help="(s, a) pairs per measurement (REDQ: 1000)")
    parser.add_argument("--keep-first", type=int, default=350, help="states kept from the start of each episode (REDQ: ~350)")
    parser.add_argument("--overwrite", action="store_true", help="replace a run's value_bias.npz")
    args = parser.parse_args(argv)
    runs, out = _checkpoint_runs(args)
    for name in ("n_pairs", "keep_first"):
        if getattr(args, name) < 1:
            raise CommandError(f"--{name.replace('_', '-')}={getattr(args, name)} is not allowed: use an int >= 1")
    results = {}
    for run, algo, label in runs:
        algorithm = sb3_omnet.ALGORITHMS.get(algo)
        if algorithm is None:
            raise CommandError(f"{run}: unknown algorithm {algo!r} (pass --algo; allowed: {', '.join(sb3_omnet.ALGORITHMS)})")
        try:
            path = checkpoint_bias.output_path(run, args.overwrite)  # refused before measuring, not after
            results[label] = checkpoint_bias.measure_checkpoints(
                run, algorithm, args.steps, args.env, args.n_pairs, args.keep_first, args.seed
            )
        except ValueError as error:
            raise CommandError(str(error)) from None
        np.savez(path, **results[label])  # type: ignore[arg-type]
    table = checkpoint_bias.markdown_table(results)
    data = {label: {key: values.tolist() for key, values in arrays.items()} for label, arrays in results.items()}
    _write(out, "value_bias", table, data)
    print(table)


def run_cost(argv: list[str]) -> None:
    """``sb3-omnet run-cost RUN [RUN ...]``: each run's minutes per 1000 env steps after the warm-up, as markdown."""
    from sb3_omnet.analysis import run_cost as reader

    parser = argparse.ArgumentParser(prog="sb3-omnet run-cost", description=(reader.__doc__ or "").split("\n\n")[0].strip())
    parser.add_argument("runs", nargs="+", help="run folders (their *monitor.csv) or monitor.csv files")
    parser.add_argument("--after", type=int, default=5000, help="env steps left out at the start (default: 5000)")
    args = parser.parse_args(argv)
    rows = ["| run | minutes per 1000 env steps | env steps measured |", "|---|---|---|"]
    for run in map(Path, args.runs):
        monitors = sorted(run.glob("*monitor.csv")) if run.is_dir() else [run]
        if len(monitors) != 1:
            raise CommandError(f"{run}: expected one monitor.csv, found {len(monitors)}")
        try:
            cost, measured = reader.minutes_per_1000_steps(monitors[0], args.after)
        except ValueError as error:
            raise CommandError(str(error)) from None
        rows.append(f"| {run} | {cost:.2f} | {measured} |")
    print("\n".join(rows))
