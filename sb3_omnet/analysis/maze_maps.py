"""
The maze's exploration figures (the paper's Figures 5-7): visitation maps of the first K env steps after the
warm-up, averaged over seeds, with the fraction of cells visited; success rates over env steps; and per-subnet
trajectory maps of saved checkpoints.
"""

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import torch as th

from sb3_omnet.analysis.figures import Groups, plt, save_figure
from sb3_omnet.analysis.runs import common_curve
from sb3_omnet.analysis.statistics import curve_interval
from sb3_omnet.analysis.visitation import load_positions, visitation_counts, visited_fraction
from sb3_omnet.envs.maze import GOAL, GOAL_RADIUS, GOAL_REWARD, START, WALLS


def draw_maze(ax: plt.Axes) -> None:
    """The maze's walls, start and goal on ``ax`` (unit square)."""
    for (x1, y1), (x2, y2) in WALLS:
        ax.plot([x1, x2], [y1, y2], color="black", linewidth=2)
    ax.add_patch(plt.Circle(GOAL, GOAL_RADIUS, color="tab:orange", alpha=0.5))
    ax.plot(*START, marker="o", color="tab:red", markersize=5)
    ax.set(xlim=(-0.02, 1.02), ylim=(-0.02, 1.02), aspect="equal", xticks=[], yticks=[])


def visitation(groups: Groups, steps: list[int], bins: int = 30) -> dict[str, dict[int, dict[str, Any]]]:
    """
    :param groups: maze runs by (label, env); each run folder holds ``positions.npz`` (``PositionRecorder``)
    :param steps: the K's: env steps after the warm-up
    :param bins: cells per side of the grid
    :return: per label and K: ``map`` (mean over seeds of each seed's visit frequencies, (bins, bins)),
        ``fractions`` (visited-cell fraction per seed), ``mean`` and ``std`` of them, ``seeds``
    """
    result: dict[str, dict[int, dict[str, Any]]] = {}
    for (label, _), runs in groups.items():
        for k in steps:
            counts = [visitation_counts(load_positions(run.path, k), bins) for run in runs]
            fractions = [visited_fraction(c) for c in counts]
            result.setdefault(label, {})[k] = {
                "map": np.mean([c / c.sum() for c in counts], axis=0),
                "fractions": fractions,
                "mean": float(np.mean(fractions)),
                "std": float(np.std(fractions)),
                "seeds": len(runs),
            }
    return result


def plot_visitation(maps: dict[str, dict[int, dict[str, Any]]], out: str | Path) -> list[Path]:
    """One row per label, one column per K: the seed-averaged visit frequency, log-scaled, with the fraction of
    visited cells in each title."""
    labels = list(maps)
    steps = list(next(iter(maps.values())))
    fig, axes = plt.subplots(len(labels), len(steps), figsize=(3.9 * len(steps), 3.3 * len(labels)), squeeze=False)
    top = max(float(m["map"].max()) for per_label in maps.values() for m in per_label.values())
    for row, label in enumerate(labels):
        for column, k in enumerate(steps):
            ax, entry = axes[row, column], maps[label][k]
            shown = np.ma.masked_equal(entry["map"].T, 0.0)
            image = ax.imshow(shown, origin="lower", extent=(0, 1, 0, 1), cmap="viridis",
                              norm=_log_norm(top))  # fmt: skip
            draw_maze(ax)
            ax.set_title(f"{label} ({entry['seeds']} seeds), first {k} steps\n"
                         f"cells visited: {entry['mean']:.1%} ± {entry['std']:.1%}", fontsize=8)  # fmt: skip
    fig.colorbar(image, ax=axes, shrink=0.7, label="visit frequency (mean over seeds)")
    return save_figure(fig, out, "visitation")


def _log_norm(top: float) -> Any:
    from matplotlib.colors import LogNorm

    return LogNorm(vmin=max(top * 1e-3, 1e-6), vmax=top)


def success_rates(groups: Groups) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """:return: per label, the evaluation steps and each seed's success rate there (an episode succeeds when it
    reaches the goal: return >= the goal reward)"""
    rates = {}
    for (label, _), runs in groups.items():
        steps = common_curve(runs)[0]
        per_seed = [(run.returns[np.searchsorted(run.timesteps, steps)] >= GOAL_REWARD).mean(axis=1) for run in runs]
        rates[label] = (steps, np.array(per_seed))
    return rates


def plot_success(rates: dict[str, tuple[np.ndarray, np.ndarray]], out: str | Path) -> list[Path]:
    """Success rate over env steps per label, mean across seeds with a bootstrap CI band."""
    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    for label, (steps, values) in rates.items():
        line = ax.plot(steps, values.mean(axis=0), marker="o", markersize=3, label=f"{label} ({len(values)} seeds)")[0]
        if len(values) > 1:
            low, high = curve_interval(values)
            ax.fill_between(steps, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set(xlabel="env steps", ylabel="success rate (deterministic evaluation)", ylim=(-0.05, 1.05))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, out, "success_rate")


