"""
The markdown tables of a ``plot`` summary: the normalized scores, the per-seed returns and the value bias, in the
format :mod:`sb3_omnet.analysis.summaries` reads back from summaries written before ``summary.json`` held the tables.
"""

import numpy as np

from sb3_omnet.analysis.runs import BiasCurves, Groups, common_curve
from sb3_omnet.analysis.summaries import BIAS_TITLE, ENV_COLUMN, FLOPS_COLUMN


def value_bias_markdown(curves: BiasCurves, raw: BiasCurves | None = None) -> str | None:
    """
    :param curves: the normalized bias (:func:`value_bias_curves`)
    :param raw: the bias Q - G itself (``key="mean"``), a column per seed beside the normalized one
    :return: the value bias per label, env and measured env step (mean and std across seeds, per seed) as markdown;
        ``None`` when no run measured it
    """
    if not curves:
        return None
    lines = [f"{BIAS_TITLE} (Q - G) / max(|mean G|, 10) of the value-bias callback (Q - G itself per seed; nan "
             "where a run kept only the normalized bias, such as one rebuilt from an older summary):", "",
             "| label | env | env steps | bias: mean ± std across seeds | per seed | Q - G per seed |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for key, (steps, values) in curves.items():
        raw_values = raw[key][1] if raw is not None and key in raw else np.full_like(values, np.nan)
        for step, column, raw_column in zip(steps, values.T, raw_values.T):
            per_seed = ", ".join(f"{v:.2f}" for v in column)
            raw_per_seed = ", ".join(f"{v:.4g}" for v in raw_column)
            lines.append(f"| {key[0]} | {key[1]} | {int(step)} | {column.mean():.2f} ± {column.std():.2f} | {per_seed} | "
                         f"{raw_per_seed} |")  # fmt: skip
    return "\n".join(lines)


def scores_markdown(table: dict[str, dict], last_steps: int, flops_vs_redq: dict[str, float] | None = None) -> str:
    """:return: the normalized-score table (and FLOPs ratios) as markdown"""
    envs = sorted({env for entry in table.values() for env in entry["raw"]})
    header = ["label", *[f"{env}{ENV_COLUMN}" for env in envs], "normalized score"]
    if flops_vs_redq:
        header.append(FLOPS_COLUMN)
    lines = [f"Average evaluation return over the last {last_steps} env steps, mean over seeds; normalized by the best "
             "label on each env, then averaged over envs.", "", "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]  # fmt: skip
    for label, entry in sorted(table.items(), key=lambda item: -np.nan_to_num(item[1]["mean"], nan=-np.inf)):
        cells = [label]
        for env in envs:
            if env in entry["raw"]:
                cells.append(f"{entry['raw'][env]:.1f} / {entry['normalized'][env]:.2f}, {entry['seeds'][env]}")
            else:
                cells.append("-")
        cells.append(f"{entry['mean']:.2f}")
        if flops_vs_redq:
            cells.append(f"{flops_vs_redq[label]:.2f}" if label in flops_vs_redq else "-")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def returns_markdown(groups: Groups, steps: list[int] | None = None) -> str:
    """:return: per label and env, the evaluation return (mean and std across seeds, per seed in brackets) at the
    given env steps (default: every evaluation step the runs share) as markdown"""
    lines = ["| label | env | env steps | return: mean ± std across seeds | per seed |", "|---|---|---|---|---|"]
    for (label, env), runs in groups.items():
        shared, values = common_curve(runs)
        for step in steps or list(shared):
            if step not in shared:
                continue
            column = values[:, list(shared).index(step)]
            per_seed = ", ".join(f"{v:.1f}" for v in column)
            lines.append(f"| {label} | {env} | {step} | {column.mean():.1f} ± {column.std():.1f} | {per_seed} |")
    return "\n".join(lines)
