"""An env without a preset of its own says so, naming the env and the algorithm, wherever the fallback happens."""

import argparse
import runpy
import sys
import warnings
from pathlib import Path

import pytest

from sb3_omnet.presets import PresetFallbackWarning, has_preset, paper_hyperparams
from sb3_omnet.sweeps.grid import _hyperparams
from sb3_omnet.zoo import scripts as zoo_commands

QUICKSTART = Path(__file__).parent.parent / "examples" / "quickstart.py"


def test_the_python_api_warns_where_default_stands_in():
    match = r"droq has no preset for 'MountainCarContinuous-v0' in droq.yml: using its 'default'"
    with pytest.warns(PresetFallbackWarning, match=match):
        kwargs = paper_hyperparams("droq", "MountainCarContinuous-v0")
    assert kwargs["gradient_steps"] == 20  # the default entry still serves
    with warnings.catch_warnings():
        warnings.simplefilter("error", PresetFallbackWarning)
        assert paper_hyperparams("omnet", "Hopper-v4")["target_entropy"] == -1.0  # a preset of its own: silent


def test_the_command_line_says_it_in_one_line(capsys):
    args = argparse.Namespace(conf_file=None, algo="redq", env="MountainCarContinuous-v0", hyperparams=None)
    zoo_commands.check_hyperparameters(args)
    err = capsys.readouterr().err
    assert "sb3-omnet train: redq has no preset for 'MountainCarContinuous-v0' in " in err and "redq.yml" in err
    zoo_commands.check_hyperparameters(argparse.Namespace(conf_file=None, algo="redq", env="Hopper-v4", hyperparams=None))
    assert capsys.readouterr().err == ""


def test_the_sweep_grid_warns_where_it_merges_into_the_default_entry():
    with pytest.warns(PresetFallbackWarning, match=r"omnet has no preset for 'MountainCarContinuous-v0'"):
        params = _hyperparams("omnet", "MountainCarContinuous-v0", {"policy_kwargs.subnets": 2})
    assert any(p.startswith("policy_kwargs:") and "'subnets': 2" in p for p in params)


def test_quickstart_trains_a_preset_env_with_its_preset(monkeypatch, tmp_path, capsys):
    assert has_preset("omnet", "Hopper-v4") and not has_preset("omnet", "MountainCarContinuous-v0")
    argv = ["quickstart.py", "--env", "Hopper-v4", "--steps", "40", "--learning-starts", "20", "--logdir", str(tmp_path)]
    monkeypatch.setattr(sys, "argv", argv)
    runpy.run_path(str(QUICKSTART), run_name="__main__")
    out = capsys.readouterr().out
    assert "Hopper-v4: the preset of sb3_omnet/hyperparams/omnet.yml" in out and "'target_entropy': -1.0" in out
    from sb3_omnet import OMNetSAC

    model = OMNetSAC.load(tmp_path / "omnet_Hopper-v4.zip")
    assert model.target_entropy == -1.0 and model.learning_starts == 20 and model.gradient_steps == 20
