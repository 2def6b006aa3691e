"""
The paper's result figures from run folders (Figures 2, 3, 4 and 9): learning curves with
bootstrap confidence bands across seeds, the normalized score, the FLOPs-vs-score scatter, normalized-score
curves (the ablations) and value-bias curves. Each figure is written as PNG and PDF. Plotting only: what they show
is computed in :mod:`~sb3_omnet.analysis.runs` and :mod:`~sb3_omnet.analysis.report`, the tables are
:mod:`~sb3_omnet.analysis.tables`.
"""

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter

from sb3_omnet.analysis.runs import BiasCurves, Groups, common_curve, normalized_scores
from sb3_omnet.analysis.statistics import curve_interval
from sb3_omnet.analysis.verdicts import PUBLISHED_MARGIN


def save_figure(fig: Figure, out: str | Path, name: str) -> list[Path]:
    """Write ``fig`` as ``<out>/<name>.png`` and ``.pdf``; :return: the two paths"""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{name}.png", out / f"{name}.pdf"]
    for path in paths:
        fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return paths


def _panels(envs: list[str]) -> tuple[Figure, list[plt.Axes]]:
    columns = min(len(envs), 4)
    rows = -(-len(envs) // columns)
    # constrained: each panel's y label gets room beside its left neighbour, and the title above the panels
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.3 * rows), squeeze=False, layout="constrained")
    for ax in axes.flat[len(envs) :]:
        ax.set_visible(False)
    return fig, list(axes.flat)


def _steps_axis(ax: plt.Axes) -> None:
    """Env steps in thousands ("125K"), so that six-digit ticks do not run into each other."""
    ax.xaxis.set_major_formatter(FuncFormatter(lambda steps, _: f"{steps / 1000:g}K" if steps else "0"))


def _band(ax: plt.Axes, steps: np.ndarray, values: np.ndarray, label: str) -> None:
    mean = values.mean(axis=0)
    marker = "o" if len(steps) <= 20 else None  # single or sparse evaluations stay visible
    line = ax.plot(steps, mean, marker=marker, markersize=3, label=f"{label} ({len(values)} seed{'s' * (len(values) > 1)})")[0]
    if len(values) > 1:
        low, high = curve_interval(values)
        ax.fill_between(steps, low, high, color=line.get_color(), alpha=0.2, linewidth=0)


def plot_learning_curves(groups: Groups, out: str | Path, published: Mapping[str, float] | None = None) -> list[Path]:
    """
    One panel per env, one line per label: the mean evaluation return across seeds, with a bootstrap CI band.

    :param published: published average returns per env, drawn as a dashed line with the published-number rule's
        threshold (:data:`sb3_omnet.analysis.verdicts.PUBLISHED_MARGIN` below it) dotted
    """
    envs = sorted({env for _, env in groups})
    fig, axes = _panels(envs)
    for ax, env in zip(axes, envs):
        for (label, group_env), runs in groups.items():
            if group_env == env:
                _band(ax, *common_curve(runs), label)
        if published and env in published:
            ax.axhline(published[env], color="0.3", linestyle="--", linewidth=1, label=f"published {published[env]:g}")
            threshold = (1 - PUBLISHED_MARGIN) * published[env]
            ax.axhline(threshold, color="0.3", linestyle=":", linewidth=1, label=f"the rule's threshold {threshold:.0f}")
        ax.set(title=env, xlabel="env steps", ylabel="evaluation return")
        _steps_axis(ax)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Learning curves: mean across seeds, 95% bootstrap CI of the mean (rliable)", fontsize=10)
    return save_figure(fig, out, "learning_curves")


def plot_normalized_curves(groups: Groups, out: str | Path, last_steps: int) -> list[Path] | None:
    """The ablation figure: per label, the evaluation return normalized per env (by the best final average, as in
    :func:`normalized_scores`) and averaged over envs, over env steps; ``None`` where the score is not defined."""
    table = normalized_scores(groups, last_steps)
    best = {env: max(t["raw"][env] for t in table.values() if env in t["raw"]) for _, env in groups}
    if any(b <= 0 for b in best.values()):
        return None
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for label in table:
        curves = []
        for (group_label, env), runs in groups.items():
            if group_label == label:
                steps, values = common_curve(runs)
                curves.append((steps, values / best[env]))
        shared = curves[0][0]
        for steps, _ in curves[1:]:
            shared = np.intersect1d(shared, steps)
        per_seed = [values[:, np.searchsorted(steps, shared)] for steps, values in curves]
        seeds = min(len(v) for v in per_seed)
        _band(ax, shared, np.mean([v[:seeds] for v in per_seed], axis=0), label)
    ax.set(xlabel="env steps", ylabel="normalized score", title=f"Normalized score over {len(best)} env(s)")
    _steps_axis(ax)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save_figure(fig, out, "normalized_score_curves")


