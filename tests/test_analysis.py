"""The figure commands on small run folders: the files they write and the numbers behind them."""

import itertools
import json
from pathlib import Path
from unittest.mock import patch

import numpy as np
import pytest

import sb3_omnet
from sb3_omnet.analysis.maze_maps import coverage_summary, subnet_paths
from sb3_omnet.analysis.reference import REFERENCES, fixed_scale, random_return
from sb3_omnet.analysis.runs import find_runs, group_runs, normalized_scores, seed_scores
from sb3_omnet.analysis.statistics import aggregate_estimates, curve_interval, improvement_probabilities, score_matrices
from sb3_omnet.analysis.visitation import load_positions, visitation_counts, visited_fraction
from sb3_omnet.cli import main
from sb3_omnet.envs.maze import START, WALLS, first_wall_hit


def _run(root: Path, label: str, algo: str, env: str, seed: int, returns: list[list[float]], step: int = 1000) -> Path:
    """A run folder in rl_zoo3's layout, with the evaluations and the args.yml rl_zoo3 writes."""
    folder = root / label / algo / f"{env}_{seed + 1}"
    (folder / env).mkdir(parents=True)
    timesteps = np.arange(1, len(returns) + 1) * step
    np.savez(folder / "evaluations.npz", timesteps=timesteps, results=np.array(returns), ep_lengths=np.ones((len(returns), 2)))
    (folder / env / "args.yml").write_text(
        "!!python/object/apply:collections.OrderedDict\n- - - algo\n    - " + algo + "\n  - - seed\n    - " + str(seed) + "\n"
    )
    return folder


def test_runs_are_found_by_label_and_scored_as_the_paper_does(tmp_path):
    # env A: label "good" scores (10+30)/2=20 per seed on its last 2 evaluations, "bad" 10: normalized 1.0 and 0.5
    for seed in (0, 1):
        _run(tmp_path, "good", "omnet", "Hopper-v4", seed, [[0, 0], [10, 10], [30, 30]])
        _run(tmp_path, "bad", "sac", "Hopper-v4", seed, [[0, 0], [5, 5], [15, 15]])
    # env B: "bad" is the best there
    _run(tmp_path, "good", "omnet", "Walker2d-v4", 0, [[1, 1], [2, 2], [3, 3]])
    _run(tmp_path, "bad", "sac", "Walker2d-v4", 0, [[1, 1], [4, 4], [6, 6]])
    runs = find_runs(tmp_path)
    assert {(r.label, r.algo, r.env, r.seed) for r in runs} >= {
        ("good", "omnet", "Hopper-v4", 1),
        ("bad", "sac", "Walker2d-v4", 0),
    }
    groups = group_runs(runs)
    assert seed_scores(groups[("good", "Hopper-v4")], last_steps=2000).tolist() == [20.0, 20.0]
    table = normalized_scores(groups, last_steps=2000)
    assert table["good"]["normalized"] == {"Hopper-v4": 1.0, "Walker2d-v4": pytest.approx(2.5 / 5.0)}
    assert table["bad"]["normalized"] == {"Hopper-v4": 0.5, "Walker2d-v4": 1.0}
    assert table["good"]["mean"] == pytest.approx(0.75) and table["bad"]["mean"] == pytest.approx(0.75)


def test_an_interrupted_attempts_evaluations_give_way_to_the_resumed_ones(tmp_path):
    folder = _run(tmp_path, "x", "omnet", "Hopper-v4", 0, [[1, 1]])
    # attempt 1 evaluated at 100..300, stopped; resumed from its 200-step checkpoint: 300 again, then 400
    np.savez(folder / "evaluations.npz", timesteps=np.array([100, 200, 300, 300, 400]),
             results=np.array([[1.0], [2.0], [3.0], [30.0], [40.0]]), ep_lengths=np.ones((5, 1)))  # fmt: skip
    (run,) = find_runs(tmp_path)
    assert run.timesteps.tolist() == [100, 200, 300, 400] and run.mean_returns.tolist() == [1.0, 2.0, 30.0, 40.0]


def test_negative_returns_have_no_normalized_score(tmp_path):
    _run(tmp_path, "a", "omnet", "Pendulum-v1", 0, [[-300, -300], [-200, -200]])
    table = normalized_scores(group_runs(find_runs(tmp_path)), last_steps=1000)
    assert np.isnan(table["a"]["normalized"]["Pendulum-v1"]) and table["a"]["raw"]["Pendulum-v1"] == -200.0


def test_curve_interval_brackets_the_mean_and_narrows_with_more_seeds():
    rng = np.random.default_rng(0)
    few, many = rng.normal(size=(3, 1)), rng.normal(size=(300, 1))
    for values in (few, many):
        low, high = curve_interval(values)
        assert values.min() <= low[0] <= values.mean() <= high[0] <= values.max()
    assert np.ptp(curve_interval(many)) < np.ptp(curve_interval(few))
    # reproducible: the same seed, the same band (rliable resamples from numpy's global generator, whatever
    # random_state it is given; 300 seeds, where two unseeded bootstraps differ), and the caller's generator is left as it was
    np.random.seed(1)
    expected_draw = np.random.rand()
    np.random.seed(1)
    np.testing.assert_array_equal(curve_interval(many, reps=300)[0], curve_interval(many, reps=300)[0])
    assert np.random.rand() == expected_draw


