"""
The numbers and tables of a ``plot`` summary, from grouped runs: each run's window score and value bias, the rliable
statistics (with the verdict rule's inputs), the value-bias probabilities, the verdicts against published numbers,
and how paths and budgets are named. ``sb3-omnet plot`` (:mod:`sb3_omnet.cli.analysis`) only parses, calls these and
writes what they return.
"""

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from sb3_omnet.analysis.runs import Run, common_curve, until


def per_run_scores(groups: dict, curves: dict, last_steps: int, out: Path) -> tuple[str, list[dict[str, Any]]]:
    """
    Each run's window score (its mean evaluation return over the last ``last_steps`` env steps, as the verdicts score
    it) and its mean |normalized value bias| over the checkpoints kept, unrounded in the data and to 4 significant
    digits in the table, so that a sentence quoting them needs no average of rounded cells.

    :param curves: :func:`sb3_omnet.analysis.runs.value_bias_curves` of the same runs
    :return: the markdown table and its rows
    """
    from sb3_omnet.analysis.runs import load_value_bias, seed_scores
    from sb3_omnet.analysis.summaries import PER_RUN_TITLE

    rows: list[dict[str, Any]] = []
    for (label, env), group in sorted(groups.items()):
        scores = seed_scores(group, last_steps)
        measured = [run for run in group if load_value_bias(run) is not None]
        bias = {}
        if (label, env) in curves and len(measured) == len(curves[(label, env)][1]):
            bias = {id(run): float(np.nanmean(np.abs(row))) for run, row in zip(measured, curves[(label, env)][1])}
        for run, score in zip(group, scores):
            rows.append({"label": label, "env": env, "run": shown(run.path, out), "seed": run.seed,
                         "score": float(score), "mean_abs_bias": bias.get(id(run))})  # fmt: skip
    lines = [
        f"{PER_RUN_TITLE} the window score (mean evaluation return over the last {last_steps} env steps, as the verdicts "
        "score it) and the mean |normalized value bias| over the value-bias checkpoints kept:",
        "",
        "| label | env | seed | run | window score | mean \\|bias\\| |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        cell = "" if row["mean_abs_bias"] is None else f"{row['mean_abs_bias']:.4g}"
        lines.append(f"| {row['label']} | {row['env']} | {row['seed']} | {row['run']} | {row['score']:.6g} | {cell} |")
    return "\n".join(lines), rows


def statistics_markdown(entry: dict[str, Any] | str) -> str:
    """The markdown of an rliable statistics entry (taken out of it: summary.json keeps the numbers), or why there is none."""
    if isinstance(entry, str):
        return entry
    entry.pop("probabilities_markdown")
    return entry.pop("markdown")


def published_verdicts(groups: dict, published: dict[str, float], last_steps: int, budget: int) -> list[dict[str, Any]]:
    """
    Each label on an env with a published number, judged by the published-number rule
    (:func:`sb3_omnet.analysis.verdicts.published_verdict`) over its evaluations in the ``last_steps`` env steps up to
    ``budget``. A label with one seed gets its scores and no verdict; a label with a run whose evaluations end before
    ``budget`` gets neither (its shared window would be an earlier one than the number's), and names those runs.
    """
    from sb3_omnet.analysis import verdicts
    from sb3_omnet.analysis.runs import seed_scores

    found: list[dict[str, Any]] = []
    for (label, env), group in sorted(groups.items()):
        if env not in published:
            continue
        threshold = (1 - verdicts.PUBLISHED_MARGIN) * published[env]
        entry: dict[str, Any] = {"label": label, "env": env, "published": published[env], "threshold": threshold}
        ended = [[run.seed, int(run.timesteps[-1])] for run in group if run.timesteps[-1] < budget]
        if ended:
            entry["ended_before"] = ended
        else:
            scores = seed_scores(until(group, budget), last_steps)
            entry["scores"] = scores.tolist()
            if len(scores) >= 2:
                entry.update(verdicts.published_verdict(scores, published[env]))
        found.append(entry)
    return found


def published_markdown(found: list[dict[str, Any]], last_steps: int, budget: int) -> str:
    """:return: :func:`_published_verdicts` as a markdown table"""
    lines = [f"Against a published number at env step {budget} (docs/RESULTS.md's rule): each seed's mean return over "
             f"the last {last_steps} env steps up to it; the mean over seeds with Student's t 95% interval; reached when its "
             "lower bound is at least 0.9 of the number, short when its upper bound is below.", "",
             "| label | env | published | per seed | mean [95% CI] | threshold | verdict |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for entry in found:
        if "ended_before" in entry:
            ends = ", ".join(f"seed {seed} at {step}" for seed, step in entry["ended_before"])
            seeds, interval, verdict = "-", "-", f"none: ends before {budget} ({ends})"
        else:
            seeds = ", ".join(f"{score:.1f}" for score in entry["scores"])
            if "verdict" in entry:
                interval, verdict = f"{entry['mean']:.1f} [{entry['low']:.1f}, {entry['high']:.1f}]", entry["verdict"]
            else:
                interval, verdict = "-", "one seed: none"
        lines.append(f"| {entry['label']} | {entry['env']} | {entry['published']:g} | {seeds} | {interval} | "
                     f"{entry['threshold']:.1f} | {verdict} |")  # fmt: skip
    return "\n".join(lines)


def budget_line(runs: list[Run], max_timesteps: int | None) -> str:
    """:return: what ``--max-timesteps`` kept, naming the runs that ended before it (those are scored on their own
    last steps, not at the others' env steps)"""
    if max_timesteps is None:
        return ""
    short = [f"{r.label} {r.env} seed {r.seed} ({int(r.timesteps[-1])})" for r in runs if r.timesteps[-1] < max_timesteps]
    return f", evaluations up to env step {max_timesteps}" + (f"; ending before it: {', '.join(short)}" if short else "")


def compared_label(of: str | None, runs: list[Run], labels: Iterable[str]) -> str | None:
    """:return: ``of`` (``plot --of``) if it is among ``labels``, without it the first OMNet label among them"""
    labels = set(labels)
    if of is not None:
        return of if of in labels else None
    return next((run.label for run in runs if run.algo == "omnet" and run.label in labels), None)


def value_bias_statistics(
    curves: dict, runs: list[Run], of: str | None, with_verdicts: bool = False, first_step: int | None = None
) -> dict[str, Any]:
    """
    The probability that one label's value bias is smaller than each other label's (the rule of RESULTS.md's "How
    verdicts are decided"), over the labels that measured it on every env with two runs or more each.

    :param of: the label compared with the others (:func:`_compared_label`)
    :param with_verdicts: also the rule's verdicts (:func:`sb3_omnet.analysis.verdicts.comparison_verdicts`)
    :param first_step: the first env step ``curves`` keep (``plot --bias-from``), named in the markdown
    :return: ``{"of", "improvements", "markdown"}`` (and ``"verdicts"``), or ``{}`` where there is nothing to compare
    """
    from sb3_omnet.analysis import statistics, verdicts

    matrices = {label: m for label, m in statistics.value_bias_matrices(curves).items() if len(m) >= 2}
    of = compared_label(of, runs, matrices)
    if of is None or len(matrices) < 2:
        return {}
    found = statistics.improvement_probabilities(matrices, of)
    markdown = statistics.value_bias_markdown(found, of, {label: len(m) for label, m in matrices.items()}, first_step)
    result: dict[str, Any] = {"of": of, "improvements": found, "markdown": markdown}
    if with_verdicts:
        envs = sorted({env for _, env in curves})  # the columns of value_bias_matrices
        result["verdicts"] = verdicts.comparison_verdicts(matrices, envs, of, found)
        table = verdicts.verdicts_markdown(result["verdicts"], found, of, "nearer the return than", ("better",))
        result["markdown"] += "\n\n" + table
    return result


def rliable_statistics(
    groups: dict,
    runs: list[Run],
    last_steps: int,
    scale: dict[str, tuple[float, float]] | None,
    name: str,
    undefined: str,
    of: str | None,
    improvements: bool = True,
    verdicts: bool = False,
) -> dict[str, Any] | str:
    """
    rliable's statistics of the normalized scores (:mod:`sb3_omnet.analysis.statistics`), with the probability of
    improvement of ``of`` over each other label.

    :param scale: per env, the returns that score 0 and 1; ``None`` where the scale is not defined
    :param name: the scale, in words
    :param undefined: why ``scale`` can be ``None``, in words
    :param of: the label whose improvements are estimated (:func:`_compared_label`)
    :param improvements: whether to estimate the probabilities of improvement (a per-env increasing change of scale
        leaves them as they are, so one scale is enough)
    :param verdicts: also the verdict rule's inputs and verdicts (:func:`sb3_omnet.analysis.verdicts.comparison_verdicts`)
    :return: the statistics, or the sentence saying why there are none: the scale is not defined, or fewer than two
        labels cover every env with two runs or more on each (a label with a single run on an env is left out, and the
        statistics say so: its intervals would have zero width)
    """
    from sb3_omnet.analysis import statistics
    from sb3_omnet.analysis import verdicts as rule

    missing = f"No rliable statistics on {name}:"
    if scale is None:
        why = f"{missing} it is not defined here ({undefined})."
        if not improvements:
            return why
        # the probability of improvement needs only the order of the scores within an env: the raw returns give it
        raw = {env: (0.0, 1.0) for _, env in groups}
        found = rliable_statistics(groups, runs, last_steps, raw, "the raw returns", undefined, of, verdicts=verdicts)
        if isinstance(found, str) or not found["improvements"]:
            return why
        table = found["probabilities_markdown"]  # the probabilities, not the aggregates of raw returns
        left_out = f" Left out of them: {found['left_out']}" if found["left_out"] else ""
        return (f"{why} The probabilities of improvement, from the raw returns (they depend only on their order):{left_out}"
                f"\n\n{table}")  # fmt: skip
    matrices, envs = statistics.score_matrices(groups, last_steps, scale)
    if len(matrices) < 2:
        return f"{missing} fewer than two labels ran on every env ({', '.join(envs)})."
    single = sorted(key for key, group in groups.items() if key[0] in matrices and len(group) < 2)
    # rliable takes as many runs of a label on each env as the env where it has the fewest
    named = ", ".join(f"{label} on {env}" for label, env in single)
    unsaid = f"one run only of {named}, and a bootstrap over one run has nothing to say."
    for label in {label for label, _ in single}:
        del matrices[label]
    if len(matrices) < 2:
        return f"{missing} {unsaid}"
    of = compared_label(of, runs, matrices)
    taus = np.linspace(0.0, 1.25, 51)
    aggregates = statistics.aggregate_estimates(matrices)
    found = statistics.improvement_probabilities(matrices, of) if of is not None and improvements else {}
    profiles = statistics.performance_profiles(matrices, taus)
    markdown = statistics.statistics_markdown(aggregates, found, of, envs, {k: len(v) for k, v in matrices.items()}, name)
    probabilities = markdown.rsplit("\n\n", 1)[1]
    judged = None
    if verdicts and of is not None and found:
        judged = rule.comparison_verdicts(matrices, envs, of, found)
        table = rule.verdicts_markdown(judged, found, of)
        probabilities, markdown = f"{probabilities}\n\n{table}", f"{markdown}\n\n{table}"
    if single:
        markdown = f"Left out of the rliable statistics on {name}: {unsaid}\n\n{markdown}"
    if not improvements:
        markdown += "\n\nThe probabilities of improvement are the same on every scale that is increasing per env."
    return {"aggregates": aggregates, "improvements": found, "of": of, "taus": taus.tolist(), "scale": name,
            "profiles": {k: v.tolist() for k, v in profiles.items()}, "left_out": unsaid if single else None,
            "verdicts": judged, "probabilities_markdown": probabilities, "markdown": markdown}  # fmt: skip


def model_file(run: Run) -> Path | None:
    for candidate in (
        run.path / f"{run.env}.zip",
        *sorted(run.path.glob("rl_model_*_steps.zip")),
        run.path / "best_model.zip",
    ):
        if candidate.is_file():
            return candidate
    return None


def shown(path: str | Path, out: Path) -> str:
    """
    A path as the files written into ``out`` name it: as given when relative, relative to ``out`` when absolute, so
    that a results folder committed or sent elsewhere names no machine's absolute path.

    :param path: a path from the command line, or found under one
    :param out: the output folder
    """
    path = Path(path)
    return os.path.relpath(path, out.absolute()) if path.is_absolute() else str(path)


def flops_vs_redq(groups: dict[tuple[str, str], list[Run]]) -> dict[str, float]:
    """
    Each label's FLOPs per iteration relative to REDQ's on the same env, averaged over envs: counted on the first seed
    that kept a model (runs rebuilt from a committed summary have none, and keep its ratio), against REDQ as run here
    (its first label), else REDQ with the paper's settings.
    """
    from sb3_omnet.analysis.flops import flops_of_preset, flops_of_saved_model

    counted: dict[tuple[str, str], float] = {}
    ratios: dict[str, list[float]] = {}
    for (label, env), group in groups.items():
        saved = next(((run, model) for run in group if (model := model_file(run)) is not None), None)
        if saved is not None:
            counted[(label, env)] = flops_of_saved_model(saved[1], saved[0].algo)
        elif group[0].flops_vs_redq is not None:
            ratios.setdefault(label, []).append(group[0].flops_vs_redq)
    redq: dict[str, float] = {}
    for (label, env), value in counted.items():
        if groups[(label, env)][0].algo == "redq":
            redq.setdefault(env, value)
    for env in {env for _, env in counted} - set(redq):
        redq[env] = flops_of_preset("redq", env)
    for (label, env), value in counted.items():
        ratios.setdefault(label, []).append(value / redq[env])
    return {label: float(np.mean(values)) for label, values in ratios.items()}


def per_seed_tables(groups: dict[tuple[str, str], list[Run]], bias: dict, raw_bias: dict) -> dict[str, list[dict[str, Any]]]:
    """
    The per-seed tables of a summary, unrounded, for ``summary.json`` (what :func:`~sb3_omnet.analysis.summaries.rebuild_runs`
    reads back): each label and env's evaluation steps every seed has and each seed's mean return there, and the
    normalized value bias and Q - G where the runs measured them.

    :param bias: :func:`~sb3_omnet.analysis.runs.value_bias_curves` of the runs (normalized)
    :param raw_bias: the same with ``key="mean"`` (Q - G)
    :return: ``"returns"``, ``"bias"``, ``"raw_bias"``: lists of ``{"label", "env", "steps", "per_seed"}``, ``per_seed``
        a list per seed (the table's seed order) of its values at ``steps``
    """

    def entry(key: tuple[str, str], steps: np.ndarray, values: np.ndarray) -> dict[str, Any]:
        return {"label": key[0], "env": key[1], "steps": [int(s) for s in steps], "per_seed": values.tolist()}

    tables: dict[str, list[dict[str, Any]]] = {"returns": [], "bias": [], "raw_bias": []}
    for key, group in groups.items():
        tables["returns"].append(entry(key, *common_curve(group)))
    for name, curves in (("bias", bias), ("raw_bias", raw_bias)):
        tables[name] = [entry(key, steps, values) for key, (steps, values) in curves.items()]
    return tables
