"""Runs rebuilt from what ``sb3-omnet plot`` writes, and single ``train --run-folder`` runs given to ``plot``."""

import json
from pathlib import Path

import numpy as np
import pytest

from sb3_omnet.analysis.runs import find_runs, read_run_folder
from sb3_omnet.analysis.summaries import rebuild_runs
from sb3_omnet.cli import main
from tests.test_analysis import _run

ROOT = Path(__file__).resolve().parents[1]
PLOT = ["--last-steps", "1000", "--no-flops"]


def _runs_with_bias(root: Path) -> None:
    rng = np.random.default_rng(0)
    for label, algo in (("omnet", "omnet"), ("omnet-subnets2", "omnet"), ("sac20", "sac20")):
        for seed in (0, 1, 2):
            # values as precise as the tables (returns to 0.1, biases to 0.01, Q - G to 4 digits): a plot of the
            # rebuilt runs then writes the same tables
            returns = np.repeat(rng.uniform(-50, 900, size=(4, 1)).round(1), 3, axis=1).tolist()
            folder = _run(root, label, algo, "Hopper-v4", seed, returns)
            bias = rng.normal(size=2).round(2)
            np.savez(folder / "value_bias.npz", timesteps=np.array([2000.0, 4000.0]), normalized_mean=bias, mean=bias * 100)


def test_runs_rebuilt_from_a_plot_summary_give_back_its_tables(tmp_path):
    _runs_with_bias(tmp_path / "runs")
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), *PLOT])
    original, rebuilt = find_runs(tmp_path / "runs"), rebuild_runs(tmp_path / "fig" / "summary.md")
    assert [(r.label, r.algo, r.env, r.seed) for r in rebuilt] == [(r.label, r.algo, r.env, r.seed) for r in original]
    for before, after in zip(original, rebuilt):
        np.testing.assert_array_equal(after.timesteps, before.timesteps)
        np.testing.assert_allclose(after.mean_returns, before.mean_returns, atol=1e-9)
        with np.load(before.path / "value_bias.npz") as bias:
            assert after.value_bias is not None
            np.testing.assert_array_equal(after.value_bias["timesteps"], bias["timesteps"])
            np.testing.assert_allclose(after.value_bias["normalized_mean"], bias["normalized_mean"], atol=1e-9)
            np.testing.assert_allclose(after.value_bias["mean"], bias["mean"], rtol=1e-9)
    # plotted again, the rebuilt runs give the same tables
    main(["plot", str(tmp_path / "fig" / "summary.md"), "-o", str(tmp_path / "again"), *PLOT])
    first, second = ((tmp_path / name / "summary.md").read_text().split("\n", 1)[1] for name in ("fig", "again"))
    assert second == first


def test_a_summary_is_rebuilt_from_its_json_unrounded_and_from_its_markdown_without_one(tmp_path):
    """summary.json's tables (0.2.0) give the runs back as they were; a summary written before, markdown only, to
    its tables' precision (returns to 0.1, the bias to 0.01)."""
    for seed in (0, 1):
        folder = _run(tmp_path / "runs", "omnet", "omnet", "Hopper-v4", seed, [[12.3456, 12.3456], [98.7654, 98.7654]])
        np.savez(folder / "value_bias.npz", timesteps=np.array([2000.0]), normalized_mean=np.array([0.12345 + seed]),
                 mean=np.array([1.234567]))  # fmt: skip
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), *PLOT])
    summary = tmp_path / "fig" / "summary.md"
    assert "tables" in json.loads(summary.with_suffix(".json").read_text())
    for run in rebuild_runs(summary):
        np.testing.assert_array_equal(run.mean_returns, [12.3456, 98.7654])
        assert run.value_bias is not None
        assert run.value_bias["normalized_mean"][0] == pytest.approx(0.12345 + run.seed, abs=1e-12)
        assert run.value_bias["mean"][0] == pytest.approx(1.234567, abs=1e-12)
    summary.with_suffix(".json").unlink()  # as a summary of an older plot
    for run in rebuild_runs(summary):
        np.testing.assert_allclose(run.mean_returns, [12.3, 98.8])
        assert run.value_bias is not None and run.value_bias["normalized_mean"][0] == pytest.approx(0.12 + run.seed)


def test_plot_reads_run_folders_and_summaries_together(tmp_path):
    _runs_with_bias(tmp_path / "runs")
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "all"), *PLOT])
    # the same runs: omnet and sac20 from a committed summary, omnet-subnets2 as sb3-omnet train --run-folder writes them
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "earlier"), "--labels", "omnet", "sac20", *PLOT])
    (tmp_path / "train").mkdir()
    singles = []
    for folder in sorted((tmp_path / "runs" / "omnet-subnets2" / "omnet").iterdir()):
        seed = int(folder.name.rsplit("_", 1)[1]) - 1  # rl_zoo3's <env>_<seed + 1>
        singles.append(str(folder.rename(tmp_path / "train" / f"omnet-subnets2-s{seed}")))
    main(["plot", str(tmp_path / "earlier" / "summary.md"), *singles, "-o", str(tmp_path / "mixed"), *PLOT])
    expected, mixed = ((tmp_path / name / "summary.md").read_text().split("\n", 1)[1] for name in ("all", "mixed"))
    assert mixed == expected