def test_rliable_statistics_on_runs_whose_answer_is_known(tmp_path):
    """Two envs, 5 seeds: "a" scores 2x "b" on every run of both envs, and "b" a constant: every number is known."""
    seeds = range(5)
    for env in ("Hopper-v4", "Walker2d-v4"):
        for seed in seeds:
            _run(tmp_path, "a", "omnet", env, seed, [[0, 0], [100 + 10 * seed] * 2])
            _run(tmp_path, "b", "sac", env, seed, [[0, 0], [50, 50]])
    groups = group_runs(find_runs(tmp_path))
    scale = dict.fromkeys(("Hopper-v4", "Walker2d-v4"), (0.0, 120.0))  # a's mean over seeds: 100 + 10 * 2
    matrices, envs = score_matrices(groups, last_steps=1000, scale=scale)
    assert envs == ["Hopper-v4", "Walker2d-v4"] and matrices["a"].shape == (5, 2)
    np.testing.assert_allclose(matrices["a"][:, 0], [(100 + 10 * s) / 120 for s in seeds])
    stats = aggregate_estimates(matrices, reps=500)
    # b: every score 50/120, so every estimate and interval is that value; its optimality gap is 1 - 50/120
    for name, value in (("iqm", 50 / 120), ("mean", 50 / 120), ("optimality_gap", 1 - 50 / 120)):
        assert stats["b"][name] == pytest.approx([value] * 3)
    # a: mean of (100..140)/120 = 1; IQM of 10 scores (2 per seed) trims the lowest and highest 25 %
    scores = np.sort(matrices["a"].ravel())
    assert stats["a"]["mean"][0] == pytest.approx(1.0) and stats["a"]["iqm"][0] == pytest.approx(scores[2:8].mean(), rel=0.05)
    assert stats["a"]["mean"][1] < 1.0 < stats["a"]["mean"][2]  # a bootstrap interval around it
    # optimality gap: how far below 1 the scores fall on average (the ones above count 0)
    assert stats["a"]["optimality_gap"][0] == pytest.approx(np.mean(np.maximum(1 - scores, 0)))
    # every run of a beats every run of b: P(a > b) = 1; P(b > a) = 0
    assert improvement_probabilities(matrices, "a", reps=200)["b"] == pytest.approx([1.0, 1.0, 1.0])
    assert improvement_probabilities(matrices, "b", reps=200)["a"] == pytest.approx([0.0, 0.0, 0.0])


def test_value_bias_probability_scores_each_run_by_its_mean_absolute_bias(tmp_path):
    """Label "near" is within 0.1 of the return at every checkpoint; "far" overestimates by 2 early and 0.05 late (a
    transient overestimate still counts); "under" underestimates by 3 (the sign does not make it smaller)."""
    biases = {"near": [0.1, -0.1, 0.05], "far": [2.0, 0.5, 0.05], "under": [-3.0, -3.0, -3.0]}
    for env in ("Hopper-v4", "Walker2d-v4"):
        for seed in range(3):
            for label, bias in biases.items():
                algo = "omnet" if label == "near" else "sac20"
                folder = _run(tmp_path / "runs", label, algo, env, seed, [[0, 0], [10, 10], [20, 20]])
                np.savez(folder / "value_bias.npz", timesteps=np.array([1000.0, 2000.0, 3000.0]),
                         normalized_mean=np.array(bias) * (1 + 0.01 * seed))  # fmt: skip
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    found = json.loads((tmp_path / "fig" / "summary.json").read_text())["value_bias_improvements"]
    assert found["of"] == "near"
    assert found["improvements"] == {"far": pytest.approx([1.0, 1.0, 1.0]), "under": pytest.approx([1.0, 1.0, 1.0])}
    assert "| P(\\|bias near\\| < \\|bias far\\|) | 1.000 [1.000, 1.000] |" in (tmp_path / "fig" / "summary.md").read_text()
    # --of: the other way round, far against the others (and the returns' probabilities follow it)
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig2"), "--last-steps", "1000", "--no-flops", "--of", "far"])
    data = json.loads((tmp_path / "fig2" / "summary.json").read_text())
    assert data["value_bias_improvements"]["improvements"] == {"near": pytest.approx([0.0, 0.0, 0.0]),
                                                              "under": pytest.approx([1.0, 1.0, 1.0])}  # fmt: skip
    assert data["rliable"]["of"] == "far" and set(data["rliable"]["improvements"]) == {"near", "under"}
    with pytest.raises(SystemExit):
        main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig3"), "--no-flops", "--of", "nobody"])


