"""
Runs read into :class:`Run` s grouped by label and env: folders in rl_zoo3's log layout
(``<root>/[<label>/]<algo>/<env>_<id>/evaluations.npz``), as ``sb3-omnet train -f`` and ``sb3-omnet sweep`` write
them, and single run folders as ``sb3-omnet train --run-folder`` writes them (``evaluations.npz`` beside
``<env>/args.yml``). This module is the one reader of both layouts.
"""

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml

import sb3_omnet
from sb3_omnet.callbacks.value_bias import VALUE_BIAS_FILE


class _ArgsLoader(yaml.SafeLoader):
    """Reads rl_zoo3's ``args.yml`` (an ``OrderedDict`` dump) without executing anything."""


_ArgsLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
    lambda loader, node: dict(loader.construct_sequence(node.value[0], deep=True)),
)


@dataclass
class Run:
    """
    One training run.

    :param path: its folder
    :param label: its group: the folders between the root and the algorithm's folder (``sb3-omnet sweep``'s
        label), or the algorithm's name when there are none
    :param algo: the algorithm (the folder's name under the label)
    :param env: the env id
    :param seed: the run's seed (from rl_zoo3's ``args.yml``), ``-1`` when unknown
    :param timesteps: env steps of its evaluations, shape (n_evals,)
    :param returns: each evaluation's episode returns, shape (n_evals, n_episodes)
    :param value_bias: the arrays of its value-bias measurements, for a run that holds them in memory (one rebuilt
        from a summary); ``None``: its folder's ``value_bias.npz``, if any (:func:`load_value_bias`)
    :param flops_vs_redq: its FLOPs per iteration relative to REDQ's on its env, for a run rebuilt from a summary of
        one env that counted them (to 0.01); ``None``: counted from its saved model, if any
    """

    path: Path
    label: str
    algo: str
    env: str
    seed: int
    timesteps: np.ndarray = field(repr=False)
    returns: np.ndarray = field(repr=False)
    value_bias: dict[str, np.ndarray] | None = field(default=None, repr=False)
    flops_vs_redq: float | None = None

    @property
    def mean_returns(self) -> np.ndarray:
        """:return: the mean return of each evaluation"""
        return self.returns.mean(axis=1)


def load_value_bias(run: Run) -> dict[str, np.ndarray] | None:
    """:return: the run's value-bias arrays (``timesteps``, ``normalized_mean``, ...), or ``None`` when it measured none"""
    if run.value_bias is not None:
        return run.value_bias
    path = run.path / VALUE_BIAS_FILE
    if not path.is_file():
        return None
    with np.load(path) as data:
        return {key: np.asarray(data[key]) for key in data.files}


def _args(run: Path, env: str) -> dict:
    args = run / env / "args.yml"
    if not args.is_file():
        return {}
    with open(args) as file:
        data = yaml.load(file, Loader=_ArgsLoader)
    return data if isinstance(data, dict) else {}


def _seed(run: Path, env: str) -> int:
    seed = _args(run, env).get("seed")
    return -1 if seed is None else int(seed)


def _evaluations(path: Path) -> tuple[np.ndarray, np.ndarray] | None:
    with np.load(path) as data:
        timesteps, returns = np.asarray(data["timesteps"]), np.asarray(data["results"], dtype=np.float64)
    if len(timesteps) == 0:
        return None
    final = final_attempt(timesteps)
    return timesteps[final], returns[final].reshape(len(final), -1)


def is_run_folder(folder: str | Path) -> bool:
    """:return: whether ``folder`` is one run as ``sb3-omnet train --run-folder`` writes it"""
    folder = Path(folder)
    return (folder / "evaluations.npz").is_file() and any(folder.glob("*/args.yml"))


