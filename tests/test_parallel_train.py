"""rl_zoo3's ParallelTrainCallback with this package's algorithms: from the command line, and what reaches the model."""

import pytest
import torch as th

from sb3_omnet import ALGORITHMS, OMNetSAC
from sb3_omnet.common.parallel_train import ParallelTrainCallback
from tests.test_cli import cli

CORE = ["omnet", "sac20", "sinsac", "redq", "droq", "sindroq"]
# the command's run of the variants that share another's training code (SAC-20's two critics, DroQ's dropout) is slow
COMMAND_ALGOS = [pytest.param(a, marks=pytest.mark.slow) if a in ("sac20", "sinsac", "sindroq") else a for a in CORE]
ZOO_CALLBACK = "callback:'rl_zoo3.callbacks.ParallelTrainCallback'"


@pytest.mark.parametrize("algo", COMMAND_ALGOS)
def test_rl_zoo3_parallel_train_command_runs_every_core_algorithm(tmp_path, algo):
    # as rl_zoo3's test_parallel_train: -n 1000 on Pendulum-v1, with a learning start that makes it train
    cli("train", "--algo", algo, "--env", "Pendulum-v1", "-n", "1000", "--seed", "0", "-f", "logs", "--eval-freq", "-1",
        "-params", "learning_starts:200", "batch_size:32", "policy_kwargs:dict(net_arch=[16, 16])", ZOO_CALLBACK,
        cwd=tmp_path)  # fmt: skip
    (run,) = (tmp_path / "logs" / algo).glob("Pendulum-v1_*")
    model = ALGORITHMS[algo].load(run / "Pendulum-v1.zip")  # what is saved is the training copy, of the model's class
    assert type(model) is ALGORITHMS[algo] and model._n_updates > 0
    assert model.critic_update_counts.sum() > 0


@pytest.mark.parametrize("algo", ["srsac", "srsinsac"])
def test_algorithms_that_reset_their_networks_get_a_one_line_error(tmp_path, algo):
    result = cli("train", "--algo", algo, "--env", "Pendulum-v1", "-n", "300", "-f", "logs", "-params", ZOO_CALLBACK,
                 cwd=tmp_path, check=False)  # fmt: skip
    assert result.returncode == 2 and "cannot train" in result.stderr and "resets" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("algo", [*CORE, "crossq", *(pytest.param(a, marks=pytest.mark.slow) for a in ("sac", "tqc"))])
def test_the_training_copy_is_the_models_class_and_its_parameters_reach_the_model(algo):
    th.manual_seed(0)
    model = ALGORITHMS[algo]("MlpPolicy", "Pendulum-v1", learning_starts=100, batch_size=32, seed=0,
                             policy_kwargs={"net_arch": [16, 16]})  # fmt: skip
    before = {name: value.clone() for name, value in model.policy.state_dict().items()}
    callback = ParallelTrainCallback(gradient_steps=40)  # two actor updates at the policy delay of 20
    model.learn(300, callback=callback)
    copy = callback._model
    assert type(copy) is type(model)
    assert model._n_updates == 0 < copy._n_updates  # the collecting model does no gradient steps of its own
    after = model.policy.state_dict()
    assert all(th.equal(after[name], value) for name, value in copy.policy.state_dict().items())  # the last ones too
    changed = {name for name in before if not th.equal(before[name], after[name])}
    assert any("critic" in name for name in changed) and any("actor" in name for name in changed)
    if isinstance(model, OMNetSAC):  # masks are kept, not redrawn by the copy
        assert not any("masks" in name for name in changed)


def test_a_run_that_never_trains_ends_without_error():
    model = ALGORITHMS["omnet"]("MlpPolicy", "Pendulum-v1", learning_starts=1000, policy_kwargs={"net_arch": [16, 16]})
    callback = ParallelTrainCallback()
    model.learn(50, callback=callback)
    assert callback.process is None