def test_bias_from_drops_the_measurements_before_a_step_from_the_scores_and_tables(tmp_path):
    """Label "untrained" is far from the return only at its first checkpoint (as a critic measured before its first gradient
    step), "steady" stays 0.2 from it: over every checkpoint steady is nearer; from 2000 on untrained is."""
    biases = {"steady": [0.2, 0.2, 0.2], "untrained": [5.0, 0.01, -0.01]}
    for seed in range(3):
        for label, bias in biases.items():
            folder = _run(tmp_path / "runs", label, "omnet" if label == "steady" else "sac", "Hopper-v4", seed,
                          [[0, 0], [10, 10], [20, 20]])  # fmt: skip
            np.savez(folder / "value_bias.npz", timesteps=np.array([1000.0, 2000.0, 3000.0]),
                     normalized_mean=np.array(bias) * (1 + 0.01 * seed), mean=np.array(bias) * 10)  # fmt: skip
    common = ["plot", str(tmp_path / "runs"), "--last-steps", "1000", "--no-flops", "--of", "steady", "--verdicts"]
    main([*common, "-o", str(tmp_path / "all")])
    main([*common, "-o", str(tmp_path / "later"), "--bias-from", "2000"])
    every = json.loads((tmp_path / "all" / "summary.json").read_text())["value_bias_improvements"]
    later = json.loads((tmp_path / "later" / "summary.json").read_text())["value_bias_improvements"]
    assert every["improvements"]["untrained"] == pytest.approx([1.0, 1.0, 1.0])
    assert later["improvements"]["untrained"] == pytest.approx([0.0, 0.0, 0.0])
    text = (tmp_path / "later" / "summary.md").read_text()
    assert "over its value-bias checkpoints from env step 2000 on" in text
    first = "| untrained | Hopper-v4 | 1000 | 5.05 ± 0.04 |"  # the bias table's row of the first checkpoint
    assert first not in text and "| untrained | Hopper-v4 | 2000 | 0.01 ± 0.00 |" in text
    assert first in (tmp_path / "all" / "summary.md").read_text()
    with pytest.raises(SystemExit):
        main([*common, "-o", str(tmp_path / "bad"), "--bias-from", "-1"])


def test_probabilities_of_improvement_come_from_raw_returns_where_no_scale_is_defined(tmp_path):
    for seed in range(3):  # negative returns: the paper's scale is undefined, Pendulum has no fixed one
        _run(tmp_path / "runs", "omnet", "omnet", "Pendulum-v1", seed, [[-900, -900], [-150 - seed, -150 - seed]])
        _run(tmp_path / "runs", "sac", "sac", "Pendulum-v1", seed, [[-900, -900], [-1300 + seed, -1300 + seed]])
    _run(tmp_path / "runs", "redq", "redq", "Pendulum-v1", 0, [[-900, -900], [-140, -140]])  # one run: left out, and said
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops", "--of", "sac"])
    text = (tmp_path / "fig" / "summary.md").read_text()
    assert "from the raw returns" in text and "| P(sac > omnet) | 0.000 [0.000, 0.000] |" in text
    assert "Left out of them: one run only of redq on Pendulum-v1" in text and "P(sac > redq)" not in text
    assert "| label | IQM |" not in text  # no aggregates of raw returns across envs


def test_plot_writes_the_rliable_statistics(tmp_path):
    for env in ("Hopper-v4", "Walker2d-v4"):
        for seed in range(3):
            _run(tmp_path / "runs", "omnet", "omnet", env, seed, [[0, 0], [100 + seed, 100 + seed]])
            _run(tmp_path / "runs", "redq", "redq", env, seed, [[0, 0], [90 - seed, 90 - seed]])
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    for name in ("aggregate_metrics.png", "performance_profiles.png", "probability_of_improvement.png"):
        assert (tmp_path / "fig" / name).stat().st_size > 0
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())["rliable"]
    assert data["of"] == "omnet" and data["improvements"]["redq"] == pytest.approx([1.0, 1.0, 1.0])
    assert "| P(omnet > redq) | 1.000 [1.000, 1.000] |" in (tmp_path / "fig" / "summary.md").read_text()
    # the same runs on the fixed scale: (G - random) / (REDQ's published return - random), per env
    fixed = json.loads((tmp_path / "fig" / "summary.json").read_text())["rliable_fixed_scale"]
    expected = np.mean([(100 + 1 - REFERENCES[env].random) / (REFERENCES[env].reference - REFERENCES[env].random)
                        for env in ("Hopper-v4", "Walker2d-v4")])  # fmt: skip
    assert fixed["aggregates"]["omnet"]["mean"][0] == pytest.approx(expected)
    assert fixed["improvements"] == {} and (tmp_path / "fig" / "aggregate_metrics_fixed.png").stat().st_size > 0
    assert "a fixed scale (G - random)" in (tmp_path / "fig" / "summary.md").read_text()
    # one run per label: no rliable statistics (zero-width intervals would look like certainty)
    main(
        [
            "plot",
            str(tmp_path / "runs"),
            "-o",
            str(tmp_path / "one"),
            "--last-steps",
            "1000",
            "--no-flops",
            "--labels",
            "omnet",
        ]
    )
    assert (
        "No rliable statistics on the paper's scale (1: the best label's average): fewer than two labels ran on every env"
        in (tmp_path / "one" / "summary.md").read_text()
    )
    for seed in (1, 2):
        for label in ("omnet", "redq"):
            for env in ("Hopper-v4", "Walker2d-v4"):
                for path in (tmp_path / "runs" / label / label).glob(f"{env}_{seed + 1}"):
                    path.rename(tmp_path / f"{label}_{env}_{seed + 1}")  # out of the runs folder
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "single"), "--last-steps", "1000", "--no-flops"])
    assert json.loads((tmp_path / "single" / "summary.json").read_text())["rliable"] is None
    assert not (tmp_path / "single" / "aggregate_metrics.png").exists()
    summary = (tmp_path / "single" / "summary.md").read_text()
    for scale in ("the paper's scale", "a fixed scale"):
        assert f"No rliable statistics on {scale}" in summary
    assert "one run only of omnet on Hopper-v4, omnet on Walker2d-v4, redq on Hopper-v4, redq on Walker2d-v4" in summary