def read_run_folder(folder: str | Path) -> Run:
    """
    :param folder: one run as ``sb3-omnet train --run-folder`` writes it: ``evaluations.npz``, ``<env>/args.yml``
    :return: the run; its label is the folder's name without a final ``-s<seed>`` (``omnet-subnets2-s1``:
        ``omnet-subnets2``), its algorithm, env and seed those of its ``args.yml``
    :raises ValueError: when the folder is not such a run, or holds no evaluation
    """
    folder = Path(folder)
    if not is_run_folder(folder):
        raise ValueError(f"{folder}: not a run folder (no evaluations.npz beside <env>/args.yml)")
    env = sorted(folder.glob("*/args.yml"))[0].parent.name
    args = _args(folder, env)
    algo = str(args.get("algo", ""))
    if algo not in sb3_omnet.ALGORITHMS:
        raise ValueError(f"{folder}: its args.yml names algorithm {algo!r}, not one of {', '.join(sb3_omnet.ALGORITHMS)}")
    evaluations = _evaluations(folder / "evaluations.npz")
    if evaluations is None:
        raise ValueError(f"{folder}: no evaluation yet")
    seed = _seed(folder, env)
    label = re.sub(r"-s\d+$", "", folder.name)
    return Run(folder, label, algo, str(args.get("env", env)), seed, *evaluations)


def final_attempt(timesteps: np.ndarray) -> np.ndarray:
    """
    The evaluations of a run's final attempt. A run resumed by an earlier version of this package kept the
    evaluations its interrupted attempt made after its last checkpoint, so that ``timesteps`` steps back where the
    resumed attempt starts over; those entries, superseded by the resumed attempt's, are dropped.

    :param timesteps: env steps of the evaluations, in the order they were recorded
    :return: indices of the evaluations kept, in increasing order of their steps
    """
    kept: list[int] = []
    for i in range(len(timesteps) - 1, -1, -1):  # from the last attempt backwards
        if not kept or timesteps[i] < timesteps[kept[-1]]:
            kept.append(i)
    return np.array(kept[::-1], dtype=np.int64)


def find_runs(root: str | Path) -> list[Run]:
    """
    :param root: a folder of runs (``sb3-omnet train -f`` or a sweep folder), searched recursively
    :return: every run with evaluations under ``root``, sorted by label, env and seed
    :raises ValueError: when ``root`` holds no run
    """
    root = Path(root)
    if not root.is_dir():
        raise ValueError(f"{root}: no such folder")
    runs = []
    for evaluations in sorted(root.rglob("evaluations.npz")):
        folder = evaluations.parent
        algo = folder.parent.name
        env = folder.name.rsplit("_", 1)[0]
        if algo not in sb3_omnet.ALGORITHMS or "_" not in folder.name:
            continue  # not rl_zoo3's <algo>/<env>_<id> layout
        parts = folder.parent.parent.relative_to(root).parts if folder.parent.parent != root else ()
        read = _evaluations(evaluations)
        if read is None:
            continue
        label = "/".join(parts) if parts and parts != (".",) else algo
        runs.append(Run(folder, label, algo, env, _seed(folder, env), *read))
    if not runs:
        raise ValueError(f"{root}: no runs (no <algo>/<env>_<id>/evaluations.npz below it)")
    return sorted(runs, key=lambda r: (r.label, r.env, r.seed, str(r.path)))


def until(runs: list[Run], max_timesteps: int) -> list[Run]:
    """
    :param runs: runs
    :param max_timesteps: the last env step kept
    :return: the runs with their evaluations after ``max_timesteps`` dropped (rl_zoo3's ``--max-timesteps``), so that
        runs trained for different budgets are compared at equal env steps; runs with no evaluation left are dropped
    """
    kept = []
    for run in runs:
        keep = run.timesteps <= max_timesteps
        if keep.any():
            kept.append(replace(run, timesteps=run.timesteps[keep], returns=run.returns[keep]))
    return kept


