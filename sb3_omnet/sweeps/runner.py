"""
Running a sweep's trials as Ray tasks: an embedded local Ray (one trial per free core) or an existing cluster
(``address``). Ray schedules, retries (``max_retries``) and reports; each task runs one trial in a fresh worker
process (``max_calls=1``) and writes only into that trial's run folder, so the sweep folder must be on a file
system every node sees.
"""

import os
from collections import Counter
from pathlib import Path
from typing import Any

import yaml

from sb3_omnet.sweeps.grid import GridError, Trial
from sb3_omnet.sweeps.trials import STATE_FILE, STATES, TrialFailed, read_state, run_trial, trial_state, write_state

GRID_COPY = "sweep.yml"


def grid_copies(folder: str | Path) -> list[Path]:
    """:return: the grids saved in a sweep folder: ``sweep.yml`` (the latest), then ``sweep.1.yml``, ``sweep.2.yml``, ..."""
    folder = Path(folder)
    numbered = [p for p in folder.glob("sweep.*.yml") if p.name.split(".")[1].isdigit()]
    latest = [folder / GRID_COPY] if (folder / GRID_COPY).is_file() else []
    return latest + sorted(numbered, key=lambda p: int(p.name.split(".")[1]))


def save_grid(folder: Path, grid: dict[str, Any]) -> None:
    """
    Save ``grid`` as ``<folder>/sweep.yml``. The other grids saved there before (sweeps of other grids on the same
    folder) are kept as ``sweep.<k>.yml``, so that ``sb3-omnet sweep-status`` lists the trials of all of them.
    """
    text = yaml.safe_dump({**grid, "folder": str(folder)}, sort_keys=False)
    copies = grid_copies(folder)
    earlier = [t for t in dict.fromkeys(p.read_text() for p in copies) if t != text]
    (folder / GRID_COPY).write_text(text)
    for k, earlier_text in enumerate(earlier, start=1):
        (folder / f"sweep.{k}.yml").write_text(earlier_text)
    for stale in copies[len(earlier) + 1 :]:
        stale.unlink()


def _task(trial: dict[str, Any], folder: str, threads: int, device: str) -> dict[str, Any]:
    return run_trial(Trial.from_dict(trial), folder, threads, device)


def run_sweep(
    trials: list[Trial],
    folder: str | Path,
    grid: dict[str, Any],
    address: str | None = None,
    num_cpus: int | None = None,
    cpus_per_trial: int = 1,
    gpus_per_trial: float = 0.0,
    max_retries: int = 2,
    progress: bool = True,
) -> dict[str, list[str]]:
    """
    Run every trial that is not finished; finished ones are never rerun, interrupted ones continue from their
    newest checkpoint, a trial that keeps failing is reported without stopping the others.

    :param trials: the expanded grid
    :param folder: the sweep folder
    :param grid: the grid itself, saved as ``<folder>/sweep.yml`` for ``sb3-omnet sweep-status`` (:func:`save_grid`)
    :param address: a Ray cluster's address; ``None`` starts an embedded local Ray
    :param num_cpus: CPUs of the embedded Ray (``None``: all of this machine's)
    :param cpus_per_trial: CPUs (and torch threads) per trial
    :param gpus_per_trial: GPUs per trial (> 0 trains on ``cuda``)
    :param max_retries: attempts after the first one for a trial that crashes (a worker that dies, a training that
        raises); a trial whose settings ``sb3-omnet train`` rejects is not retried
    :param progress: show a progress bar
    :return: the run folders of the trials by final state
    """
    import ray
    from tqdm.auto import tqdm

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    changed = [str(folder / t.name) for t in trials if trial_state(folder, t) == "changed"]
    if changed:
        raise GridError(f"{len(changed)} trial folder(s) hold runs with other settings, e.g. {changed[0]} (its trial.json): "
                        "give these trials another label or folder, or delete those runs")  # fmt: skip
    save_grid(folder, grid)
    todo = [t for t in trials if trial_state(folder, t) != "done"]
    if todo:
        if address is None:
            ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
        try:
            remote = ray.remote(max_calls=1)(_task).options(
                num_cpus=cpus_per_trial, num_gpus=gpus_per_trial, max_retries=max_retries, retry_exceptions=[TrialFailed]
            )
            device = "cuda" if gpus_per_trial > 0 else "cpu"
            pending = {remote.remote(t.to_dict(), str(folder.resolve()), cpus_per_trial, device): t for t in todo}
            with tqdm(total=len(trials), initial=len(trials) - len(todo), desc="trials", disable=not progress) as bar:
                while pending:
                    ready, _ = ray.wait(list(pending), num_returns=1)
                    trial = pending.pop(ready[0])
                    try:
                        ray.get(ready[0])
                    except Exception as error:  # retries exhausted: record it, let the others go on
                        state = read_state(folder / trial.name)
                        if state.get("status") != "failed":  # the worker died before it could say so
                            write_state(folder / trial.name, status="failed", error=str(error).splitlines()[0],
                                        attempts=state.get("attempts", 0), trial=trial.to_dict())  # fmt: skip
                        bar.write(f"failed: {trial.name} ({read_state(folder / trial.name).get('error')})")
                    bar.update(1)
        finally:
            ray.shutdown()
    return summarize(trials, folder)


def trials_on_disk(folder: str | Path) -> list[Trial]:
    """:return: the trials whose run folders below ``folder`` hold a ``trial.json``, whichever grid started them"""
    trials = []
    for path in sorted(Path(folder).rglob(STATE_FILE)):
        data = read_state(path.parent).get("trial")
        if isinstance(data, dict):
            try:
                trials.append(Trial.from_dict(data))
            except TypeError:  # written by another version of this package: not a trial this one can report on
                continue
    return trials


def summarize(trials: list[Trial], folder: str | Path) -> dict[str, list[str]]:
    """:return: the run folders of ``trials`` by state (done, running, interrupted, failed, pending)"""
    by_state: dict[str, list[str]] = {state: [] for state in STATES}
    for trial in trials:
        by_state[trial_state(folder, trial)].append(str(Path(folder) / trial.name))
    return by_state


def format_summary(by_state: dict[str, list[str]], verbose: bool = False) -> str:
    """:return: one line of counts, then (for failed and interrupted trials, or all with ``verbose``) their folders"""
    counts = Counter({state: len(runs) for state, runs in by_state.items()})
    lines = [", ".join(f"{counts[s]} {s}" for s in STATES) + f" (of {sum(counts.values())} trials)"]
    for state in STATES:
        if by_state[state] and (verbose or state in ("failed", "interrupted", "running")):
            lines += [f"  {state}: {run}" for run in by_state[state]]
    return "\n".join(lines)