def test_plot_says_which_env_has_too_few_runs_for_the_statistics(tmp_path):
    # three seeds on Hopper, one on Walker2d (a batch half done): rliable needs as many runs on every env
    for seed in range(3):
        for label in ("omnet", "sac20"):
            if seed == 0:
                _run(tmp_path / "runs", label, label, "Walker2d-v4", seed, [[0, 0], [50 + seed, 50 + seed]])
            _run(tmp_path / "runs", label, label, "Hopper-v4", seed, [[0, 0], [100 + seed, 100 + seed]])
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    summary = (tmp_path / "fig" / "summary.md").read_text()
    (line,) = [line for line in summary.splitlines() if line.startswith("No rliable statistics on the paper's scale")]
    # Hopper's three seeds are not blamed
    assert line.endswith(": one run only of omnet on Walker2d-v4, sac20 on Walker2d-v4, and a bootstrap over one run has "
                         "nothing to say.")  # fmt: skip
    assert summary.index("No rliable statistics") < summary.index("Evaluation returns:")


def test_plot_leaves_out_a_label_with_one_run_and_keeps_the_statistics_of_the_others(tmp_path):
    # a baseline's first seed on Walker2d landed, its second not yet: the labels with two runs everywhere keep theirs
    for env in ("Hopper-v4", "Walker2d-v4"):
        for seed in range(2):
            _run(tmp_path / "runs", "omnet", "omnet", env, seed, [[0, 0], [100 + seed, 100 + seed]])
            _run(tmp_path / "runs", "sac20", "sac20", env, seed, [[0, 0], [60 + seed, 60 + seed]])
            if env == "Hopper-v4" or seed == 0:
                _run(tmp_path / "runs", "redq", "redq", env, seed, [[0, 0], [200 + seed, 200 + seed]])
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())
    for key in ("rliable", "rliable_fixed_scale"):
        assert set(data[key]["aggregates"]) == {"omnet", "sac20"}
        assert data[key]["left_out"] == "one run only of redq on Walker2d-v4, and a bootstrap over one run has nothing to say."
    assert data["rliable"]["of"] == "omnet" and data["rliable"]["improvements"] == {"sac20": pytest.approx([1.0, 1.0, 1.0])}
    summary = (tmp_path / "fig" / "summary.md").read_text()
    assert "Left out of the rliable statistics on the paper's scale (1: the best label's average): one run only" in summary
    assert "P(omnet > redq)" not in summary and (tmp_path / "fig" / "aggregate_metrics.png").stat().st_size > 0
    # the label compared with the others can be the one left out: aggregates without probabilities
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "of"), "--last-steps", "1000", "--no-flops", "--of", "redq"])
    data = json.loads((tmp_path / "of" / "summary.json").read_text())["rliable"]
    assert data["of"] is None and data["improvements"] == {} and set(data["aggregates"]) == {"omnet", "sac20"}


def test_the_fixed_scale_is_refused_where_an_env_has_no_reference_and_its_random_returns_are_measured():
    assert fixed_scale(["Hopper-v4", "Pendulum-v1"]) is None
    assert fixed_scale(["Ant-v4"]) == {"Ant-v4": (REFERENCES["Ant-v4"].random, 5369.0)}
    # the committed random return is what the function measures (Hopper's random episodes are short)
    assert random_return("Hopper-v4") == pytest.approx(REFERENCES["Hopper-v4"].random, abs=0.05)


