"""Smoke test of the training-step benchmark (no timing assertions)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_benchmark_writes_its_table_and_json(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "benchmarks.train_step", "--envs", "Pendulum-v1", "--repeats", "1", "--gradient-steps", "2",
         "--env-steps", "2", "--fill", "300", "--no-sbx", "--net-arch", "64", "64", "--out", str(tmp_path)],
        cwd=ROOT, check=True, capture_output=True, timeout=600,
    )  # fmt: skip  (every row, small networks; memory, a process per row, is the next test's, on three rows)
    record = json.loads((tmp_path / "train_step_Pendulum-v1_2x64.json").read_text())
    results = record["results"]
    assert set(results) >= {"sb3 SAC(gradient_steps=20)", "sac20", "redq", "omnet", "crossq", "tqc"}
    assert results["sb3 SAC(gradient_steps=20)"]["vs_sb3_sac"] == 1.0 and results["redq"]["flops_vs_redq"] == 1.0
    # one critic subnet trained per step: far fewer FLOPs than REDQ's ten critics
    assert results["omnet"]["flops_vs_redq"] < 0.35 and results["omnet"]["mflops_per_gradient_step"] > 0
    assert results["redq"]["env_step_time_vs_redq"] == 1.0
    assert all(row["env_steps_per_second"] > 0 for row in results.values())
    text = (tmp_path / "train_step_Pendulum-v1_2x64.md").read_text()
    assert "| omnet |" in text
    # the machine is named: the CPU model and its vector extension, in the header and the JSON
    hardware = record["hardware"]
    assert hardware["cpu"] and hardware["vector_extension"] and hardware["gpu"] is None
    assert f"on {hardware['cpu']} ({hardware['vector_extension']})" in text.splitlines()[0]


def test_benchmark_profiles_one_row(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "benchmarks.train_step", "--envs", "Pendulum-v1", "--gradient-steps", "2", "--fill", "300",
         "--profile", "omnet", "--out", str(tmp_path)],
        cwd=ROOT, check=True, capture_output=True, timeout=600,
    )  # fmt: skip
    text = (tmp_path / "profile_omnet_Pendulum-v1.txt").read_text()
    assert "Self CPU" in text and "aten::addmm" in text


def test_benchmark_with_other_networks_a_subset_of_rows_and_one_thread(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "benchmarks.train_step", "--envs", "Pendulum-v1", "--repeats", "1", "--gradient-steps", "2",
         "--env-steps", "2", "--fill", "300", "--rows", "omnet", "--net-arch", "32", "32", "--batch-size", "64",
         "--threads", "1", "--memory", "--out", str(tmp_path)],
        cwd=ROOT, check=True, capture_output=True, timeout=600,
    )  # fmt: skip
    name = "train_step_Pendulum-v1_2x32_batch64_threads1"
    record = json.loads((tmp_path / f"{name}.json").read_text())
    # the reference and REDQ rows stay, as every ratio needs them
    assert set(record["results"]) == {"sb3 SAC(gradient_steps=20)", "redq", "omnet"}
    assert record["net_arch"] == [32, 32] and record["batch_size"] == 64
    text = (tmp_path / f"{name}.md").read_text()
    assert "1 torch threads" in text and "batch 64, 2x32 networks" in text
    # 2 x 32 networks hold far fewer weights than the default 2 x 256 ones
    assert record["results"]["omnet"]["model_tensors_mb"] < 0.5
    for row in record["results"].values():
        assert row["model_tensors_mb"] > 0
        # measured on Linux (a float, never negative), None where /proc is missing
        peak = row["train_peak_mb"]
        assert (isinstance(peak, float) and peak >= 0) if Path("/proc/self/clear_refs").exists() else peak is None
    # one critic network, however many subnets: less tensor memory than REDQ's ten critics
    assert record["results"]["omnet"]["model_tensors_mb"] < record["results"]["redq"]["model_tensors_mb"]


def test_benchmark_names_an_unknown_row(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "benchmarks.train_step", "--envs", "Pendulum-v1", "--rows", "omnett", "--out", str(tmp_path)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert result.returncode == 2 and "unknown 'omnett'" in result.stderr


def test_phase_shares_of_known_ranges():
    from benchmarks.phases import OTHER, TRAIN, phase_shares
    from sb3_omnet.core.profiling import CRITIC_BACKWARD, TD_TARGET

    ranges = [(TRAIN, 60.0), (TRAIN, 40.0), (CRITIC_BACKWARD, 30.0), (CRITIC_BACKWARD, 30.0), (TD_TARGET, 20.0)]
    ranges.append(("aten::addmm", 50.0))  # an operator, not a phase: ignored
    shares = phase_shares(ranges)
    assert shares[CRITIC_BACKWARD] == 0.6 and shares[TD_TARGET] == 0.2 and math.isclose(shares[OTHER], 0.2)
    assert math.isclose(sum(shares.values()), 1.0)
    with pytest.raises(ValueError, match="no profiled train call"):
        phase_shares([(CRITIC_BACKWARD, 1.0)])


@pytest.mark.parametrize("order", ["with_critic", "after_critic"])
def test_train_records_every_phase_only_under_a_profiler(order, monkeypatch):
    from torch.profiler import ProfilerActivity, profile

    from sb3_omnet import OMNetSAC
    from sb3_omnet.common import profiling
    from tests.conftest import fill_buffer

    model = OMNetSAC("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[16, 16]), actor_update=order, seed=0)
    fill_buffer(model, 100)
    opened = []
    record_function = profiling.th.profiler.record_function
    monkeypatch.setattr(profiling.th.profiler, "record_function", lambda name: opened.append(name) or record_function(name))
    model.train(20, 16)
    assert opened == []  # no profiler: no range opened
    with profile(activities=[ProfilerActivity.CPU]) as profiler:
        model.train(20, 16)
    recorded = {event.name for event in profiler.events()}
    assert set(profiling.PHASES) <= recorded and set(opened) == set(profiling.PHASES)


def test_phases_of_a_short_run(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "benchmarks.phases", "--rows", "omnet", "--env", "Pendulum-v1", "--seconds", "2",
         "--profiled-calls", "2", "--out", str(tmp_path)],
        cwd=ROOT, check=True, capture_output=True, timeout=600,
    )  # fmt: skip
    written = json.loads((tmp_path / "phases_Pendulum-v1.json").read_text())
    hardware = written["hardware"]
    assert f"on {hardware['cpu']} ({hardware['vector_extension']})" in (tmp_path / "phases_Pendulum-v1.md").read_text()
    record = written["results"]["omnet"]
    assert record["profiled_calls"] == 2 and record["ms_per_gradient_step"] > 0
    assert record["shares"]["critic backward"] > 0 and math.isclose(sum(record["shares"].values()), 1.0)


XEON = """processor\t: 0
vendor_id\t: GenuineIntel
model name\t: Intel(R) Xeon(R) Platinum 8488C
flags\t\t: fpu sse4_2 avx avx2 avx512f avx512bw
"""
EPYC = "processor\t: 0\nmodel name\t: AMD EPYC 7B13\nflags\t\t: fpu sse4_2 avx avx2\n"
GRAVITON = "processor\t: 0\nBogoMIPS\t: 243.75\nFeatures\t: fp asimd sve sve2\nCPU implementer\t: 0x41\n"


SSE = "processor : 0\nflags : fpu sse4_2\n"


@pytest.mark.parametrize("cpuinfo, extension", [(XEON, "AVX-512"), (EPYC, "AVX2"), (GRAVITON, "SVE2"), (SSE, "SSE4.2")])
def test_the_widest_vector_extension_is_named(cpuinfo, extension):
    from benchmarks.machine import vector_extension

    assert vector_extension(cpuinfo) == extension


def test_the_cpu_model_comes_from_cpuinfo_else_from_platform():
    from benchmarks.machine import cpu_model, summary, vector_extension

    assert cpu_model(XEON) == "Intel(R) Xeon(R) Platinum 8488C" and cpu_model(EPYC) == "AMD EPYC 7B13"
    assert cpu_model("") != ""  # no /proc/cpuinfo (macOS): platform's name for it
    assert vector_extension("").startswith("torch dispatch ")  # what torch's kernels use
    machine = {"cpu": "AMD EPYC 7B13", "vector_extension": "AVX2", "gpu": "NVIDIA H100", "torch_threads": 1, "torch": "2.13"}
    line = summary(machine)
    assert line == "AMD EPYC 7B13 (AVX2), NVIDIA H100, 1 torch threads, torch 2.13"


def test_before_after_compares_a_commit_with_the_working_tree_in_one_process():
    result = subprocess.run(
        [sys.executable, "-m", "benchmarks.before_after", "HEAD", "--algos", "omnet", "--env", "Pendulum-v1", "--rounds", "2",
         "--policy-kwargs", "{'subnets': None}"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    if result.returncode and "not a git repository" in result.stderr:
        pytest.skip("not a git checkout")
    assert result.returncode == 0, result.stderr
    assert "the paper presets with policy_kwargs {'subnets': None}" in result.stdout.splitlines()[0]
    (row,) = [line for line in result.stdout.splitlines() if line.startswith("| omnet |")]
    before, after, ratio = (float(cell) for cell in row.split("|")[3:6])
    assert before > 0 and after > 0 and ratio == pytest.approx(after / before, abs=0.01)


@pytest.mark.parametrize("value", ["[1, 2]", "{'subnets':", "dict(subnets=None)"])
def test_before_after_names_a_policy_kwargs_that_is_not_a_dict(value, capsys):
    from benchmarks.before_after import main

    with pytest.raises(SystemExit) as error:
        main(["HEAD", "--policy-kwargs", value])
    assert error.value.code == 2 and f"--policy-kwargs {value!r}: not a Python dict literal" in capsys.readouterr().err


def test_before_after_builds_each_side_with_the_asked_policy_kwargs():
    import sb3_omnet
    from benchmarks.before_after import build

    model = build(sb3_omnet, "omnet", "Pendulum-v1", {"subnets": None})
    assert model.policy.subnets is None and model.policy.sparsity == 0.5  # merged into the preset's, the rest kept