def group_runs(runs: list[Run]) -> dict[tuple[str, str], list[Run]]:
    """:return: the runs by (label, env), in the order of ``runs``"""
    groups: dict[tuple[str, str], list[Run]] = {}
    for run in runs:
        groups.setdefault((run.label, run.env), []).append(run)
    return groups


def common_curve(runs: list[Run]) -> tuple[np.ndarray, np.ndarray]:
    """
    :param runs: runs of one configuration (seeds)
    :return: the evaluation steps every run has, and the mean returns there, shape (n_runs, n_steps)
    """
    steps = runs[0].timesteps
    for run in runs[1:]:
        steps = np.intersect1d(steps, run.timesteps)
    values = np.array([run.mean_returns[np.searchsorted(run.timesteps, steps)] for run in runs])
    return steps, values


def seed_scores(runs: list[Run], last_steps: int) -> np.ndarray:
    """:return: per run, the mean evaluation return over its evaluations in the last ``last_steps`` env steps"""
    steps, values = common_curve(runs)
    window = steps > steps.max() - last_steps
    return values[:, window].mean(axis=1)


Groups = dict[tuple[str, str], list[Run]]
#: per (label, env): the env steps every seed measured and the value bias there, (seeds, steps)
BiasCurves = dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]


def normalized_scores(groups: Groups, last_steps: int) -> dict[str, dict]:
    """
    The paper's normalized score: per (label, env) the average evaluation return over the last ``last_steps`` env
    steps, averaged over seeds, divided by the best such average among the labels on that env; then averaged over
    envs. It is defined where the best average is positive (the MuJoCo and maze returns); elsewhere it is NaN.

    :return: per label: ``raw`` and ``normalized`` per env, ``seeds`` per env, and ``mean`` (over envs)
    """
    raw = {key: float(seed_scores(runs, last_steps).mean()) for key, runs in groups.items()}
    best: dict[str, float] = {}
    for (_, env), score in raw.items():
        best[env] = max(best.get(env, -np.inf), score)
    table: dict[str, dict] = {}
    for (label, env), score in raw.items():
        entry = table.setdefault(label, {"raw": {}, "normalized": {}, "seeds": {}})
        entry["raw"][env] = score
        entry["normalized"][env] = score / best[env] if best[env] > 0 else float("nan")
        entry["seeds"][env] = len(groups[(label, env)])
    for entry in table.values():
        entry["mean"] = float(np.mean(list(entry["normalized"].values())))
    return table


def value_bias_curves(
    runs: list[Run], max_timesteps: int | None = None, key: str = "normalized_mean", min_timesteps: int | None = None
) -> BiasCurves:
    """
    :param runs: runs, those with a ``value_bias.npz`` are used
    :param max_timesteps: the last env step kept (default: all)
    :param key: the measurement: ``normalized_mean`` (Q - G over ``max(|mean G|, 10)``) or ``mean`` (Q - G)
    :param min_timesteps: the first env step kept (default: all; e.g. the first measurement after the warm-up)
    :return: per (label, env), the env steps every seed measured and the bias at them, (seeds, steps)
    """
    curves: BiasCurves = {}
    measured = {id(run): bias for run in runs if (bias := load_value_bias(run)) is not None}
    for group_key, group in group_runs([run for run in runs if id(run) in measured]).items():
        loaded = [measured[id(run)] for run in group]
        steps = loaded[0]["timesteps"]
        for data in loaded[1:]:
            steps = np.intersect1d(steps, data["timesteps"])
        if max_timesteps is not None:
            steps = steps[steps <= max_timesteps]
        if min_timesteps is not None:
            steps = steps[steps >= min_timesteps]
        if len(steps) == 0:
            continue
        # files without the key (folders rebuilt from tables that kept only the normalized bias) give NaN
        unknown = np.full(len(steps), np.nan)
        picked = [d[key][np.searchsorted(d["timesteps"], steps)] if key in d else unknown for d in loaded]
        curves[group_key] = steps, np.array(picked)
    return curves