def test_the_fixed_scale_stands_where_the_papers_is_undefined(tmp_path):
    # Ant-v4 early on: every label below 0, so no paper-scale score; the fixed scale still places them above random
    for seed in range(2):
        _run(tmp_path / "runs", "omnet", "omnet", "Ant-v4", seed, [[-60, -60], [-40, -40]])
        _run(tmp_path / "runs", "sac20", "sac20", "Ant-v4", seed, [[-60, -60], [-50, -50]])
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())
    ant = REFERENCES["Ant-v4"]
    assert data["rliable"] is None
    assert (
        "No rliable statistics on the paper's scale (1: the best label's average): it is not defined here (a best "
        "average return <= 0)." in (tmp_path / "fig" / "summary.md").read_text()
    )
    expected = (-40 - ant.random) / (ant.reference - ant.random)
    assert data["rliable_fixed_scale"]["aggregates"]["omnet"]["mean"][0] == pytest.approx(expected)
    summary = (tmp_path / "fig" / "summary.md").read_text()
    assert summary.index("a fixed scale") < summary.index("Evaluation returns:")


def test_plot_command_writes_figures_and_the_tables_behind_them(tmp_path, capsys):
    for seed in (0, 1):
        _run(tmp_path / "runs", "omnet", "omnet", "Pendulum-v1", seed, [[-900, -900], [-150 - seed, -150 - seed]])
        _run(tmp_path / "runs", "sac", "sac", "Pendulum-v1", seed, [[-1300, -1300], [-500, -500]])
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    for name in ("learning_curves.png", "learning_curves.pdf", "summary.md", "summary.json"):
        assert (tmp_path / "fig" / name).stat().st_size > 0
    summary = (tmp_path / "fig" / "summary.md").read_text()
    assert "| omnet | Pendulum-v1 | 2000 | -150.5 ± 0.5 | -150.0, -151.0 |" in summary
    assert "| sac | Pendulum-v1 | 1000 | -1300.0 ± 0.0 |" in summary
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())
    assert data["normalized_scores"]["omnet"]["raw"]["Pendulum-v1"] == -150.5
    # given as an absolute path, the runs are named relative to the output folder: no machine's path in the files
    assert summary.startswith("Runs: ../runs (4 runs)") and str(tmp_path) not in summary
    assert "../runs/omnet/omnet/Pendulum-v1_1" in data["runs"] and str(tmp_path) not in json.dumps(data)


def test_plot_names_a_relative_folder_as_given(tmp_path, monkeypatch):
    _run(tmp_path / "runs", "omnet", "omnet", "Pendulum-v1", 0, [[-900, -900], [-150, -150]])
    monkeypatch.chdir(tmp_path)
    main(["plot", "runs", "-o", str(tmp_path / "results" / "fig"), "--last-steps", "1000", "--no-flops"])
    assert (tmp_path / "results" / "fig" / "summary.md").read_text().startswith("Runs: runs (1 runs)")
    data = json.loads((tmp_path / "results" / "fig" / "summary.json").read_text())
    assert data["runs"] == ["runs/omnet/omnet/Pendulum-v1_1"]


def test_plot_tabulates_the_value_bias_on_the_steps_every_seed_measured(tmp_path):
    for seed, (steps, bias) in enumerate((([1000, 2000, 3000], [0.5, 0.25, 0.1]), ([1000, 2000], [0.3, 0.05]))):
        folder = _run(tmp_path / "runs", "omnet", "omnet", "Pendulum-v1", seed, [[-900, -900], [-150, -150]])
        # seed 1's file keeps only the normalized bias (a folder rebuilt from a committed table): its Q - G is unknown
        raw = {"mean": np.array(bias) * 150.0} if seed == 0 else {}
        np.savez(folder / "value_bias.npz", timesteps=np.array(steps, dtype=float), normalized_mean=np.array(bias), **raw)
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops"])
    summary = (tmp_path / "fig" / "summary.md").read_text()
    # the normalized bias, and Q - G itself per seed
    assert "| omnet | Pendulum-v1 | 1000 | 0.40 ± 0.10 | 0.50, 0.30 | 75, nan |" in summary
    assert "| omnet | Pendulum-v1 | 2000 | 0.15 ± 0.10 | 0.25, 0.05 | 37.5, nan |" in summary
    assert "| omnet | Pendulum-v1 | 3000 |" not in summary.split("Normalized value bias")[1]  # seed 1 stopped at 2000
    assert "nan where a run kept only the normalized bias" in summary
    assert (tmp_path / "fig" / "value_bias.png").stat().st_size > 0


def test_value_bias_figure_turns_to_a_log_scale_when_a_critic_overestimates_by_orders_of_magnitude(tmp_path):
    from sb3_omnet.analysis.figures import SYMLOG_ABOVE, plot_value_bias

    steps = np.array([1000.0, 2000.0])
    small = {("omnet", "Humanoid-v4"): (steps, np.array([[0.1, -0.2], [0.0, 0.1]]))}
    large = {**small, ("sinsac", "Humanoid-v4"): (steps, np.array([[3.0, 2 * SYMLOG_ABOVE], [1.0, 500.0]]))}
    scales = []
    for name, curves in (("small", small), ("large", large)):
        with patch("matplotlib.axes.Axes.set_yscale") as set_yscale:
            plot_value_bias(curves, tmp_path / name)
        scales.append([c.args[0] for c in set_yscale.call_args_list])
    assert scales == [[], ["symlog"]]


