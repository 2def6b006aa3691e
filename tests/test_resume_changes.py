"""Loading a saved model with changed hyperparameters (sb3_omnet.core.resume): each changed key takes effect in the
update rules of the loaded model, or the load stops with one line naming the key and why; unchanged keys change
nothing; the command line's --resume takes -params the same way, and refuses policy_kwargs in one line."""

import shutil

import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env

from sb3_omnet import REDQ, OMNetSAC
from tests.test_cli import TINY, cli

SMALL = dict(learning_starts=50, gradient_steps=2, batch_size=16, policy_delay=2, policy_kwargs=dict(net_arch=[16]), seed=0)


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    path = tmp_path_factory.mktemp("resume") / "omnet.zip"
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", **SMALL)
    model.learn(100)
    model.save(path)
    return path


@pytest.mark.parametrize("name", ["n_updated_subnets", "n_updated_members"])  # the paper's name, the core's
def test_the_papers_name_trains_that_many_subnets_per_gradient_step(saved, name):
    model = OMNetSAC.load(saved, env=make_vec_env("Pendulum-v1"), **{name: 3})
    assert model.n_updated_members == 3 and model.loaded_changes == {"n_updated_members": (1, 3)}
    before = model.critic_update_counts.sum().item()
    model.learn(10, reset_num_timesteps=False)
    assert model.critic_update_counts.sum().item() - before == 10 * 2 * 3  # env steps x gradient steps x subnets


def test_a_number_for_ent_coef_replaces_the_learned_coefficient(saved):
    model = OMNetSAC.load(saved, env=make_vec_env("Pendulum-v1"), ent_coef=0.05)
    assert model.log_ent_coef is None and model.ent_coef_optimizer is None
    model.learn(10, reset_num_timesteps=False)
    assert model._ent_coef().item() == pytest.approx(0.05)
    resaved = saved.with_name("fixed.zip")
    model.save(resaved)
    assert OMNetSAC.load(resaved)._ent_coef().item() == pytest.approx(0.05)


def test_a_learned_ent_coef_starts_from_its_initial_value_on_a_fixed_one(saved):
    fixed = saved.with_name("fixed_first.zip")
    OMNetSAC.load(saved, ent_coef=0.05).save(fixed)
    model = OMNetSAC.load(fixed, env=make_vec_env("Pendulum-v1"), ent_coef="auto_0.2")
    assert model._ent_coef().item() == pytest.approx(0.2) and model.ent_coef_optimizer is not None
    model.learn(10, reset_num_timesteps=False)
    assert model._ent_coef().item() != pytest.approx(0.2)  # learned: its optimizer moved it


def test_target_entropy_and_learning_rate_take_effect(saved):
    model = OMNetSAC.load(saved, env=make_vec_env("Pendulum-v1"), target_entropy=0.0, learning_rate=1e-3)
    model.learn(10, reset_num_timesteps=False)
    assert model.target_entropy == 0.0
    assert [g["lr"] for g in model.critic.optimizer.param_groups] == [1e-3]


def test_unchanged_keys_change_nothing(saved):
    model = OMNetSAC.load(saved, learning_rate=3e-4, target_entropy="auto", train_freq=1, ent_coef="auto",
                          policy_kwargs=dict(net_arch=[16]))  # fmt: skip
    assert model.loaded_changes == {}
    original = OMNetSAC.load(saved)
    assert th.equal(model.log_ent_coef, original.log_ent_coef)


REFUSED = "cannot change on resume of a saved OMNetSAC"


@pytest.mark.parametrize(
    "change,message",
    [
        (dict(policy_kwargs=dict(net_arch=[8])), f"policy_kwargs {REFUSED} (net_arch=[16] -> [8])"),
        (dict(buffer_size=10), f"buffer_size {REFUSED} (1000000 -> 10): the replay buffer"),
        (dict(use_sde=True), "use_sde cannot change on resume"),
        (dict(actor_q_reduction="min"), "actor_q_reduction is fixed by OMNetSAC"),
        (dict(bogus=1), "bogus is not a hyperparameter of OMNetSAC"),
        (dict(n_updated_subnets=9), "n_updated_members=9 is not allowed: the critic has 5 subnets"),
        (dict(n_updated_members=9), "n_updated_members=9 is not allowed: the critic has 5 subnets"),
        (dict(ent_coef=-1), "ent_coef=-1 is not allowed"),
    ],
)
def test_a_change_that_cannot_take_effect_is_one_line_naming_it(saved, change, message):
    with pytest.raises(ValueError) as error:
        OMNetSAC.load(saved, **change)
    assert message in str(error.value) and "\n" not in str(error.value)


def test_redqs_name_for_the_target_critics_is_mapped(tmp_path):
    model = REDQ("MlpPolicy", "Pendulum-v1", **{**SMALL, "policy_kwargs": dict(net_arch=[16], n_critics=4)})
    model.save(tmp_path / "redq.zip")
    loaded = REDQ.load(tmp_path / "redq.zip", n_target_critics=3)
    assert loaded.n_target_members == 3 and loaded.loaded_changes == {"n_target_members": (2, 3)}


def test_the_command_lines_resume_takes_changed_params_and_refuses_policy_kwargs(tmp_path):
    args = ["train", "--algo", "omnet", "--env", "Pendulum-v1", "-f", "logs", "--eval-freq", "-1", "--seed", "0"]
    cli(*args, "-n", "200", "--save-freq", "200", *TINY, cwd=tmp_path)
    checkpoint = tmp_path / "logs" / "omnet" / "Pendulum-v1_1" / "rl_model_200_steps.zip"
    shutil.copy(checkpoint, tmp_path / "copy.zip")
    result = cli(*args, "-n", "300", "--resume", str(checkpoint), *TINY, "n_updated_subnets:5", "ent_coef:0.05", cwd=tmp_path)
    assert "Resuming with changed hyperparameters: n_updated_members 1 -> 5, ent_coef 'auto' -> 0.05" in result.stdout
    model = OMNetSAC.load(tmp_path / "logs" / "omnet" / "Pendulum-v1_1" / "Pendulum-v1.zip")
    assert model.n_updated_members == 5 and model.log_ent_coef is None and model._ent_coef().item() == pytest.approx(0.05)
    refused = cli(*args, "-n", "300", "--resume", str(checkpoint), *TINY[:-1], "policy_kwargs:dict(net_arch=[8])",
                  cwd=tmp_path, check=False)  # fmt: skip
    lines = refused.stderr.strip().splitlines()
    assert refused.returncode == 2 and len(lines) == 1 and "policy_kwargs cannot change on resume" in lines[0]