def checkpoints_of(run: str | Path) -> list[Path]:
    """:return: the run's checkpoints (``rl_model_<N>_steps.zip``) by env step, then its final model if present"""
    run = Path(run)
    found = sorted(run.glob("rl_model_*_steps.zip"), key=lambda p: int(re.findall(r"_(\d+)_steps", p.name)[0]))
    final = [p for p in run.glob("*.zip") if not p.name.startswith(("rl_model_", "best_model"))]
    return found + final


@th.no_grad()
def subnet_paths(model: Any, max_steps: int = 50) -> np.ndarray:
    """
    Roll out each actor subnet deterministically (its mean action) from the maze's start.

    :param model: an ``OMNetSAC`` (or any algorithm of this package) trained on ``PointMaze2D-v0``
    :param max_steps: the episode limit
    :return: positions, shape (subnets, max_steps + 1, 2); a path that reaches the goal repeats its last point
    """
    import gymnasium as gym

    actor = model.actor
    n_paths = actor.n_members if actor.has_subnets else 1
    envs = [gym.make("PointMaze2D-v0").unwrapped for _ in range(n_paths)]
    positions = np.array([env.reset(seed=0)[0] for env in envs], dtype=np.float32)
    paths, done = [positions.copy()], np.zeros(n_paths, dtype=bool)
    members = th.arange(n_paths, device=model.device) if actor.has_subnets else None
    for _ in range(max_steps):
        obs = th.as_tensor(positions, device=model.device)
        mean, _, _ = actor.dist_params(obs, members)  # (1, K, action_dim): subnet k acts on env k
        actions = th.tanh(mean[0]).cpu().numpy()
        for k, env in enumerate(envs):
            if not done[k]:
                positions[k], _, terminated, _, _ = env.step(model.policy.unscale_action(actions[k]))
                done[k] = terminated
        paths.append(positions.copy())
    return np.stack(paths, axis=1)


def plot_trajectories(panels: list[tuple[str, np.ndarray]], out: str | Path) -> list[Path]:
    """One maze per checkpoint, each subnet's deterministic path in its own colour."""
    fig, axes = plt.subplots(1, len(panels), figsize=(3.1 * len(panels), 3.3), squeeze=False)
    for ax, (title, paths) in zip(axes[0], panels):
        draw_maze(ax)
        for k, path in enumerate(paths):
            ax.plot(path[:, 0], path[:, 1], marker=".", markersize=3, linewidth=1.2, color=f"C{k}", label=f"subnet {k}")
        ax.set_title(title, fontsize=8)
    axes[0][0].legend(fontsize=6, loc="lower left")
    return save_figure(fig, out, "trajectories")


def coverage_improvements(fractions: dict[str, dict[str, list[float]]], of: str) -> dict[str, dict[str, list[float]]]:
    """
    The probability that a run of ``of`` visits more of the maze than a run of each other label (rliable's
    probability of improvement over seeds, one task), per K.

    :param fractions: per label, per K (as a string), the visited fraction of each seed
    :return: per K, per other label, ``[P(of > other), low, high]`` with the 95% stratified-bootstrap interval
    """
    from sb3_omnet.analysis.statistics import improvement_probabilities

    found = {}
    for k in fractions[of]:
        matrices = {label: np.array(per_k[k], dtype=float)[:, None] for label, per_k in fractions.items()}  # (seeds, 1 task)
        found[k] = improvement_probabilities(matrices, of)
    return found


def coverage_markdown(found: dict[str, dict[str, list[float]]], of: str) -> str:
    """:return: :func:`coverage_improvements` as a markdown table"""
    others = sorted({other for per_k in found.values() for other in per_k})
    lines = ["| probability of improvement | " + " | ".join(f"K = {k}" for k in found) + " |", "|---|" + "---|" * len(found)]
    for other in others:
        cells = [f"{p:.3f} [{lo:.3f}, {hi:.3f}]" for p, lo, hi in (per_k[other] for per_k in found.values())]
        lines.append(f"| P({of} visits more than {other}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def coverage_summary(visitation_json: str | Path, of: str) -> str:
    """
    :func:`coverage_markdown` of a ``visitation.json`` that ``sb3-omnet maze-visitation`` wrote, for runs whose
    position files are gone.
    """
    data = json.loads(Path(visitation_json).read_text())["visited_fraction"]
    fractions = {label: {k: entry["fractions"] for k, entry in per_k.items()} for label, per_k in data.items()}
    if of not in fractions:
        raise ValueError(f"{visitation_json}: no label {of!r}; its labels are {', '.join(fractions)}")
    return coverage_markdown(coverage_improvements(fractions, of), of)