def test_plot_max_timesteps_compares_runs_of_different_budgets_at_equal_steps(tmp_path):
    # "long" ran to 3000 steps (a jump at 3000), "short" to 2000: at --max-timesteps 2000 both are scored at 2000
    for seed in (0, 1):
        folder = _run(tmp_path / "runs", "long", "omnet", "Hopper-v4", seed, [[10, 10], [20, 20], [900, 900]])
        np.savez(folder / "value_bias.npz", timesteps=np.array([1000.0, 3000.0]), normalized_mean=np.array([0.5, 9.0]),
                 mean=np.array([50.0, 900.0]))  # fmt: skip
        _run(tmp_path / "runs", "short", "redq", "Hopper-v4", seed, [[10, 10], [40, 40]])
    _run(tmp_path / "runs", "late", "sac", "Hopper-v4", 0, [[5, 5]], step=2500)  # no evaluation before 2000
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "all"), "--last-steps", "1000", "--no-flops"])
    assert json.loads((tmp_path / "all" / "summary.json").read_text())["normalized_scores"]["long"]["raw"]["Hopper-v4"] == 900
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "--no-flops", "-max", "2000"])
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())
    assert data["normalized_scores"]["long"]["raw"] == {"Hopper-v4": 20.0}
    assert data["normalized_scores"]["short"]["normalized"] == {"Hopper-v4": 1.0} and "late" not in data["normalized_scores"]
    summary = (tmp_path / "fig" / "summary.md").read_text()
    assert "evaluations up to env step 2000" in summary and "ending before it" not in summary
    assert "| long | Hopper-v4 | 1000 | 0.50 ± 0.00 |" in summary and "| 3000 |" not in summary
    # a run that ends before the limit is named: its window is its own last steps, not the others'
    main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "more"), "--last-steps", "1000", "--no-flops", "-max", "2500"])
    first = (tmp_path / "more" / "summary.md").read_text().splitlines()[0]
    assert first.endswith("env step 2500; ending before it: short Hopper-v4 seed 0 (2000), short Hopper-v4 seed 1 (2000)")
    with pytest.raises(SystemExit) as error:
        main(["plot", str(tmp_path / "runs"), "-o", str(tmp_path / "none"), "--no-flops", "-max", "500"])
    assert error.value.code == 2


def test_plot_flops_scatter_counts_the_saved_models(tmp_path):
    root = tmp_path / "runs"
    for label, algo in (("omnet", "omnet"), ("redq", "redq")):
        folder = _run(root, label, algo, "Pendulum-v1", 0, [[10, 10], [20 if algo == "omnet" else 30] * 2])
        if algo == "omnet":  # seed 0 kept no model (a folder rebuilt from a committed table): seed 1's is counted
            folder = _run(root, label, algo, "Pendulum-v1", 1, [[10, 10], [20, 20]])
        model = sb3_omnet.ALGORITHMS[algo]("MlpPolicy", "Pendulum-v1", buffer_size=1000, seed=0)
        model.save(folder / "Pendulum-v1.zip")
    assert not (group_runs(find_runs(root))[("omnet", "Pendulum-v1")][0].path / "Pendulum-v1.zip").exists()
    main(["plot", str(root), "-o", str(tmp_path / "fig"), "--last-steps", "1000", "-max", "2000"])
    data = json.loads((tmp_path / "fig" / "summary.json").read_text())
    assert data["flops_vs_redq"]["redq"] == pytest.approx(1.0)
    assert 0.1 < data["flops_vs_redq"]["omnet"] < 0.35  # one critic against ten
    assert data["normalized_scores"]["omnet"]["mean"] == pytest.approx(20 / 30)
    assert (tmp_path / "fig" / "flops_vs_score.png").is_file() and (tmp_path / "fig" / "normalized_score_curves.pdf").is_file()


def _maze_run(root: Path, label: str, seed: int, positions: np.ndarray, learning_starts: int) -> Path:
    folder = _run(root, label, "omnet", "PointMaze2D-v0", seed, [[0.0] * 2, [100.0, 100.0]])
    steps = np.arange(1, len(positions) + 1)
    np.savez(folder / "positions.npz", positions=positions[:, None, :], timesteps=steps, learning_starts=learning_starts)
    return folder


def test_visitation_counts_only_the_first_k_steps_after_the_warm_up(tmp_path):
    warm_up = np.full((10, 2), 0.99)  # the random warm-up: all in the top-right cell, excluded
    walk = np.stack([np.linspace(0.01, 0.99, 30), np.full(30, 0.5)], axis=1)  # one row of the 30x30 grid
    folder = _maze_run(tmp_path, "wide", 0, np.concatenate([warm_up, walk]), learning_starts=10)
    assert len(load_positions(folder, 30)) == 30
    assert visited_fraction(visitation_counts(load_positions(folder, 30))) == pytest.approx(30 / 900)
    assert visited_fraction(visitation_counts(load_positions(folder, 15))) == pytest.approx(15 / 900)
    with pytest.raises(ValueError, match="fewer than the warm-up"):
        load_positions(folder, 31)