def plot_flops_scatter(table: dict[str, dict], flops_vs_redq: dict[str, float], out: str | Path) -> list[Path]:
    """The efficiency scatter: training FLOPs per iteration relative to REDQ against the normalized score."""
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    for label, ratio in flops_vs_redq.items():
        score = table[label]["mean"]
        ax.scatter([ratio], [score], s=40)
        ax.annotate(label, (ratio, score), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set(xlabel="training FLOPs per iteration / REDQ's (torch.utils.flop_counter)", ylabel="normalized score")
    ax.set_xscale("log")
    ax.grid(alpha=0.3)
    return save_figure(fig, out, "flops_vs_score")


#: the value-bias figure switches to a symmetric log scale when a normalized bias exceeds this
SYMLOG_ABOVE = 50.0


def plot_value_bias(curves: BiasCurves, out: str | Path) -> list[Path] | None:
    """Value-bias curves (:func:`value_bias_curves`): the normalized bias over env steps, mean across seeds
    with a bootstrap CI band, one panel per env; ``None`` when no run measured it."""
    if not curves:
        return None
    envs = sorted({env for _, env in curves})
    fig, axes = _panels(envs)
    for ax, env in zip(axes, envs):
        for (label, curve_env), (steps, values) in curves.items():
            if curve_env == env:
                _band(ax, steps, values, label)
        ax.axhline(0.0, color="black", linewidth=0.8)
        if max(np.abs(values).max() for (_, curve_env), (_, values) in curves.items() if curve_env == env) > SYMLOG_ABOVE:
            ax.set_yscale("symlog", linthresh=1.0)  # overestimates by orders of magnitude beside biases near 0
        ax.set(title=env, xlabel="env steps", ylabel="(Q - G) / max(|mean G|, 10)")
        _steps_axis(ax)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Normalized value bias of the critic: mean across seeds, 95% bootstrap CI of the mean (rliable)", fontsize=10)
    return save_figure(fig, out, "value_bias")


def plot_statistics(
    aggregates: dict[str, dict[str, list]],
    profiles: dict[str, np.ndarray],
    taus: np.ndarray,
    improvements: dict[str, list[float]],
    of: str | None,
    out: str | Path,
    suffix: str = "",
    scale: str = "the paper's scale",
) -> list[Path]:
    """
    The aggregate metrics with their intervals, the performance profiles and the probabilities of improvement.

    :param suffix: appended to each file's name (one set of figures per scale)
    :param scale: what the normalized score's 0 and 1 are, in words (the titles say it)
    """
    labels = list(aggregates)
    # constrained layout keeps the title above the panels' titles, however few rows the figure has
    fig, axes = plt.subplots(1, 3, figsize=(11, 0.9 + 0.45 * len(labels)), squeeze=False, layout="constrained")
    for ax, (name, title) in zip(axes[0], (("iqm", "IQM"), ("mean", "mean"), ("optimality_gap", "optimality gap"))):
        for row, label in enumerate(labels):
            point, low, high = aggregates[label][name]
            ax.plot([low, high], [row, row], linewidth=6, alpha=0.4)
            ax.plot([point], [row], "k|", markersize=12)
        ax.set_yticks(range(len(labels)), labels if ax is axes[0][0] else [""] * len(labels))
        ax.set_title(title, fontsize=9)
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(f"Normalized score, {scale}: point estimate and 95% stratified-bootstrap CI (rliable)", fontsize=9)
    written = save_figure(fig, out, "aggregate_metrics" + suffix)

    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    for label, (profile, low, high) in profiles.items():
        line = ax.plot(taus, profile, label=label)[0]
        ax.fill_between(taus, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set(xlabel="normalized score tau", ylabel="fraction of runs with score > tau")
    ax.set_title(f"Performance profiles, {scale}", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    written += save_figure(fig, out, "performance_profiles" + suffix)

    if improvements and of is not None:
        fig, ax = plt.subplots(figsize=(5.0, 0.6 + 0.4 * len(improvements)))
        for row, (point, low, high) in enumerate(improvements.values()):
            ax.plot([low, high], [row, row], linewidth=6, alpha=0.4)
            ax.plot([point], [row], "k|", markersize=12)
        ax.axvline(0.5, color="grey", linestyle="--", linewidth=1)
        ax.set_yticks(range(len(improvements)), [f"P({of} > {other})" for other in improvements])
        ax.set(xlim=(0, 1), xlabel="probability of improvement (95% CI)")
        written += save_figure(fig, out, "probability_of_improvement" + suffix)
    return written
