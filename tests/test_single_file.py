"""examples/omnet_single_file.py, the reference reading of OMNet, against OMNetSAC.train."""

import importlib.util
import sys
from pathlib import Path

import pytest
import torch as th

from sb3_omnet import OMNetSAC
from tests.conftest import fill_buffer

PATH = Path(__file__).resolve().parents[1] / "examples" / "omnet_single_file.py"


def single_file():
    spec = importlib.util.spec_from_file_location("omnet_single_file", PATH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def copy_network(ours, theirs) -> None:
    """OMNetSAC's EnsembleMLP (weights, biases, masks, LayerNorm) into the single file's MaskedMLP."""
    with th.no_grad():
        for layer, linear in enumerate(ours.linears):
            theirs.weights[layer].copy_(linear.weight)
            theirs.biases[layer].copy_(linear.bias.view(-1))
            theirs.masks(layer).copy_(linear.subnet_masks.masks)
        for norm, their_norm in zip(ours.norms, theirs.norms):
            their_norm.weight.copy_(norm.weight.view(-1))
            their_norm.bias.copy_(norm.bias.view(-1))


def assert_networks_agree(ours, theirs, what: str) -> None:
    for layer, linear in enumerate(ours.linears):
        th.testing.assert_close(theirs.weights[layer], linear.weight, rtol=1e-4, atol=2e-6, msg=f"{what} weight {layer}")
        th.testing.assert_close(theirs.biases[layer], linear.bias.view(-1), rtol=1e-4, atol=2e-6, msg=f"{what} bias {layer}")
    for depth, (norm, their_norm) in enumerate(zip(ours.norms, theirs.norms)):
        th.testing.assert_close(their_norm.weight, norm.weight.view(-1), rtol=1e-4, atol=2e-6, msg=f"{what} norm {depth}")
        th.testing.assert_close(their_norm.bias, norm.bias.view(-1), rtol=1e-4, atol=2e-6, msg=f"{what} norm {depth}")


@pytest.mark.parametrize("masked_updates", [True, False])
def test_single_file_update_agrees_with_omnet_sac_train(masked_updates, monkeypatch):
    reference = single_file()
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[32, 32]), masked_updates=masked_updates,
                     diagnostics_interval=0, seed=0)  # fmt: skip
    fill_buffer(model, 300)
    args = reference.Args(hidden=(32, 32), masked_updates=masked_updates, batch_size=64)
    agent = reference.make_agent(3, 1, args)
    for ours, theirs in ((model.actor.mlp, agent.actor.net), (model.critic.q_net, agent.critic.net)):
        copy_network(ours, theirs)
    copy_network(model.critic_target.q_net, agent.critic_target.net)
    initial = [p.detach().clone() for p in (model.critic.q_net.linears[0].weight, model.actor.mlp.linears[0].weight)]

    # record what OMNetSAC.train draws: its minibatches, its subnets and the noise of every action it samples
    batches, draws, noise = [], [], []
    sample, draw = model._sample_batches, model._draw_members
    monkeypatch.setattr(model, "_sample_batches", lambda *a: batches.append(sample(*a)) or batches[-1])
    monkeypatch.setattr(model, "_draw_members", lambda *a: draws.append(draw(*a)) or draws[-1])

    def rsample(self, sample_shape=()):
        eps = th.randn(self._extended_shape(th.Size(sample_shape)))
        noise.append(eps)
        return self.loc + eps * self.scale

    monkeypatch.setattr(th.distributions.Normal, "rsample", rsample)
    for _ in range(2):  # 40 gradient steps, 2 actor updates: the first and the later form of each masked Adam step
        model.train(20, 64)

    assert [tuple(eps.shape) for eps in noise] == [(20 * 64, 1), (64, 1)] * 2  # batched a' per actor segment, then the actor's
    for call, (batch, drawn) in enumerate(zip(batches, draws)):
        their_batch = reference.Batch(batch.observations, batch.actions, batch.rewards, batch.next_observations, batch.dones)
        their_draws = [
            reference.Draws(int(u), t.tolist(), int(n), int(a))
            for u, t, n, a in zip(drawn.updated[:, 0], drawn.target, drawn.next_action[:, 0], drawn.actor[:, 0])
        ]
        next_noise, actor_noise = noise[2 * call].split(64), noise[2 * call + 1]
        reference.update(agent, their_batch, their_draws, [*next_noise, actor_noise], 20 * call, args, -1.0)

    assert_networks_agree(model.critic.q_net, agent.critic.net, "critic")
    assert_networks_agree(model.critic_target.q_net, agent.critic_target.net, "target critic")
    assert_networks_agree(model.actor.mlp, agent.actor.net, "actor")
    th.testing.assert_close(agent.log_alpha.detach(), model.log_ent_coef.detach(), rtol=1e-5, atol=1e-7)
    # and both did train: the parameters moved away from where both started
    moved = [
        (p - start).abs().max()
        for p, start in zip((model.critic.q_net.linears[0].weight, model.actor.mlp.linears[0].weight), initial)
    ]
    assert min(moved) > 1e-4 and model._n_updates == 40


@pytest.mark.slow
def test_single_file_learns_pendulum():
    reference = single_file()
    mean_return = reference.main(reference.Args(env_id="Pendulum-v1", total_timesteps=5000, learning_starts=1000, seed=0))
    assert mean_return > -400, mean_return  # the bar of OMNetSAC's own Pendulum test


def test_single_file_runs_from_the_command_line():
    import subprocess

    command = [sys.executable, str(PATH), "--total-timesteps", "230", "--learning-starts", "200", "--hidden", "16", "16",
               "--batch-size", "16", "--masked-updates", "false"]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "t=200 return=" in result.stdout and "mean evaluation return: -" in result.stdout
