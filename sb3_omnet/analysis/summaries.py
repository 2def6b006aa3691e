"""
Runs rebuilt from a summary that ``sb3-omnet plot`` wrote, for runs whose folders are gone: a results folder
committed with its tables can be plotted again beside new runs, at equal env steps. Each evaluation's mean return is
kept (every episode of a rebuilt evaluation holds that mean, so per-episode spread is lost) and, where the runs
measured it, the normalized value bias and Q - G itself; a summary of one env gives each label's FLOPs relative to REDQ
where it counted them.

A ``summary.json`` with ``"tables"`` (``plot`` writes them since 0.2.0: :func:`sb3_omnet.analysis.report.per_seed_tables`)
is read as it is, unrounded. A summary written before has only its markdown tables, read back here (the one reader of
that format; :mod:`sb3_omnet.analysis.figures` writes it): returns to 0.1, the bias to 0.01, Q - G to 4 digits.
"""

import json
import re
from pathlib import Path

import numpy as np

import sb3_omnet
from sb3_omnet.analysis.runs import Run

RETURNS_TITLE = "Evaluation returns"
BIAS_TITLE = "Normalized value bias"
#: the per-run scores (sb3-omnet plot's per_run.md)
PER_RUN_TITLE = "Per run:"
# label | env | env steps | mean ± std | per seed [| Q - G per seed: the value-bias table since it has the column]
_ROW = re.compile(r"^\| (\S+) \| (\S+) \| (\d+) \| [^|]+ \| ([^|]+) \|(?: ([^|]+) \|)?$")

Table = dict[tuple[str, str], dict[int, list[float]]]  # (label, env) -> env step -> the value of each seed
FLOPS_COLUMN = "FLOPs / REDQ"
ENV_COLUMN = " (raw / normalized, seeds)"


def summary_tables(markdown: str) -> dict[str, Table]:
    """
    :param markdown: a ``summary.md`` of ``sb3-omnet plot``
    :return: ``"returns"``, ``"bias"`` (normalized) and ``"raw bias"`` (Q - G): its per-seed tables
    """
    found: dict[str, Table] = {"returns": {}, "bias": {}, "raw bias": {}}
    section = None
    for line in markdown.splitlines():
        if line.startswith(RETURNS_TITLE):
            section = "returns"
        elif line.startswith(BIAS_TITLE):
            section = "bias"
        elif line.startswith(PER_RUN_TITLE):  # a per_run.md pasted into a summary is not read back
            section = None
        match = _ROW.match(line)
        if section is None or match is None:
            continue
        label, env, step, per_seed, raw = match.groups()
        found[section].setdefault((label, env), {})[int(step)] = [float(v) for v in per_seed.split(",")]
        if section == "bias" and raw is not None:
            found["raw bias"].setdefault((label, env), {})[int(step)] = [float(v) for v in raw.split(",")]
    return found


def flops_column(markdown: str) -> dict[tuple[str, str], float]:
    """
    :param markdown: a ``summary.md`` of ``sb3-omnet plot``
    :return: (label, env) -> FLOPs relative to REDQ, from its normalized-score table when that table has one env
        (with more, the column is an average over envs); empty when it has no such column
    """
    header: list[str] | None = None
    found: dict[tuple[str, str], float] = {}
    for line in markdown.splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if header is None:
            envs = [cell for cell in cells[1:] if cell.endswith(ENV_COLUMN)]
            if cells[0] == "label" and len(envs) == 1 and cells[-1] == FLOPS_COLUMN:
                header, env = cells, envs[0].removesuffix(ENV_COLUMN)
            continue
        if not line.startswith("|"):
            break
        if len(cells) == len(header) and cells[-1] not in ("-", "---"):
            found[(cells[0], env)] = float(cells[-1])
    return found


def _algo(label: str) -> str:
    """The algorithm a label names: itself, or the algorithm its name starts with (``omnet-subnets2``: ``omnet``)."""
    if label in sb3_omnet.ALGORITHMS:
        return label
    prefixes = [algo for algo in sb3_omnet.ALGORITHMS if label.startswith(f"{algo}-")]
    return max(prefixes, key=len) if prefixes else label


def _tables_of_markdown(markdown: str) -> tuple[dict[str, Table], dict[tuple[str, str], float]]:
    return summary_tables(markdown), flops_column(markdown)


def _tables_of_json(path: Path) -> tuple[dict[str, Table], dict[tuple[str, str], float]] | None:
    """The tables of a ``summary.json`` beside the summary, or ``None`` where there is none or it holds no tables."""
    if not path.is_file():
        return None
    data = json.loads(path.read_text())
    if "tables" not in data:
        return None
    tables: dict[str, Table] = {}
    for name, key in (("returns", "returns"), ("bias", "bias"), ("raw bias", "raw_bias")):
        tables[name] = {}
        for entry in data["tables"][key]:
            columns = np.array(entry["per_seed"], dtype=float).T  # (steps, seeds)
            tables[name][(entry["label"], entry["env"])] = {s: list(c) for s, c in zip(entry["steps"], columns)}
    envs = {env for _, env in tables["returns"]}
    ratios = data.get("flops_vs_redq") or {}
    flops = (
        {(label, env): float(ratios[label]) for label, env in tables["returns"] if label in ratios} if len(envs) == 1 else {}
    )
    return tables, flops


def rebuild_runs(summary: str | Path) -> list[Run]:
    """
    :param summary: a ``summary.md`` written by ``sb3-omnet plot`` (its ``summary.json`` read where it has the tables),
        whose returns table lists every evaluation
    :return: its runs, one per label, env and seed column, in memory: ``path`` is the summary, ``seed`` the column's
        index (the table orders each label's seeds), ``value_bias`` the bias table's rows where it has them; the
        algorithm is the label's (:func:`_algo`)
    :raises ValueError: when the file holds no returns table
    """
    summary = Path(summary)
    tables, flops = _tables_of_json(summary.with_suffix(".json")) or _tables_of_markdown(summary.read_text())
    if not tables["returns"]:
        raise ValueError(f"{summary}: no per-seed returns table ('{RETURNS_TITLE}') to rebuild runs from")
    runs = []
    for (label, env), by_step in tables["returns"].items():
        steps = np.array(sorted(by_step))
        per_seed = np.array([by_step[int(step)] for step in steps])  # (steps, seeds)
        bias, raw = tables["bias"].get((label, env), {}), tables["raw bias"].get((label, env), {})
        for seed in range(per_seed.shape[1]):
            value_bias = None
            if bias:
                bias_steps = sorted(bias)
                value_bias = {"timesteps": np.array(bias_steps, dtype=float),
                              "normalized_mean": np.array([bias[step][seed] for step in bias_steps])}  # fmt: skip
                if raw:
                    value_bias["mean"] = np.array([raw[step][seed] for step in bias_steps])
            returns = per_seed[:, seed : seed + 1]
            runs.append(Run(summary, label, _algo(label), env, seed, steps, returns, value_bias=value_bias,
                            flops_vs_redq=flops.get((label, env))))  # fmt: skip
    return runs
