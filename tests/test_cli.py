"""The real command line, in subprocesses: train, evaluations, TensorBoard dashboard, resume, enjoy, errors."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch as th
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sb3_omnet import OMNetSAC
from sb3_omnet.common.checkpoints import AtomicCheckpointCallback, atomic_write
from sb3_omnet.common.tensorboard import LAYOUT

TINY = [
    "-params",
    "learning_starts:100",
    "gradient_steps:2",
    "policy_delay:2",
    "batch_size:32",
    "policy_kwargs:dict(net_arch=[16, 16])",
]


def cli(*args, cwd, check=True):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_omnet", *args], cwd=cwd, capture_output=True, text=True, timeout=600,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
    )  # fmt: skip
    if check and result.returncode != 0:
        raise AssertionError(f"exit {result.returncode}\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return result


def train_args(n, *extra):
    return ["train", "--algo", "omnet", "--env", "Pendulum-v1", "-n", str(n), "--seed", "0", "-tb", "runs", "--eval-freq",
            "100", "--eval-episodes", "1", "--save-freq", "200", "--log-interval", "1", *TINY, *extra]  # fmt: skip


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    cli(*train_args(400), cwd=folder)
    return folder


def test_train_writes_model_evaluations_checkpoints_and_tensorboard(trained):
    run = trained / "logs" / "omnet" / "Pendulum-v1_1"
    model = OMNetSAC.load(run / "Pendulum-v1.zip")
    assert model.num_timesteps == 400 and model.critic.n_members == 5
    evaluations = np.load(run / "evaluations.npz")
    assert list(evaluations["timesteps"]) == [100, 200, 300, 400] and evaluations["results"].shape == (4, 1)
    assert (run / "rl_model_200_steps.zip").is_file() and (run / "rl_model_400_steps.zip").is_file()
    buffers = sorted(p.name for p in run.glob("rl_model_replay_buffer_*"))
    assert buffers == ["rl_model_replay_buffer_400_steps.pkl"]  # only the newest buffer is kept
    assert not list(run.glob("*.tmp"))

    (events,) = (trained / "runs" / "Pendulum-v1").glob("omnet_Pendulum-v1_1_1/events.out.tfevents.*")
    accumulator = EventAccumulator(str(events))
    accumulator.Reload()
    tags = set(accumulator.Tags()["scalars"])
    for tag in (
        "rollout/ep_rew_mean",
        "eval/mean_reward",
        "train/critic_loss",
        "train/actor_loss",
        "train/ent_coef",
        "train/q_std",
        "train/entropy",
        "train/target_entropy",
        "train/action_std",
        "train/saturated_actions",
        "train/q_grad_norm",
        "train/q_grad_ratio",
        "train/q_grad_cosine",
        "time/grad_steps_per_sec",
        "subnets/critic_updates_0",
        "subnets/rollout_episodes_0",
    ):
        assert tag in tags, tag  # fmt: skip
    # the custom-scalars layout, as TensorBoard's plugin reads it back
    from tensorboard.plugins.custom_scalar import layout_pb2, metadata

    (layout_event,) = [t for t in accumulator.Tags()["tensors"] if t == metadata.CONFIG_SUMMARY_TAG]
    layout = layout_pb2.Layout()
    layout.ParseFromString(accumulator.Tensors(layout_event)[0].tensor_proto.string_val[0])
    assert [c.title for c in layout.category] == list(LAYOUT)
    charts = {chart.title: list(chart.multiline.tag) for c in layout.category for chart in c.chart}
    assert charts["critic subnet (or member) updates"] == [r"(subnets|members)/critic_updates_\d+"]


def test_diagnose_reports_each_checkpoint_on_its_replay_buffer(trained, tmp_path):
    import json

    from sb3_omnet.analysis.diagnose import buffer_observations, model_diagnostics

    run = trained / "logs" / "omnet" / "Pendulum-v1_1"
    result = cli("diagnose", str(run), "--n", "64", "-o", str(tmp_path), "--labels", "omnet-0", cwd=trained)
    assert "| 200 | omnet-0 |" in result.stdout and "| 400 | omnet-0 |" in result.stdout
    data = json.loads((tmp_path / "diagnostics.json").read_text())["omnet-0"]
    assert list(data) == ["200", "400"]
    evaluations = np.load(run / "evaluations.npz")
    assert data["400"]["eval/mean_reward"] == pytest.approx(float(evaluations["results"][-1].mean()))
    # the same numbers computed by hand: the checkpoint's model on the first 200 transitions of the final buffer
    model = OMNetSAC.load(run / "rl_model_400_steps.zip", device="cpu")
    model.load_replay_buffer(run / "rl_model_replay_buffer_400_steps.pkl")
    rng = np.random.default_rng(0)
    first = buffer_observations(model.replay_buffer, 200, 64, rng)
    drawn = np.random.default_rng(0).integers(200, size=64)
    assert th.equal(first, th.as_tensor(model.replay_buffer.observations[:200, 0][drawn]))
    second = buffer_observations(model.replay_buffer, 400, 64, rng)
    th.manual_seed(0)
    expected = model_diagnostics(model, second)
    for key, value in expected.items():
        assert data["400"][key] == pytest.approx(value, rel=1e-5), key
    assert data["400"]["train/target_entropy"] == -1.0 and 0 < data["400"]["train/q_grad_ratio"] <= 1
    failed = cli("diagnose", str(run), "--steps", "300", cwd=trained, check=False)
    assert failed.returncode == 2 and "no checkpoint at env steps [300]" in failed.stderr
    both = [str(run), str(run), "--labels", "a", "b", "--steps", "400", "--n", "8", "-o", str(tmp_path)]
    two = cli("diagnose", *both, cwd=trained)
    assert "| 400 | a |" in two.stdout and "| 400 | b |" in two.stdout
    # without --labels a run is named as given (relative), or relative to the output folder (absolute)
    cli("diagnose", str(run), "logs/omnet/Pendulum-v1_1", "--steps", "400", "--n", "8", "-o", str(tmp_path / "d"), cwd=trained)
    labels = list(json.loads((tmp_path / "d" / "diagnostics.json").read_text()))
    assert labels == [os.path.relpath(run, tmp_path / "d"), "logs/omnet/Pendulum-v1_1"]
    failed = cli("diagnose", str(run), str(run), "--algo", "omnet", "sac20", "omnet", cwd=trained, check=False)
    assert failed.returncode == 2 and "--algo: give one value per run (2)" in failed.stderr
    # --append keeps the runs already in the output folder (their folders may be gone); a run given again is replaced
    kept = json.loads((tmp_path / "diagnostics.json").read_text())
    kept["gone"] = kept.pop("b")
    (tmp_path / "diagnostics.json").write_text(json.dumps(kept))
    again = [str(run), "--labels", "a", "--steps", "200", "--n", "8", "-o", str(tmp_path), "--append"]
    table = cli("diagnose", *again, cwd=trained).stdout
    assert "| 200 | a |" in table and "| 400 | a |" not in table and "| 400 | gone |" in table
    assert json.loads((tmp_path / "diagnostics.json").read_text())["gone"] == kept["gone"]
    assert (tmp_path / "diagnostics.md").read_text().strip() == table.strip()


def test_value_bias_measures_each_checkpoint_afterwards(trained, tmp_path):
    import shutil

    import gymnasium as gym
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import DummyVecEnv

    from sb3_omnet.analysis.runs import find_runs, value_bias_curves
    from sb3_omnet.callbacks.value_bias import ValueBiasCallback

    run = tmp_path / "logs" / "omnet" / "Pendulum-v1_1"
    shutil.copytree(trained / "logs" / "omnet" / "Pendulum-v1_1", run)
    result = cli("value-bias", str(run), "--n-pairs", "50", "--seed", "3", "-o", str(tmp_path / "out"), cwd=tmp_path)
    assert "| 200 | " in result.stdout and "| 400 | " in result.stdout
    written = np.load(run / "value_bias.npz")
    assert list(written["timesteps"]) == [200.0, 400.0]
    # the first measurement by hand: the 200-step checkpoint (not the final model), on the run's env, seed 3 + 0
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
    model = OMNetSAC.load(run / "rl_model_200_steps.zip", env=env, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))
    callback = ValueBiasCallback(env, n_pairs=50, seed=3)
    callback.init_callback(model)
    callback.num_timesteps = 200
    th.manual_seed(3)
    expected = callback.measure()
    for key, value in expected.items():
        assert written[key][0] == pytest.approx(value, rel=1e-6), key
    # the file is the one the callback writes: sb3-omnet plot draws it
    (curve,) = value_bias_curves(find_runs(str(tmp_path / "logs"))).values()
    assert list(curve[0]) == [200.0, 400.0] and curve[1].shape == (1, 2)
    again = cli("value-bias", str(run), "--n-pairs", "50", cwd=tmp_path, check=False)
    assert again.returncode == 2 and "value_bias.npz exists" in again.stderr
    assert cli("value-bias", str(run), "--n-pairs", "50", "--steps", "400", "--overwrite", cwd=tmp_path).returncode == 0
    assert list(np.load(run / "value_bias.npz")["timesteps"]) == [400.0]


def test_enjoy_loads_the_trained_agent(trained):
    result = cli("enjoy", "--algo", "omnet", "--env", "Pendulum-v1", "-f", "logs", "--exp-id", "1", "-n", "20", "--no-render",
                 cwd=trained)  # fmt: skip
    assert "Loading" in result.stdout


def test_resume_continues_counters_curves_and_evaluations(tmp_path):
    # the first attempt got past its last checkpoint (200) before it stopped, as a crashed run does
    cli(*train_args(300), cwd=tmp_path)
    run = tmp_path / "logs" / "omnet" / "Pendulum-v1_1"
    first_attempt = np.load(run / "evaluations.npz")["results"][:, 0]
    result = cli(*train_args(400, "--resume", str(run / "rl_model_200_steps.zip")), cwd=tmp_path)
    assert "rl_model_replay_buffer_200_steps.pkl" in result.stdout
    model = OMNetSAC.load(run / "Pendulum-v1.zip")
    assert model.num_timesteps == 400 and model._n_updates == (400 - 100) * 2
    # the evaluation at 300 is the resumed run's, the interrupted attempt's one is dropped
    evaluations = np.load(run / "evaluations.npz")
    assert list(evaluations["timesteps"]) == [100, 200, 300, 400]
    assert list(evaluations["results"][:2, 0]) == list(first_attempt[:2])
    assert [p.name for p in (tmp_path / "logs" / "omnet").iterdir()] == ["Pendulum-v1_1"]  # resumed in place
    (events_dir,) = (tmp_path / "runs" / "Pendulum-v1").iterdir()  # the same TensorBoard run continues
    assert len(list(events_dir.glob("events.out.tfevents.*"))) == 2
    accumulator = EventAccumulator(str(events_dir))  # reads both files, as TensorBoard does
    accumulator.Reload()
    points = accumulator.Scalars("eval/mean_reward")
    assert [e.step for e in points] == [100, 200, 300, 400]  # the first attempt's 300 is hidden
    assert [e.value for e in points] == pytest.approx(list(evaluations["results"].mean(axis=1)))


@pytest.mark.parametrize(
    "args,message",
    [
        (["train", "--algo", "nope", "--env", "Pendulum-v1"], "unknown algorithm 'nope' (allowed: omnet, sac, sac20"),
        (["train", "--algo", "omnet", "--env", "Pendulm-v1"], "unknown environment 'Pendulm-v1'"),
        (["train", "--algo", "omnet", "--env", "Pendulum-v1", "-params", "bogus:1"], "hyperparameter 'bogus' is not accepted"),
        (["train", "--algo", "redq", "--env", "Pendulum-v1", "-params", "tau:2.0"], "tau=2.0 is not allowed"),
        (["train", "--algo", "omnet", "--env", "Pendulum-v1", "--resume", "missing.zip"], "not a checkpoint .zip file"),
        (["train", "--algo", "omnet", "--env", "Pendulum-v1", "-conf", "bad.yml"], "malformed hyperparameter file bad.yml"),
        (["enjoy", "--algo", "nope", "--env", "Pendulum-v1"], "unknown algorithm 'nope'"),
        (["enjoy", "--algo", "omnet", "--env", "Pendulum-v1", "-f", "nowhere"], "The nowhere/omnet folder was not found"),
        (["frobnicate"], "unknown command"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(tmp_path, args, message):
    (tmp_path / "bad.yml").write_text("Pendulum-v1:\n  policy: [unclosed\n")
    result = cli(*args, cwd=tmp_path, check=False)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in result.stderr + result.stdout


@pytest.mark.slow  # 45 s: two Optuna trials through rl_zoo3
def test_optuna_tuning_samples_omnet_parameters(tmp_path):
    result = cli("train", "--algo", "omnet", "--env", "Pendulum-v1", "-n", "200", "-optimize", "--n-trials", "2",
                 "--sampler", "random", "--pruner", "none", "--n-evaluations", "1", "--eval-episodes", "1",
                 "--no-optim-plots", *TINY[:-1], cwd=tmp_path)  # fmt: skip
    report = "\n".join(p.read_text() for p in (tmp_path / "logs" / "omnet").glob("report_*.csv"))
    assert "params_sparsity" in report and "params_subnets" in report, result.stdout[-2000:]


def test_atomic_write_keeps_the_previous_file_when_a_write_fails(tmp_path):
    target = tmp_path / "model.zip"
    target.write_bytes(b"good")

    def broken(path):
        Path(path).write_bytes(b"half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        atomic_write(broken, target)
    assert target.read_bytes() == b"good"


def test_checkpoint_holds_masks_optimizer_state_and_buffer(tmp_path):
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", learning_starts=50, gradient_steps=2, batch_size=16,
                     policy_kwargs=dict(net_arch=[16]), seed=0)  # fmt: skip
    callback = AtomicCheckpointCallback(save_freq=100, save_path=str(tmp_path))
    model.learn(100, callback=callback)
    loaded = OMNetSAC.load(tmp_path / "rl_model_100_steps.zip")
    loaded.load_replay_buffer(tmp_path / "rl_model_replay_buffer_100_steps.pkl")
    assert loaded.replay_buffer.size() == 100
    for key, value in model.policy.state_dict().items():
        assert th.equal(loaded.policy.state_dict()[key], value)
    saved_state = loaded.critic.optimizer.state_dict()["state"]
    assert saved_state and all(
        th.equal(saved_state[k]["exp_avg"], v["exp_avg"]) for k, v in model.critic.optimizer.state_dict()["state"].items()
    )


def _final_state(folder):
    return OMNetSAC.load(folder / "logs" / "omnet" / "Pendulum-v1_1" / "Pendulum-v1.zip").policy.state_dict()


def test_resume_at_an_episode_boundary_ends_exactly_like_the_uninterrupted_run(tmp_path):
    # Pendulum's episodes last 200 steps: the checkpoint at 200 is at an episode boundary
    args = ["--eval-freq", "-1"]
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    cli(*train_args(400, *args), cwd=tmp_path / "a")
    cli(*train_args(200, *args), cwd=tmp_path / "b")
    checkpoint = tmp_path / "b" / "logs" / "omnet" / "Pendulum-v1_1" / "rl_model_200_steps.zip"
    result = cli(*train_args(400, *args, "--resume", str(checkpoint)), cwd=tmp_path / "b")
    assert "exactly, at an episode boundary" in result.stdout
    uninterrupted, resumed = _final_state(tmp_path / "a"), _final_state(tmp_path / "b")
    for key in uninterrupted:
        assert th.equal(uninterrupted[key], resumed[key]), key


def test_a_run_killed_with_sigkill_resumes_from_its_last_complete_checkpoint(tmp_path):
    import signal
    import time

    from sb3_omnet.common.checkpoints import check_model_file, latest_checkpoint

    run = tmp_path / "logs" / "omnet" / "Pendulum-v1_1"
    command = [sys.executable, "-m", "sb3_omnet", *train_args(100_000, "--eval-freq", "-1")]
    command[command.index("--save-freq") + 1] = "10"  # a checkpoint every 10 steps: kills often land mid-write
    process = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 240
        while len(list(run.glob("rl_model_*_steps.zip"))) < 16 and time.time() < deadline:  # past the warm-up
            time.sleep(0.05)
        time.sleep(np.random.default_rng().uniform(0, 0.5))
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    for path in run.glob("rl_model_*_steps.zip"):  # no half-written file stands under a checkpoint's name
        check_model_file(path)
    newest = latest_checkpoint(run)
    assert newest is not None
    steps = int(newest.name.split("_")[2])
    cli(*train_args(steps + 30, "--eval-freq", "-1", "--resume", str(run)), cwd=tmp_path)
    assert OMNetSAC.load(run / "Pendulum-v1.zip").num_timesteps == steps + 30


def test_rl_zoo3_plotting_reads_our_runs(tmp_path):
    for seed in ("0", "1"):  # rl_zoo3's statistics need two runs or more
        cli("train", "--algo", "omnet", "--env", "Pendulum-v1", "-n", "300", "--seed", seed, "--eval-freq", "100",
            "--eval-episodes", "2", *TINY, cwd=tmp_path)  # fmt: skip
    result = subprocess.run(
        [sys.executable, "-m", "rl_zoo3.cli", "all_plots", "-a", "omnet", "-e", "Pendulum-v1", "-f", "logs", "--no-display",
         "-o", str(tmp_path / "plot")],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, env={**os.environ, "MPLBACKEND": "Agg"},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Pendulum-v1" in result.stdout and (tmp_path / "plot.pkl").is_file()
    # its rliable statistics on our runs (rl_zoo3 normalizes only the envs it knows; ours keep their raw scores)
    result = subprocess.run(
        [sys.executable, "-m", "rl_zoo3.cli", "plot_from_file", "-i", str(tmp_path / "plot.pkl"), "--rliable", "--versus",
         "-o", str(tmp_path / "rliable")],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, env={**os.environ, "MPLBACKEND": "Agg"},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Computing bootstrap CI" in result.stdout and (tmp_path / "rliable").stat().st_size > 0, result.stdout[-2000:]


def test_resume_with_other_eval_episodes_is_a_usage_error(tmp_path):
    import gymnasium as gym
    from stable_baselines3.common.callbacks import EvalCallback

    from sb3_omnet.zoo.exp_manager import UsageError, _restore_evaluations

    path = tmp_path / "evaluations.npz"
    np.savez(path, timesteps=np.array([100]), results=np.zeros((1, 3)), ep_lengths=np.ones((1, 3)))
    callback = EvalCallback(gym.make("Pendulum-v1"), n_eval_episodes=2)
    with pytest.raises(UsageError, match="--eval-episodes 2 does not match the 3"):
        _restore_evaluations(callback, str(path), up_to=100)


@pytest.mark.parametrize(
    "command,module,extra",
    [(["record-video", "--algo", "omnet", "--env", "Pendulum-v1"], "moviepy", "video"),
     (["plot", "runs", "-o", "figures"], "seaborn", "plots")],
)  # fmt: skip
def test_a_missing_optional_package_is_one_line_naming_its_extra(tmp_path, monkeypatch, capsys, command, module, extra):
    from sb3_omnet import cli as cli_module
    from sb3_omnet.cli import analysis as commands

    monkeypatch.setitem(sys.modules, module, None)  # as if not installed: importing it raises ModuleNotFoundError
    if command[0] == "plot":  # a command that imports the package on its way
        monkeypatch.setattr(commands, "plot", lambda argv: __import__(module))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_info:
        cli_module.main(command)
    assert exit_info.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and f"needs the optional package {module!r}" in lines[0] and f"sb3-omnet[{extra}]" in lines[0]


def test_a_plain_install_has_what_the_readme_sweep_needs():
    """README: `pip install -e .`, then `sb3-omnet sweep main -f sweeps/main`: Ray (and the trial lock) come with it."""
    from importlib.metadata import requires

    plain = {r.split(";")[0].split(">")[0].split("=")[0].strip() for r in requires("sb3-omnet") or [] if "extra ==" not in r}
    assert {"ray", "filelock"} <= plain
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert "pip install -e . " in readme and "sb3-omnet sweep main -f sweeps/main" in readme


@pytest.mark.parametrize("algo", ["crossq", "tqc"])
def test_sb3_contrib_baselines_train_from_our_hyperparameter_files(tmp_path, algo):
    from sb3_omnet.analysis.flops import flops_of_preset
    from sb3_omnet.presets import PAPER_ENVS, paper_hyperparams

    cli("train", "--algo", algo, "--env", "Pendulum-v1", "-n", "150", "--seed", "0", "-f", "logs", "--eval-freq", "100",
        "--eval-episodes", "1", "-params", "learning_starts:100", "batch_size:16", "policy_kwargs:dict(net_arch=[16, 16])",
        cwd=tmp_path)  # fmt: skip
    (run,) = (tmp_path / "logs" / algo).glob("Pendulum-v1_*")
    assert (run / "Pendulum-v1.zip").is_file() and (run / "evaluations.npz").is_file()
    for env in PAPER_ENVS:  # every paper env has an entry (the sources are in the file's header)
        assert paper_hyperparams(algo, env)["learning_starts"] in (5000, 10000)
    assert flops_of_preset(algo, "Pendulum-v1") > 0


def test_push_to_hub_and_load_from_hub_without_a_network(trained, tmp_path, monkeypatch):
    """rl_zoo3's Hub commands with our algorithm: what the Hub would get, and a model loaded back that enjoy runs.
    Only the Hub's network calls are replaced (a local folder plays the Hub)."""
    import shutil

    import huggingface_hub
    import huggingface_sb3
    import requests

    from sb3_omnet import cli as cli_module

    remote = tmp_path / "hub-remote"

    class FakeApi:
        def __init__(self, *args, **kwargs):
            pass

        def create_repo(self, repo_id, **kwargs):
            return f"https://huggingface.co/{repo_id}"

        def snapshot_download(self, repo_id, local_dir, **kwargs):
            Path(local_dir).mkdir(parents=True, exist_ok=True)

        def upload_folder(self, repo_id, folder_path, **kwargs):
            shutil.copytree(folder_path, remote / repo_id, dirs_exist_ok=True)

    monkeypatch.setattr(huggingface_hub, "HfApi", FakeApi)

    def download(repo_id, filename):  # as the Hub answers: a missing file is an HTTP error (404)
        path = remote / repo_id / filename
        if not path.is_file():
            raise requests.exceptions.HTTPError(f"404: {filename}")
        return str(path)

    monkeypatch.setattr(huggingface_sb3, "load_from_hub", download)
    monkeypatch.chdir(trained)
    cli_module.main(["push-to-hub", "--algo", "omnet", "--env", "Pendulum-v1", "-f", "logs", "--exp-id", "1", "-orga", "me",
                     "--no-render"])  # fmt: skip
    repo = remote / "me" / "omnet-Pendulum-v1"
    for name in ("omnet-Pendulum-v1.zip", "config.yml", "args.yml", "env_kwargs.yml", "train_eval_metrics.zip", "README.md"):
        assert (repo / name).is_file(), name
    card = (repo / "README.md").read_text()
    assert "OMNetSAC" in card and "sb3-omnet load-from-hub --algo omnet --env Pendulum-v1 -orga me" in card
    assert "rl_zoo3.load_from_hub" not in card and "pip install sb3-omnet" in card

    cli_module.main(
        ["load-from-hub", "--algo", "omnet", "--env", "Pendulum-v1", "-f", str(tmp_path / "shared"), "-orga", "me"]
    )
    (run,) = (tmp_path / "shared" / "omnet").glob("Pendulum-v1_*")
    loaded = OMNetSAC.load(run / "Pendulum-v1.zip")
    original = OMNetSAC.load(trained / "logs" / "omnet" / "Pendulum-v1_1" / "Pendulum-v1.zip")
    for key, value in original.policy.state_dict().items():
        assert th.equal(loaded.policy.state_dict()[key], value), key
    cli("enjoy", "--algo", "omnet", "--env", "Pendulum-v1", "-f", str(tmp_path / "shared"), "--exp-id", "1", "-n", "20",
        "--no-render", cwd=tmp_path)  # fmt: skip


