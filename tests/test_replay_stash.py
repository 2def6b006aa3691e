"""sb3_omnet.common.replay_stash and experiments/mujoco_125k/stash.py: a replay buffer stashed as chunks of actions is
rebuilt bit for bit by re-simulation, across a resume that did not fall on an episode boundary; a stashed run resumes
exactly as the run it was taken from; a stash that is not the buffer's, or whose rebuild differs, says so."""

import pickle
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch as th

from sb3_omnet import OMNetSAC
from sb3_omnet.common.replay_stash import ARRAYS, StashError, append_chunk, chunks, rebuild_buffer
from tests.conftest import load_script
from tests.test_cli import TINY, cli

SCRIPT = Path(__file__).resolve().parents[1] / "experiments" / "mujoco_125k" / "stash.py"
ENV = "Hopper-v4"


def train(runs: Path, n: int) -> None:
    folder = runs / ENV / "omnet-s3"
    resume = ["--resume", str(folder)] if list(folder.glob("rl_model_*_steps.zip")) else []
    cli("train", "--algo", "omnet", "--env", ENV, "-n", str(n), "--seed", "3", "--eval-freq", "150", "--eval-episodes", "1",
        "--save-freq", "150", "--run-folder", str(folder), *resume, *TINY, cwd=runs)  # fmt: skip


def buffer_at(runs: Path, steps: int):
    with open(runs / ENV / "omnet-s3" / f"rl_model_replay_buffer_{steps}_steps.pkl", "rb") as file:
        return pickle.load(file)


@pytest.fixture(scope="module")
def stashed(tmp_path_factory):
    """A run to 300 env steps, stashed; then resumed to 450 (in place) and stashed again."""
    runs = tmp_path_factory.mktemp("runs")
    driver = load_script(SCRIPT, "mujoco_125k_stash")
    driver.STASH = runs / "stash"
    train(runs, 300)
    at_300 = buffer_at(runs, 300)
    first = driver.stash(runs, ENV, "omnet-s3")
    shutil.copytree(driver.STASH, runs / "stash_at_300")
    train(runs, 450)
    second = driver.stash(runs, ENV, "omnet-s3")
    return runs, driver, at_300, buffer_at(runs, 450), (first, second)


def test_each_stash_adds_one_chunk_of_the_new_transitions_only(stashed):
    _, driver, _, _, messages = stashed
    folder = driver.STASH / ENV / "omnet-s3"
    assert [(start, end) for start, end, _ in chunks(folder / "buffer")] == [(0, 300), (300, 450)]
    assert [p.name for p in folder.glob("rl_model_*_steps.zip")] == ["rl_model_450_steps.zip"]
    assert "chunk_0000300_0000450.npz" in messages[1]
    with np.load(folder / "buffer" / "chunk_0000300_0000450.npz") as chunk:
        assert chunk["actions"].shape == (150, 3) and "observations" not in chunk


def test_the_rebuilt_buffer_is_the_saved_one_bit_for_bit(stashed):
    _, driver, at_300, at_450, _ = stashed
    folder = driver.STASH / ENV / "omnet-s3" / "buffer"
    assert not at_450.dones[300 - 1, 0]  # the resume at 300 restarted an episode: a jump the rebuild must find
    for upto, saved in ((300, at_300), (450, at_450)):
        rebuilt = rebuild_buffer(folder, upto)
        assert rebuilt.pos == saved.pos == upto
        for name in ARRAYS:
            assert np.array_equal(getattr(rebuilt, name), getattr(saved, name)), name


def test_stashed_config_files_name_no_machine_path(stashed):
    runs, driver, _, _, _ = stashed
    config = driver.STASH / ENV / "omnet-s3" / ENV
    text = (config / "command.txt").read_text() + (config / "args.yml").read_text()
    assert str(runs) not in text and "RUNS/Hopper-v4/omnet-s3" in text and "sb3_omnet/hyperparams/omnet.yml" in text


def test_a_run_resumed_from_its_unstashed_copy_ends_as_the_original(stashed, tmp_path):
    runs, driver, _, _, _ = stashed
    driver.STASH = runs / "stash_at_300"  # the stash as it was at 300, on a machine without the run folder
    try:
        assert "rebuilt and checked" in driver.unstash(tmp_path, ENV, "omnet-s3")
    finally:
        driver.STASH = runs / "stash"
    train(tmp_path, 450)
    original = OMNetSAC.load(runs / ENV / "omnet-s3" / "rl_model_450_steps.zip").policy.state_dict()
    resumed = OMNetSAC.load(tmp_path / ENV / "omnet-s3" / "rl_model_450_steps.zip").policy.state_dict()
    for key, value in original.items():
        assert th.equal(value, resumed[key]), key
    evaluations = [np.load(folder / ENV / "omnet-s3" / "evaluations.npz")["results"] for folder in (runs, tmp_path)]
    assert np.array_equal(*evaluations)


def test_a_chunk_whose_rebuild_differs_is_named(stashed, tmp_path):
    _, driver, _, _, _ = stashed
    folder = tmp_path / "buffer"
    shutil.copytree(driver.STASH / ENV / "omnet-s3" / "buffer", folder)
    path = folder / "chunk_0000300_0000450.npz"
    with np.load(path) as chunk:
        arrays = dict(chunk)
    arrays["actions"] = arrays["actions"].copy()
    arrays["actions"][10, 0] = np.nextafter(arrays["actions"][10, 0], np.float32(2))  # one action, one ulp off
    np.savez_compressed(path, **arrays)
    with pytest.raises(StashError, match=r"chunk_0000300_0000450.npz: the rebuilt .*actions.* differ"):
        rebuild_buffer(folder)


def test_a_stash_of_another_run_is_refused(stashed):
    _, driver, at_300, _, _ = stashed
    other = pickle.loads(pickle.dumps(at_300))
    other.rewards[5, 0] += 1.0
    with pytest.raises(StashError, match="not this buffer's"):
        append_chunk(other, driver.STASH / ENV / "omnet-s3" / "buffer", ENV, 3)
    with pytest.raises(StashError, match="a stash of"):
        append_chunk(at_300, driver.STASH / ENV / "omnet-s3" / "buffer", ENV, 4)
