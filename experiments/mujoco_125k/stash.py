"""
Issue 73, step 3: keep what a run needs to resume in the repository without bloating it.

``stash`` copies a run's analysis files (evaluations.npz, value_bias.npz, the monitor file, rl_zoo3's config folder
with this machine's paths replaced by placeholders) to ``experiments/mujoco_125k/stash/<ENV>/<RUN>/``; for a run not
yet evaluated at 125K also its newest checkpoint's model, replacing the previous one, and the replay buffer's
transitions since the last stash as one new chunk (``sb3_omnet.common.replay_stash``: actions and episode starts,
rebuilt by re-simulation), so each transition enters git's history once. ``unstash`` puts a stash back as a run
folder that run.sh resumes from, its buffer rebuilt and checked bit for bit against the stashed checksums.

    python experiments/mujoco_125k/stash.py stash RUNS ENV omnet-s0 sac20-s0 ...
    python experiments/mujoco_125k/stash.py unstash RUNS ENV omnet-s0 sac20-s0 ...
"""

import argparse
import re
import shutil
import sys
from pathlib import Path

import numpy as np

from sb3_omnet.common.checkpoints import latest_checkpoint, replay_buffer_of
from sb3_omnet.common.replay_stash import StashError, chunks, rebuild_buffer_file, stash_buffer_file

HERE = Path(__file__).resolve().parent
STASH = HERE / "stash"
BUDGET = 125_000
ANALYSIS = ("evaluations.npz", "value_bias.npz", "0.monitor.csv")
#: an absolute path (the virtual environment, the code, the run folders) in rl_zoo3's config files
ABSOLUTE = re.compile(r"(?<![\w.])/(?:[\w.+-]+/)*[\w.+-]*")


def _steps(model: Path) -> int:
    return int(re.sub(r"^rl_model_(\d+)_steps\.zip$", r"\1", model.name))


def _seed(run: str) -> int:
    match = re.search(r"-s(\d+)$", run)
    if match is None:
        raise SystemExit(f"{run}: a run's name ends in -s<SEED>")
    return int(match[1])


def relative_config(text: str, runs: Path) -> str:
    """rl_zoo3's command.txt or args.yml with no machine path: the run folders' root as RUNS, a path into the package
    from ``sb3_omnet/`` on, any other absolute path (the virtual environment's programs) as its last part"""
    text = text.replace(str(runs.resolve()), "RUNS").replace(str(runs), "RUNS")

    def shorten(match: re.Match) -> str:
        path = match[0]
        return path[path.index("sb3_omnet/") :] if "sb3_omnet/" in path else Path(path).name

    return ABSOLUTE.sub(shorten, text)


def complete(folder: Path) -> bool:
    path = folder / "evaluations.npz"
    if not path.is_file():
        return False
    with np.load(path) as data:
        return bool(data["timesteps"].max() >= BUDGET)


def _copy_analysis(folder: Path, out: Path, env: str, runs: Path) -> None:
    for name in ANALYSIS:
        if (folder / name).is_file():
            shutil.copy2(folder / name, out / name)
    config = out / env
    if config.exists():
        shutil.rmtree(config)
    shutil.copytree(folder / env, config)
    for name in ("command.txt", "args.yml"):
        if (config / name).is_file():
            (config / name).write_text(relative_config((config / name).read_text(), runs))


def stash(runs: Path, env: str, run: str) -> str:
    folder, out = runs / env / run, STASH / env / run
    if not folder.is_dir():
        raise SystemExit(f"{folder}: no such run folder")
    out.mkdir(parents=True, exist_ok=True)
    if complete(folder):
        for old in [*out.glob("rl_model_*_steps.zip"), *out.glob("buffer")]:
            shutil.rmtree(old) if old.is_dir() else old.unlink()
        _copy_analysis(folder, out, env, runs)
        return f"{run}: complete; its analysis files -> {out}"
    model = latest_checkpoint(folder)
    if model is None:
        raise SystemExit(f"{folder}: no complete checkpoint")
    buffer = replay_buffer_of(model)
    assert buffer is not None
    chunk = stash_buffer_file(buffer, out / "buffer", env, _seed(run))
    ends = [end for _, end, _ in chunks(out / "buffer")]
    if ends[-1] != _steps(model):
        raise SystemExit(f"{buffer}: holds {ends[-1]} transitions, its model {_steps(model)} env steps")
    for old in out.glob("rl_model_*_steps.zip"):
        old.unlink()
    shutil.copy2(model, out / model.name)
    _copy_analysis(folder, out, env, runs)
    return f"{run}: {model.name}, buffer chunk {chunk.name if chunk else '(none new)'} -> {out}"


def unstash(runs: Path, env: str, run: str) -> str:
    stashed, folder = STASH / env / run, runs / env / run
    if not stashed.is_dir():
        raise SystemExit(f"{stashed}: no such stash")
    models = sorted(stashed.glob("rl_model_*_steps.zip"))
    folder.mkdir(parents=True, exist_ok=True)
    if not models:
        _copy_analysis(stashed, folder, env, runs)
        return f"{run}: complete run -> {folder}"
    model = models[-1]
    newest = latest_checkpoint(folder)
    if newest is not None and _steps(newest) >= _steps(model):
        return f"{run}: {folder} already holds {newest.name}; left alone"
    _copy_analysis(stashed, folder, env, runs)
    shutil.copy2(model, folder / model.name)
    rebuild_buffer_file(stashed / "buffer", folder / f"rl_model_replay_buffer_{_steps(model)}_steps.pkl", _steps(model))
    return f"{run}: {model.name}, its replay buffer rebuilt and checked -> {folder}"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", choices=("stash", "unstash"))
    parser.add_argument("runs", type=Path, help="the run folders' root, as given to run.sh")
    parser.add_argument("env", help="Walker2d-v4 or Ant-v4")
    parser.add_argument("run", nargs="+", help="<ALGO>-s<SEED>")
    args = parser.parse_args(argv)
    for run in args.run:
        try:
            print((stash if args.what == "stash" else unstash)(args.runs, args.env, run), flush=True)
        except StashError as error:
            sys.exit(f"{run}: {error}")


if __name__ == "__main__":
    main()