def test_maze_visitation_command(tmp_path):
    walk = np.stack([np.linspace(0.01, 0.99, 40), np.full(40, 0.5)], axis=1)
    still = np.full((40, 2), 0.5)
    for seed in (0, 1):
        _maze_run(tmp_path / "runs", "wide", seed, walk, learning_starts=10)
        _maze_run(tmp_path / "runs", "narrow", seed, still, learning_starts=10)
    main(
        [
            "maze-visitation",
            str(tmp_path / "runs"),
            "-o",
            str(tmp_path / "fig"),
            "--steps",
            "10",
            "30",
            "--labels",
            "wide",
            "narrow",
        ]
    )
    assert (tmp_path / "fig" / "visitation.pdf").is_file() and (tmp_path / "fig" / "success_rate.png").is_file()
    data = json.loads((tmp_path / "fig" / "visitation.json").read_text())
    fractions = data["visited_fraction"]
    assert fractions["wide"]["30"]["fractions"] == [pytest.approx(23 / 900)] * 2  # walk steps 11..40: x cells 7..29
    assert fractions["narrow"]["30"]["mean"] == pytest.approx(1 / 900)
    assert data["success_rate"]["wide"]["per_seed"] == [[0.0, 1.0], [0.0, 1.0]]
    # every run of "wide" visits more cells than every run of "narrow"
    assert data["visited_fraction_improvements"]["of"] == "wide"
    assert data["visited_fraction_improvements"]["improvements"]["30"]["narrow"] == pytest.approx([1.0, 1.0, 1.0])
    assert (
        "| P(wide visits more than narrow) | 1.000 [1.000, 1.000] | 1.000 [1.000, 1.000] |"
        in (tmp_path / "fig" / "visitation.md").read_text()
    )
    assert coverage_summary(tmp_path / "fig" / "visitation.json", "narrow").endswith("| 0.000 [0.000, 0.000] |")
    # a run with too few steps is named relative to the output folder, not by its absolute path
    _maze_run(tmp_path / "runs", "short", 0, walk[:15], learning_starts=10)
    main(["maze-visitation", str(tmp_path / "runs"), "-o", str(tmp_path / "fig"), "--steps", "10", "30"])
    text = (tmp_path / "fig" / "visitation.md").read_text()
    assert "Skipped (fewer than 30 steps after the warm-up): ../runs/short/omnet/PointMaze2D-v0_1" in text
    assert str(tmp_path) not in text


def test_trajectories_command_draws_each_subnet_within_the_walls(tmp_path):
    folder = tmp_path / "omnet" / "PointMaze2D-v0_1"
    folder.mkdir(parents=True)
    model = sb3_omnet.OMNetSAC("MlpPolicy", "PointMaze2D-v0", buffer_size=1000, seed=3)
    model.save(folder / "rl_model_0_steps.zip")
    paths = subnet_paths(model)
    assert paths.shape == (5, 51, 2)
    assert np.allclose(paths[:, 0], START)
    assert len({tuple(np.round(p[-1], 4)) for p in paths}) == 5  # five subnets, five different paths
    for path in paths:  # no step of any path passes through a wall
        for a, b in itertools.pairwise(path):
            assert first_wall_hit(a, (b - a) * 0.999, WALLS) == 1.0 or np.allclose(a, b)
    main(["trajectories", str(folder), "-o", str(tmp_path / "fig")])
    data = json.loads((tmp_path / "fig" / "trajectories.json").read_text())
    assert list(data) == ["0"] and np.allclose(data["0"]["paths"], paths)
    assert data["0"]["checkpoint"] == "../omnet/PointMaze2D-v0_1/rl_model_0_steps.zip"  # relative to the output folder
    assert (tmp_path / "fig" / "trajectories.png").is_file()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["plot", "/nonexistent"], "no such folder"),
        (["maze-visitation", "."], "no runs"),
        (["trajectories", "."], "not a run folder"),
    ],
)
def test_bad_inputs_exit_with_one_line(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


def test_position_recorder_saves_reached_positions_and_continues_after_a_resume(tmp_path):
    from sb3_omnet.callbacks.positions import PositionRecorder

    model = sb3_omnet.OMNetSAC("MlpPolicy", "PointMaze2D-v0", learning_starts=1000, buffer_size=1000, seed=0)
    model.learn(60, callback=PositionRecorder(str(tmp_path), save_freq=25))  # 50-step episodes: one ends at step 50
    with np.load(tmp_path / "positions.npz") as data:
        assert data["positions"].shape == (60, 1, 2) and list(data["timesteps"]) == list(range(1, 61))
        assert int(data["learning_starts"]) == 1000
        first = data["positions"].copy()
    assert np.allclose(first[49, 0], model.replay_buffer.next_observations[49, 0])  # the terminal position, not the reset
    assert not np.allclose(first[49, 0], START)
    model.learn(20, callback=PositionRecorder(str(tmp_path)), reset_num_timesteps=False)
    with np.load(tmp_path / "positions.npz") as data:
        assert list(data["timesteps"]) == list(range(1, 81)) and np.allclose(data["positions"][:60], first)


@pytest.fixture
def kept_figures(monkeypatch) -> list:
    """The figures the plotting functions draw, kept open instead of saved (closed afterwards)."""
    from sb3_omnet.analysis import figures

    kept: list = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, out, name: kept.append(fig) or [])
    yield kept
    for fig in kept:
        figures.plt.close(fig)


