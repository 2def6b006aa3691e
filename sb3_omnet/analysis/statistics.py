"""
Statistics of run results with rliable (Agarwal et al., "Deep RL at the Edge of the Statistical Precipice", 2021):
stratified-bootstrap confidence intervals of the IQM, the mean and the optimality gap of the paper's normalized
scores, performance profiles, and the probability that one algorithm improves on another.

The scores are normalized per run: each seed's average evaluation return over the last ``last_steps`` env steps,
either on the paper's scale (divided by the best label's seed-averaged score on that env, as
:func:`sb3_omnet.analysis.runs.normalized_scores`, so 1 is the best label on average) or on a fixed scale per env
(:mod:`sb3_omnet.analysis.reference`).
"""

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from sb3_omnet.analysis.runs import Run, seed_scores

Groups = dict[tuple[str, str], list[Run]]
#: rliable's bootstrap resamples (its own examples use 2000 and more)
REPS = 2000


def _rliable() -> Any:
    from rliable import library, metrics  # the plots extra

    # rliable passes numpy RandomStates to arch's bootstrap, which arch 7 calls deprecated: not the user's concern
    warnings.filterwarnings("ignore", message="random_state is deprecated", category=FutureWarning)

    return library, metrics


@contextmanager
def _seeded(seed: int) -> Iterator[np.random.RandomState]:
    """
    rliable's stratified bootstrap draws its resamples from numpy's global generator (``np.random.choice``), not from
    the ``random_state`` it is given: seed the global one for the call and put the caller's state back afterwards.

    :param seed: the bootstrap's seed
    :return: a RandomState of that seed, for rliable's ``random_state``
    """
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield np.random.RandomState(seed)
    finally:
        np.random.set_state(state)


def score_matrices(
    groups: Groups, last_steps: int, scale: dict[str, tuple[float, float]]
) -> tuple[dict[str, np.ndarray], list[str]]:
    """
    :param groups: runs per (label, env)
    :param last_steps: the score's window (the paper: the last 50K env steps)
    :param scale: per env, the returns that score 0 and 1: ``(0, best)`` on the paper's scale (the best label's
        seed-averaged score), ``(random, reference)`` on a fixed one (:mod:`sb3_omnet.analysis.reference`)
    :return: per label, normalized scores of shape ``(runs, envs)`` (rliable's layout; seeds beyond the fewest any env
        has are left out, so every env has as many runs), and the envs, in column order; labels missing an env are
        left out
    """
    envs = sorted({env for _, env in groups})
    matrices: dict[str, np.ndarray] = {}
    for label in sorted({label for label, _ in groups}):
        if not all((label, env) in groups for env in envs):
            continue
        columns = [(seed_scores(groups[(label, env)], last_steps) - scale[env][0]) / (scale[env][1] - scale[env][0])
                   for env in envs]  # fmt: skip
        runs = min(len(column) for column in columns)
        matrices[label] = np.stack([column[:runs] for column in columns], axis=1)
    return matrices, envs


def aggregate_estimates(matrices: dict[str, np.ndarray], reps: int = REPS, seed: int = 0) -> dict[str, dict[str, list]]:
    """
    :return: per label, for ``iqm``, ``mean`` and ``optimality_gap`` (threshold 1): ``[point, low, high]`` with rliable's
        95 % stratified-bootstrap interval
    """
    library, metrics = _rliable()

    def aggregates(scores: np.ndarray) -> np.ndarray:
        return np.array(
            [metrics.aggregate_iqm(scores), metrics.aggregate_mean(scores), metrics.aggregate_optimality_gap(scores, 1.0)]
        )

    with _seeded(seed) as random_state:
        points, intervals = library.get_interval_estimates(matrices, aggregates, reps=reps, random_state=random_state)
    names = ("iqm", "mean", "optimality_gap")
    return {
        label: {name: [float(points[label][i]), float(intervals[label][0, i]), float(intervals[label][1, i])]
                for i, name in enumerate(names)}
        for label in matrices
    }  # fmt: skip


def improvement_probabilities(
    matrices: dict[str, np.ndarray], of: str, reps: int = REPS, seed: int = 0
) -> dict[str, list[float]]:
    """
    :param of: the label whose improvement over each other label is estimated (OMNet's)
    :return: per other label, ``[P(of > other), low, high]`` (rliable's Mann-Whitney probability, averaged over envs)
    """
    library, metrics = _rliable()
    pairs = {other: (matrices[of], matrices[other]) for other in matrices if other != of}
    if not pairs:
        return {}
    with _seeded(seed) as random_state:  # the pairs' bootstrap (StratifiedIndependentBootstrap) as well
        points, intervals = library.get_interval_estimates(
            pairs, metrics.probability_of_improvement, reps=reps, random_state=random_state
        )
    return {other: [float(np.ravel(points[other])[0]), *map(float, np.ravel(intervals[other]))] for other in pairs}