def test_plot_refuses_a_run_folder_that_its_summary_already_holds(tmp_path, capsys):
    _runs_with_bias(tmp_path / "runs")
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "all"), *PLOT])
    (tmp_path / "train").mkdir()
    again = (tmp_path / "runs" / "sac20" / "sac20" / "Hopper-v4_2").rename(tmp_path / "train" / "sac20-s1")
    with pytest.raises(SystemExit) as exit_info:
        main(["plot", str(tmp_path / "all" / "summary.md"), str(again), "-o", str(tmp_path / "twice"), *PLOT])
    assert exit_info.value.code == 2 and "already in" in capsys.readouterr().err
    # a run of the same label whose returns differ is a new run
    new = _run(tmp_path, "x", "sac20", "Hopper-v4", 3, [[1.0] * 3, [2.0] * 3, [3.0] * 3, [4.0] * 3])
    new = new.rename(tmp_path / "train" / "sac20-s3")
    main(["plot", str(tmp_path / "all" / "summary.md"), str(new), "-o", str(tmp_path / "more"), *PLOT])
    runs_line = (tmp_path / "more" / "summary.md").read_text().split("\n", 1)[0]
    assert "(10 runs)" in runs_line  # the summary's 9 and the new one


def test_a_run_folder_is_labelled_by_its_name_without_the_seed(tmp_path):
    folder = _run(tmp_path, "x", "redq", "Ant-v4", 3, [[1.0], [2.0]])
    run = read_run_folder(folder.rename(tmp_path / "redq-utd5-s3"))
    assert (run.label, run.algo, run.env, run.seed) == ("redq-utd5", "redq", "Ant-v4", 3)
    with pytest.raises(ValueError, match="not a run folder"):
        read_run_folder(tmp_path)


def test_plot_says_what_is_wrong_with_an_input(tmp_path, capsys):
    (tmp_path / "notes.md").write_text("# no tables here\n")
    with pytest.raises(SystemExit) as exit_info:
        main(["plot", str(tmp_path / "notes.md"), "-o", str(tmp_path / "fig")])
    assert exit_info.value.code == 2 and "no per-seed returns table" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["plot", str(tmp_path / "notes.md")])
    assert "give the output folder with -o" in capsys.readouterr().err


def test_a_committed_summary_keeps_both_value_bias_columns():
    """RESULTS section 8's Walker2d-v4 seed 0, as later sections rebuild it from its committed table."""
    runs = rebuild_runs(ROOT / "docs" / "results" / "mujoco_tasks" / "Walker2d-v4" / "earlier_runs.md")
    omnet = next(r for r in runs if r.label == "omnet" and r.seed == 0)
    assert omnet.mean_returns[-1] == pytest.approx(503.4)
    assert omnet.value_bias is not None
    np.testing.assert_array_equal(omnet.value_bias["timesteps"], [10000, 15000, 20000, 25000, 30000])
    np.testing.assert_allclose(omnet.value_bias["normalized_mean"], [0.14, 0.07, 0.05, -0.07, -0.21])
    np.testing.assert_allclose(omnet.value_bias["mean"], [19.72, 8.273, 6.07, -8.002, -29.41])


def test_a_rebuilt_run_keeps_the_flops_ratio_of_a_summary_of_one_env(tmp_path):
    """RESULTS section 8's Ant-v4 summary counted OMNet's and SAC-20's FLOPs from their models; rebuilt, the runs
    keep the ratios, a plot of them writes the ratios again, and a summary over two envs (whose column is a mean over
    envs) gives none back."""
    ant, hopper = ROOT / "docs/results/mujoco_tasks/Ant-v4/summary.md", ROOT / "docs/results/hopper_decisive/30k/summary.md"
    assert {(r.label, r.env, r.flops_vs_redq) for r in rebuild_runs(ant)} == {
        ("omnet", "Ant-v4", 0.21),
        ("sac20", "Ant-v4", 0.27),
    }
    main(["plot", str(ant), str(hopper), "-o", str(tmp_path / "both"), "--last-steps", "7500", "-max", "30000"])
    both = json.loads((tmp_path / "both" / "summary.json").read_text())["flops_vs_redq"]
    assert {r.label: r.flops_vs_redq for r in rebuild_runs(hopper)} == {"omnet": 0.21, "sac20": 0.27, "redq": 1.0}
    assert both == pytest.approx({"omnet": 0.21, "sac20": 0.27, "redq": 1.0})  # the same ratios on both envs
    assert "| omnet | 1534.8 / 1.00, 3 | 2118.2 / 1.00, 3 | 1.00 | 0.21 |" in (tmp_path / "both" / "summary.md").read_text()
    assert all(run.flops_vs_redq is None for run in rebuild_runs(tmp_path / "both" / "summary.md"))


def test_plot_writes_each_runs_window_score_and_mean_bias_unrounded(tmp_path):
    _runs_with_bias(tmp_path / "runs")
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), *PLOT])
    rows = json.loads((tmp_path / "fig" / "summary.json").read_text())["per_run"]
    runs = find_runs(tmp_path / "runs")
    assert len(rows) == len(runs)
    table = (tmp_path / "fig" / "per_run.md").read_text()
    for row in rows:
        (run,) = [r for r in runs if (r.label, r.env, r.seed) == (row["label"], row["env"], row["seed"])]
        window = run.timesteps > run.timesteps.max() - int(PLOT[PLOT.index("--last-steps") + 1])
        assert row["score"] == pytest.approx(float(run.mean_returns[window].mean()), rel=1e-12)
        with np.load(run.path / "value_bias.npz") as bias:
            assert row["mean_abs_bias"] == pytest.approx(float(np.abs(bias["normalized_mean"]).mean()), rel=1e-12)
        assert f"| {row['label']} | {row['env']} | {row['seed']} |" in table