def test_the_learning_curves_draw_a_published_number_on_its_env_only(tmp_path, kept_figures):
    """`plot --published Hopper-v4=3517`: Hopper's panel has the number (dashed) and the rule's 0.9 threshold (dotted)."""
    from sb3_omnet.analysis import figures

    for env in ("Ant-v4", "Hopper-v4"):
        _run(tmp_path, "omnet", "omnet", env, 0, [[1500.0, 1500.0], [2500.0, 2500.0]])
    figures.plot_learning_curves(group_runs(find_runs(tmp_path)), tmp_path, {"Hopper-v4": 3517.0})
    panels = {ax.get_title(): ax for ax in kept_figures[0].axes}
    flat = {title: sorted((line.get_linestyle(), line.get_ydata()[0]) for line in ax.lines if line.get_linestyle() != "-")
            for title, ax in panels.items()}  # fmt: skip
    assert flat["Ant-v4"] == []
    assert flat["Hopper-v4"] == [("--", 3517.0), (":", pytest.approx(0.9 * 3517))]
    assert "published 3517" in [text.get_text() for text in panels["Hopper-v4"].get_legend().get_texts()]
    ticks = panels["Hopper-v4"].xaxis.get_major_formatter()
    assert [ticks(steps, 0) for steps in (0, 2500, 125_000)] == ["0", "2.5K", "125K"]  # six digits would run together


@pytest.mark.parametrize("n_labels", [1, 2, 6])
def test_the_aggregate_figures_title_clears_its_panels_titles(tmp_path, kept_figures, n_labels):
    """With few labels the figure is short: its title must still sit above the IQM / mean / optimality gap titles."""
    from sb3_omnet.analysis import figures

    kept = kept_figures
    aggregates = {f"label{i}": {"iqm": [0.5, 0.4, 0.6], "mean": [0.5, 0.4, 0.6], "optimality_gap": [0.5, 0.4, 0.6]}
                  for i in range(n_labels)}  # fmt: skip
    profiles = {label: np.ones((3, 5)) for label in aggregates}
    figures.plot_statistics(aggregates, profiles, np.linspace(0, 1, 5), {}, None, tmp_path,
                            scale="a fixed scale (G - random) / (REDQ's published final return - random)")  # fmt: skip
    fig = kept[0]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    title = fig._suptitle.get_window_extent(renderer)
    panel_tops = {ax.get_title(): ax.title.get_window_extent(renderer).y1 for ax in fig.axes}
    assert all(title.y0 >= top for top in panel_tops.values()), (title.y0, panel_tops)


@pytest.mark.parametrize("figure", ["learning_curves", "value_bias"])
def test_a_panels_axis_label_clears_its_neighbours(tmp_path, kept_figures, figure):
    """One panel per env side by side: no panel's y label may run into the panel on its left, nor past the figure."""
    from sb3_omnet.analysis import figures

    kept = kept_figures
    envs = ["Ant-v4", "Hopper-v4", "Walker2d-v4"]
    steps = np.array([10000.0, 20000.0, 30000.0])
    if figure == "learning_curves":
        for env in envs:
            for seed in (0, 1):
                _run(tmp_path, "omnet", "omnet", env, seed, [[1500.0, 1500.0], [2500.0, 2500.0], [3500.0, 3500.0]])
        figures.plot_learning_curves(group_runs(find_runs(tmp_path)), tmp_path)
    else:
        figures.plot_value_bias({("omnet", env): (steps, np.array([[0.5, 1.25, 1.5], [0.25, 0.75, 1.0]])) for env in envs},
                                tmp_path)  # fmt: skip
    fig = kept[0]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    axes = sorted(fig.axes, key=lambda ax: ax.get_position().x0)
    labels = [ax.yaxis.label.get_window_extent(renderer) for ax in axes]
    spine_right = [ax.get_window_extent(renderer).x1 for ax in axes]
    height = fig.bbox.height
    for i in range(1, len(axes)):
        assert labels[i].x0 >= spine_right[i - 1], (figure, i, labels[i].x0, spine_right[i - 1])
    assert all(label.y0 >= 0 and label.y1 <= height for label in labels), (figure, [(lb.y0, lb.y1) for lb in labels], height)