def test_track_logs_our_scalars_to_weights_and_biases_offline(tmp_path):
    """rl_zoo3's --track, in W&B's offline mode: the run's record log holds our scalars, the custom ones included."""
    pytest.importorskip("wandb")
    env = {"WANDB_MODE": "offline", "WANDB_DIR": str(tmp_path), "WANDB_SILENT": "true"}
    result = subprocess.run(
        [sys.executable, "-m", "sb3_omnet", *train_args(300, "--track", "--wandb-project-name", "sb3-omnet-test")],
        cwd=tmp_path, capture_output=True, text=True, timeout=600, env={**os.environ, "PYTHONWARNINGS": "ignore", **env},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-3000:]
    (log,) = (tmp_path / "wandb").glob("offline-run-*/run-*.wandb")  # protobuf records: the keys are plain bytes
    records = log.read_bytes()
    for key in ("rollout/ep_rew_mean", "train/critic_loss", "train/entropy", "train/q_grad_norm", "subnets/actor_updates_0"):
        assert key.encode() in records, key
    assert b"sb3-omnet-test" in records  # the project


def test_track_without_wandb_is_one_line_naming_the_extra(tmp_path, monkeypatch, capsys):
    from sb3_omnet import cli as cli_module

    monkeypatch.setitem(sys.modules, "wandb", None)
    with pytest.raises(SystemExit) as exit_info:
        cli_module.main(["train", "--algo", "omnet", "--env", "Pendulum-v1", "--track"])
    assert exit_info.value.code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "needs the optional package 'wandb'" in line and "sb3-omnet[track]" in line


def test_optuna_values_convert_through_rl_zoo3_then_into_our_policy_kwargs():
    from sb3_omnet.zoo import convert_params

    sampled = {"one_minus_gamma": 0.01, "batch_size_pow": 8, "learning_rate": 1e-3, "tau": 0.01, "net_arch": "big",
               "sparsity": 0.3, "subnets": 4}  # fmt: skip
    params = convert_params(sampled)
    assert params["gamma"] == pytest.approx(0.99) and params["batch_size"] == 256
    assert params["policy_kwargs"] == {"net_arch": [400, 300], "sparsity": 0.3, "subnets": 4}
    assert (params["learning_rate"], params["tau"]) == (1e-3, 0.01) and "one_minus_gamma" not in params
