"""
One sweep trial on disk: its state (``trial.json`` in the run folder) and running it as ``sb3-omnet train`` does,
fresh, continued from its newest checkpoint, or not at all when it is finished.
"""

import contextlib
import json
import os
import shutil
import socket
import time
import traceback
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout

from sb3_omnet.common.checkpoints import atomic_write, latest_checkpoint
from sb3_omnet.sweeps.grid import Trial

STATE_FILE = "trial.json"
LOG_FILE = "train.log"
LOCK_FILE = "trial.lock"
STATES = ("done", "running", "interrupted", "failed", "pending", "changed")


class TrialFailed(RuntimeError):
    """A trial's training crashed (worth retrying: it continues from its checkpoint); the message names its log."""


class TrialRejected(RuntimeError):
    """A trial whose settings ``sb3-omnet train`` rejected (exit code 2): retrying cannot help."""


def read_state(run: Path) -> dict[str, Any]:
    """:return: the trial's saved state (``{}`` when it never started)"""
    try:
        with open(run / STATE_FILE) as file:
            return json.load(file)
    except (FileNotFoundError, json.JSONDecodeError):
        return {}


def write_state(run: Path, **state: Any) -> None:
    run.mkdir(parents=True, exist_ok=True)
    text = json.dumps(state, indent=1)

    def write(tmp: str) -> None:
        Path(tmp).write_text(text)

    atomic_write(write, run / STATE_FILE)


def _alive(pid: int) -> bool:
    if pid <= 0:  # os.kill(0, ...) would signal our own process group
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a killed process its parent has not reaped yet (a zombie) still answers signal 0 but runs nothing
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):  # no procfs (macOS) or the process just ended
        return True


@contextlib.contextmanager
def trial_lock(run: Path) -> Iterator[bool]:
    """
    Hold an exclusive lock on ``<run>/trial.lock`` while a trial runs, so that two sweeps on one folder never train
    the same trial at once. The lock is an OS file lock (``filelock``): the kernel releases it when its process
    dies, so a crashed process or host leaves no stale lock behind (the file itself stays, unlocked).

    :return: (as context) whether this process holds the lock
    """
    run.mkdir(parents=True, exist_ok=True)
    lock = FileLock(run / LOCK_FILE, timeout=0)
    try:
        lock.acquire()
    except Timeout:
        yield False
        return
    try:
        yield True
    finally:
        lock.release()


def trial_state(folder: str | Path, trial: Trial) -> str:
    """
    :return: ``"done"`` (finished: state file and final model present), ``"running"``, ``"interrupted"`` (it
        started here and its process is gone), ``"failed"`` (its last attempt raised), ``"pending"``, or
        ``"changed"`` (its folder holds a run of other settings, which a sweep never overwrites)
    """
    run = Path(folder) / trial.name
    state = read_state(run)
    status = state.get("status", "pending")
    if "trial" in state and state["trial"] != json.loads(json.dumps(trial.to_dict())):
        return "changed"  # its folder holds a run of other settings
    if status == "done":
        return "done" if (run / f"{trial.env}.zip").is_file() else "interrupted"
    if status == "running" and state.get("host") == socket.gethostname() and not _alive(int(state.get("pid", 0))):
        return "interrupted"
    return status if status in STATES else "pending"


def run_trial(trial: Trial, folder: str | Path, threads: int = 1, device: str = "auto") -> dict[str, Any]:
    """
    Run ``trial`` in this process, as ``sb3-omnet train`` would, with its output in ``<run>/train.log``: nothing
    when it is done or another process holds its lock, from its newest complete checkpoint when one exists, else
    from scratch.

    :param trial: the trial
    :param folder: the sweep folder
    :param threads: torch threads
    :param device: torch device of the training
    :return: the trial's final state
    :raises TrialFailed: when the training raises or exits with an error
    :raises TrialRejected: when ``sb3-omnet train`` rejects the trial's settings
    """
    run = Path(folder) / trial.name
    with trial_lock(run) as held:
        if not held:
            return {"status": "running", "elsewhere": True, "trial": trial.to_dict()}
        return _run_locked(trial, Path(folder), run, threads, device)


def _run_locked(trial: Trial, folder: Path, run: Path, threads: int, device: str) -> dict[str, Any]:
    from sb3_omnet.zoo.scripts import train

    if trial_state(folder, trial) == "done":
        return read_state(run)
    argv = [*trial.train_argv(folder), "--num-threads", str(threads), "--device", device]
    attempts = int(read_state(run).get("attempts", 0)) + 1
    checkpoint = latest_checkpoint(run) if run.is_dir() else None
    if checkpoint is not None:
        argv += ["--resume", str(run)]
    elif run.is_dir():  # an attempt that stopped before its first checkpoint: start over, keep its log and state
        for path in run.iterdir():
            if path.name not in (LOG_FILE, STATE_FILE, LOCK_FILE):
                shutil.rmtree(path) if path.is_dir() else path.unlink()
    started = time.time()
    write_state(run, status="running", host=socket.gethostname(), pid=os.getpid(), attempts=attempts, started=started,
                resumed_from=str(checkpoint) if checkpoint else None, trial=trial.to_dict())  # fmt: skip
    code: Any = 0
    with open(run / LOG_FILE, "a") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        print(f"=== attempt {attempts}: sb3-omnet train {' '.join(argv)}", flush=True)
        try:
            train(argv)
        except SystemExit as error:
            code = error.code
        except BaseException:
            traceback.print_exc()
            code = "exception"
    final = run / f"{trial.env}.zip"
    if code not in (0, None) or not final.is_file():
        reason = f"exit {code}" if code not in (0, None) else "no final model written"
        write_state(run, status="failed", host=socket.gethostname(), pid=os.getpid(), attempts=attempts,
                    error=reason, trial=trial.to_dict())  # fmt: skip
        if code == 2:
            raise TrialRejected(f"trial {trial.name}: its settings were rejected (exit 2); see {run / LOG_FILE}")
        raise TrialFailed(f"trial {trial.name} failed ({reason}); see {run / LOG_FILE}")
    state = {"status": "done", "attempts": attempts, "wall_s": round(time.time() - started, 1), "trial": trial.to_dict()}
    write_state(run, **state)
    return state