def performance_profiles(
    matrices: dict[str, np.ndarray], taus: np.ndarray, reps: int = REPS, seed: int = 0
) -> dict[str, np.ndarray]:
    """
    :return: per label, rliable's score distribution (the fraction of runs, over all envs, with a normalized score above
        each tau) and its interval: shape ``(3, len(taus))``
    """
    library, _ = _rliable()

    def profile(scores: np.ndarray) -> np.ndarray:
        return (scores.reshape(-1, 1) > np.asarray(taus).reshape(1, -1)).mean(axis=0)

    with _seeded(seed) as random_state:
        points, intervals = library.get_interval_estimates(matrices, profile, reps=reps, random_state=random_state)
    return {label: np.vstack([points[label], intervals[label]]) for label in matrices}


def curve_interval(values: np.ndarray, reps: int = REPS, level: float = 0.95, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """
    rliable's bootstrap interval of the mean over seeds at each point of a learning curve.

    :param values: shape ``(seeds, points)``
    :return: lower and upper bounds, shape ``(points,)``
    """
    library, _ = _rliable()
    with _seeded(seed) as random_state:
        (_, intervals) = library.get_interval_estimates(
            {"curve": values[:, None, :]}, lambda s: s.mean(axis=(0, 1)), reps=reps, confidence_interval_size=level,
            random_state=random_state,
        )  # fmt: skip
    return intervals["curve"][0], intervals["curve"][1]


def statistics_markdown(aggregates: dict[str, dict[str, list]], improvements: dict[str, list[float]], of: str | None,
                        envs: list[str], runs: dict[str, int], scale: str = "the paper's scale") -> str:  # fmt: skip
    """
    :param scale: what 0 and 1 are, in words
    :return: the rliable tables as markdown
    """
    counts = ", ".join(f"{label} {n}" for label, n in runs.items())
    lines = [f"rliable on the normalized scores, {scale} ({', '.join(envs)}; runs per env: {counts}): "
             f"point estimate [95% stratified-bootstrap CI, {REPS} resamples].", "",
             "| label | IQM | mean | optimality gap |", "|---|---|---|---|"]  # fmt: skip
    for label, entry in sorted(aggregates.items(), key=lambda item: -item[1]["iqm"][0]):
        cells = [f"{p:.3f} [{lo:.3f}, {hi:.3f}]" for p, lo, hi in (entry[k] for k in ("iqm", "mean", "optimality_gap"))]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    if improvements and of is not None:
        lines += ["", "| probability of improvement | estimate [95% CI] |", "|---|---|"]
        lines += [f"| P({of} > {other}) | {p:.3f} [{lo:.3f}, {hi:.3f}] |" for other, (p, lo, hi) in improvements.items()]
    return "\n".join(lines)


def value_bias_matrices(curves: dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]) -> dict[str, np.ndarray]:
    """
    The value-bias score of each run, in rliable's layout, for :func:`improvement_probabilities`: minus the mean
    absolute normalized bias over the run's value-bias checkpoints (higher is a smaller bias, so ``P(A > B)`` is the
    probability that A's critic is nearer the return than B's).

    :param curves: per (label, env), the checkpoints' env steps and the normalized bias at them, (seeds, steps)
        (:func:`sb3_omnet.analysis.runs.value_bias_curves`)
    :return: per label, shape ``(runs, envs)`` over the envs every label measured (seeds beyond the fewest any env
        has are left out, as in :func:`score_matrices`); labels missing one of those envs are left out
    """
    envs = sorted({env for _, env in curves})
    matrices = {}
    for label in sorted({label for label, _ in curves}):
        if not all((label, env) in curves for env in envs):
            continue
        columns = [-np.nanmean(np.abs(curves[(label, env)][1]), axis=1) for env in envs]
        runs = min(len(column) for column in columns)
        matrices[label] = np.stack([column[:runs] for column in columns], axis=1)
    return matrices


def value_bias_markdown(
    improvements: dict[str, list[float]], of: str, runs: dict[str, int], first_step: int | None = None
) -> str:
    """
    :param first_step: the first env step the scores read (``plot --bias-from``), named in the text
    :return: the probabilities that ``of``'s value bias is smaller than each other label's, as markdown
    """
    counts = ", ".join(f"{label} {n}" for label, n in runs.items())
    checkpoints = "value-bias checkpoints" + ("" if first_step is None else f" from env step {first_step} on")
    lines = [f"Probability that {of}'s critic is nearer the return: P(|bias {of}| < |bias X|), each run scored by its mean "
             f"|normalized bias| over its {checkpoints} (runs per env: {counts}; 95% stratified-bootstrap CI, "
             f"{REPS} resamples).", "", "| probability | estimate [95% CI] |", "|---|---|"]  # fmt: skip
    lines += [f"| P(\\|bias {of}\\| < \\|bias {other}\\|) | {p:.3f} [{lo:.3f}, {hi:.3f}] |"
              for other, (p, lo, hi) in improvements.items()]  # fmt: skip
    return "\n".join(lines)
