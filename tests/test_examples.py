"""The figure examples at their tiny scale: a real sweep, then the figure commands, checked by their numbers."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.slow  # 1-2 minutes each: a real sweep, then the figure commands

EXAMPLES = Path(__file__).parent.parent / "examples"


def _example(name: str, folder: Path) -> None:
    command = [sys.executable, str(EXAMPLES / name), "--scale", "tiny", "--folder", str(folder), "--num-cpus", "2"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]


def test_maze_exploration_example(tmp_path):
    _example("maze_exploration.py", tmp_path / "maze")
    figures = tmp_path / "maze" / "figures"
    data = json.loads((figures / "visitation.json").read_text())["visited_fraction"]
    assert set(data) == {"omnet", "omnet-dense"}
    for per_k in data.values():
        fractions = [per_k[k]["mean"] for k in ("50", "100", "200")]
        assert 0 < fractions[0] <= fractions[1] <= fractions[2] <= 200 / 900  # more steps, more cells; at most one per step
        assert per_k["200"]["seeds"] == 2
    paths = json.loads((figures / "trajectories.json").read_text())
    assert all(np.array(entry["paths"]).shape == (5, 51, 2) for entry in paths.values())
    for name in ("visitation", "success_rate", "trajectories"):
        assert (figures / f"{name}.png").is_file() and (figures / f"{name}.pdf").is_file()


def test_result_figures_example(tmp_path):
    _example("result_figures.py", tmp_path / "results")
    figures = tmp_path / "results" / "figures"
    summary = json.loads((figures / "summary.json").read_text())
    assert summary["flops_vs_redq"]["redq"] == 1.0 and summary["flops_vs_redq"]["omnet"] < 0.35
    assert len(summary["runs"]) == 6
    for name in ("learning_curves", "value_bias"):
        assert (figures / f"{name}.png").is_file() and (figures / f"{name}.pdf").is_file()
    with np.load(tmp_path / "results/omnet/omnet/Pendulum-v1_1/value_bias.npz") as bias:
        assert list(bias["timesteps"]) == [150.0, 300.0]


def test_the_quickstart_evaluates_on_a_monitored_env_without_sb3s_warning(tmp_path):
    command = [sys.executable, "-W", "always::UserWarning", str(EXAMPLES / "quickstart.py"), "--steps", "1050",
               "--learning-starts", "1000", "--logdir", str(tmp_path)]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "evaluation over 10 deterministic episodes" in result.stdout
    assert "not wrapped with a ``Monitor`` wrapper" not in result.stderr and "Monitor wrapper" not in result.stderr
