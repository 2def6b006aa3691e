"""
OMNet-SAC in one file, plain PyTorch and gymnasium, to be read top to bottom (after CleanRL's
``sac_continuous_action.py``). It does not import sb3_omnet: it is the reference reading of ``OMNetSAC`` with the
paper's settings ("One is More", Sections 3-4, Appendix A), and ``tests/test_single_file.py`` checks that its update
step and ``OMNetSAC.train`` give the same parameters when fed the same minibatches, subnet draws and noise.

    python examples/omnet_single_file.py --env-id Pendulum-v1 --total-timesteps 5000 --learning-starts 1000

The idea: ONE critic network and ONE actor network each hold N subnetworks, carved out by N frozen random binary
masks over every weight matrix. Each gradient step trains one random critic subnet; the TD target is the min of
two random target subnets; the actor maximises the mean Q of all N critic subnets; each rollout episode is driven
by one random actor subnet.
"""

import argparse
import time
from dataclasses import dataclass
from itertools import pairwise
from typing import NamedTuple

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

LOG_STD_MIN, LOG_STD_MAX = -20, 2  # SAC's clamp of the actor's log-std


@dataclass
class Args:
    env_id: str = "Pendulum-v1"
    total_timesteps: int = 5000
    seed: int = 0
    subnets: int = 5  # N
    sparsity: float = 0.5  # probability that a weight is outside a subnet
    hidden: tuple[int, ...] = (256, 256)
    layer_norm: bool = True  # in the hidden layers of actor and critic (the paper's networks)
    buffer_size: int = 1_000_000
    learning_starts: int = 5000  # env steps of uniform random actions first
    batch_size: int = 256
    replay_ratio: int = 20  # G: gradient steps per env step
    policy_delay: int = 20  # one actor (and entropy coefficient) update per this many gradient steps
    gamma: float = 0.99
    tau: float = 0.005
    lr: float = 3e-4
    target_entropy: float | None = None  # None: -action_dim, SAC's default
    masked_updates: bool = True  # each optimizer step changes only the trained subnet's weights and Adam moments


# 1. One network holding N subnetworks (Section 3.1) ------------------------------------------------------------------


class MaskedMLP(nn.Module):
    """
    An MLP whose weight matrices each carry N frozen Bernoulli(1 - sparsity) masks: subnet k computes with
    ``W * M_k`` (biases and LayerNorm parameters are shared by all subnets). Layers: Linear -> LayerNorm -> ReLU,
    the last one linear. Weights are stored ``(in, out)``: a layer is ``x @ W + b``.
    """

    def __init__(self, sizes: list[int], subnets: int, sparsity: float, layer_norm: bool) -> None:
        super().__init__()
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for layer, (n_in, n_out) in enumerate(pairwise(sizes)):
            bound = 1 / np.sqrt(n_in)  # torch.nn.Linear's initialisation
            self.weights.append(nn.Parameter(torch.empty(n_in, n_out).uniform_(-bound, bound)))
            self.biases.append(nn.Parameter(torch.empty(n_out).uniform_(-bound, bound)))
            # the masks are drawn once and never change: buffers, not parameters (no optimizer, no Polyak average)
            self.register_buffer(f"masks_{layer}", (torch.rand(subnets, n_in, n_out) >= sparsity).float())
        self.norms = nn.ModuleList([nn.LayerNorm(h) for h in sizes[1:-1]]) if layer_norm else None

    def masks(self, layer: int) -> torch.Tensor:
        """:return: the N masks of one layer's weight, shape ``(N, in, out)``"""
        return getattr(self, f"masks_{layer}")

    def forward(self, x: torch.Tensor, subnet: int | list[int]) -> torch.Tensor:
        """
        :param x: inputs ``(B, in)``
        :param subnet: one subnet index (output ``(B, out)``), or a list of K of them (output ``(K, B, out)``)
        """
        last = len(self.weights) - 1
        for layer, (weight, bias) in enumerate(zip(self.weights, self.biases)):
            x = x @ (weight * self.masks(layer)[subnet]) + bias
            if layer < last:
                x = F.relu(self.norms[layer](x) if self.norms is not None else x)
        return x


class Critic(nn.Module):
    """Q(s, a): one masked network, N subnets."""

    def __init__(self, obs_dim: int, action_dim: int, args: Args) -> None:
        super().__init__()
        self.net = MaskedMLP([obs_dim + action_dim, *args.hidden, 1], args.subnets, args.sparsity, args.layer_norm)

    def forward(self, obs: torch.Tensor, action: torch.Tensor, subnet: int | list[int]) -> torch.Tensor:
        return self.net(torch.cat([obs, action], dim=-1), subnet)


class Actor(nn.Module):
    """SAC's squashed Gaussian policy pi_k(a|s) on one masked network, N subnets; actions in [-1, 1]."""

    def __init__(self, obs_dim: int, action_dim: int, args: Args) -> None:
        super().__init__()
        self.net = MaskedMLP([obs_dim, *args.hidden, 2 * action_dim], args.subnets, args.sparsity, args.layer_norm)

    def forward(self, obs: torch.Tensor, subnet: int | list[int]) -> tuple[torch.Tensor, torch.Tensor]:
        """:return: the Gaussian's mean and clamped log-std"""
        mean, log_std = self.net(obs, subnet).chunk(2, dim=-1)
        return mean, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)

    def sample(self, obs: torch.Tensor, subnet: int, noise: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """
        a = tanh(mu + sigma * noise) (the reparameterisation trick) and its log-probability, with the tanh's
        change of variables (SAC, Appendix C).

        :param noise: standard normal noise, shape ``(B, action_dim)``
        :return: actions ``(B, action_dim)`` and log pi(a|s) ``(B,)``
        """
        mean, log_std = self(obs, subnet)
        gaussian = torch.distributions.Normal(mean, log_std.exp())
        u = mean + log_std.exp() * noise
        action = torch.tanh(u)
        log_prob = gaussian.log_prob(u).sum(dim=-1) - torch.log(1 - action.pow(2) + 1e-6).sum(dim=-1)
        return action, log_prob


# 2. The update step (Section 3.2, Appendix A) -----------------------------------------------------------------------


class Agent(NamedTuple):
    actor: Actor
    critic: Critic
    critic_target: Critic
    log_alpha: torch.Tensor  # the entropy coefficient alpha = exp(log_alpha), learned
    actor_optimizer: torch.optim.Optimizer
    critic_optimizer: torch.optim.Optimizer
    alpha_optimizer: torch.optim.Optimizer


class Batch(NamedTuple):
    """The minibatches of one env step's G gradient steps, sampled at once: every tensor is ``(G, B, ...)``."""

    obs: torch.Tensor
    actions: torch.Tensor
    rewards: torch.Tensor  # (G, B, 1)
    next_obs: torch.Tensor
    dones: torch.Tensor  # (G, B, 1): 1 where the episode terminated (a time-limit truncation keeps the bootstrap)


class Draws(NamedTuple):
    """The random subnets of one gradient step."""

    trained: int  # i: the critic subnet the TD loss trains
    target: list[int]  # (i1', i2'): two distinct target subnets, whose min is the TD target
    next_action: int  # i'': the actor subnet that samples a' in the TD target
    actor: int  # the actor subnet that the actor loss trains (at an actor update)


def draw_subnets(subnets: int) -> Draws:
    trained = int(torch.randint(subnets, ()))
    target = sorted(torch.randperm(subnets)[:2].tolist())
    next_action, actor = torch.randint(subnets, (2,)).tolist()
    return Draws(trained, target, next_action, actor)


def subnet_step(optimizer: torch.optim.Optimizer, net: MaskedMLP, subnet: int, masked: bool) -> None:
    """
    ``optimizer.step()``; with ``masked``, every masked weight entry outside ``subnet`` keeps its value and its
    Adam moments (Adam would otherwise move them through its moments even where the gradient is 0).
    """
    if not masked:
        optimizer.step()
        return
    before = []
    for weight in net.weights:
        moments = {name: s.clone() for name, s in optimizer.state[weight].items() if name != "step"}
        before.append((weight, weight.detach().clone(), moments))
    optimizer.step()
    with torch.no_grad():
        for layer, (weight, old_weight, old_moments) in enumerate(before):
            inside = net.masks(layer)[subnet].bool()
            weight.copy_(torch.where(inside, weight, old_weight))
            for name, moment in optimizer.state[weight].items():
                if name != "step":  # a moment created by this very step started from zeros
                    moment.copy_(torch.where(inside, moment, old_moments.get(name, torch.zeros_like(moment))))


def update(
    agent: Agent,
    batch: Batch,
    draws: list[Draws],
    noise: list[torch.Tensor],
    n_updates: int,
    args: Args,
    target_entropy: float,
) -> dict[str, float]:
    """
    One env step's G gradient steps.

    :param draws: each gradient step's random subnets
    :param noise: the standard normal noise of every action sampled, in order of use: each step's a', and after
        the a' of a step with an actor update, that update's action noise
    :param n_updates: gradient steps done before this call (decides which steps update the actor)
    :return: the last losses
    """
    actor, critic, critic_target = agent.actor, agent.critic, agent.critic_target
    noises = iter(noise)
    for g, draw in enumerate(draws):
        obs, actions, rewards, next_obs, dones = (t[g] for t in batch)
        alpha = agent.log_alpha.exp().detach()

        # TD target (Eq. 2): y = r + gamma (1 - d) (min(Q'_{i1'}, Q'_{i2'})(s', a') - alpha log pi_{i''}(a'|s')),
        # with a' ~ pi_{i''}(.|s')
        with torch.no_grad():
            next_action, next_log_prob = actor.sample(next_obs, draw.next_action, next(noises))
            next_q = critic_target(next_obs, next_action, draw.target).min(dim=0).values
            y = rewards + args.gamma * (1 - dones) * (next_q - alpha * next_log_prob.unsqueeze(-1))

        # critic loss: the MSE of ONE random critic subnet i
        critic_loss = F.mse_loss(critic(obs, actions, draw.trained), y)
        agent.critic_optimizer.zero_grad()
        critic_loss.backward()

        # every policy_delay steps, on this minibatch and with the critic as it was before this step's update
        # (REDQ's order): actor subnet k maximises the MEAN Q of ALL N critic subnets (Eq. 3), the critic frozen,
        # then SAC's entropy coefficient step
        actor_update = (n_updates + g + 1) % args.policy_delay == 0
        if actor_update:
            action, log_prob = actor.sample(obs, draw.actor, next(noises))
            critic.requires_grad_(False)  # the actor loss's gradient reaches the actions, not the critic
            q_all = critic(obs, action, list(range(args.subnets)))  # (N, B, 1)
            critic.requires_grad_(True)
            actor_loss = (alpha * log_prob.unsqueeze(-1) - q_all.mean(dim=0)).mean()
            agent.actor_optimizer.zero_grad()
            actor_loss.backward()
            alpha_loss = -(agent.log_alpha * (log_prob.detach() + target_entropy)).mean()
            agent.alpha_optimizer.zero_grad()
            alpha_loss.backward()
            agent.alpha_optimizer.step()

        subnet_step(agent.critic_optimizer, critic.net, draw.trained, args.masked_updates)
        if actor_update:
            subnet_step(agent.actor_optimizer, actor.net, draw.actor, args.masked_updates)
        with torch.no_grad():  # Polyak average of the target critic (its masks are the critic's: never averaged)
            for param, target_param in zip(critic.parameters(), critic_target.parameters()):
                target_param.lerp_(param, args.tau)
    return {"critic_loss": critic_loss.item(), "alpha": agent.log_alpha.exp().item()}


def make_agent(obs_dim: int, action_dim: int, args: Args) -> Agent:
    actor, critic = Actor(obs_dim, action_dim, args), Critic(obs_dim, action_dim, args)
    critic_target = Critic(obs_dim, action_dim, args)
    critic_target.load_state_dict(critic.state_dict())  # the same masks and weights
    log_alpha = torch.zeros(1, requires_grad=True)  # alpha starts at 1
    return Agent(
        actor,
        critic,
        critic_target,
        log_alpha,
        torch.optim.Adam(actor.parameters(), lr=args.lr),
        torch.optim.Adam(critic.parameters(), lr=args.lr),
        torch.optim.Adam([log_alpha], lr=args.lr),
    )


# 3. Rollouts: one actor subnet per episode (Section 3.3) ------------------------------------------------------------


def main(args: Args) -> float:
    """Train on ``args.env_id``; :return: the mean return of 10 deterministic evaluation episodes"""
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    env = gym.make(args.env_id)
    obs_dim, action_dim = env.observation_space.shape[0], env.action_space.shape[0]
    low, high = env.action_space.low, env.action_space.high
    target_entropy = -float(action_dim) if args.target_entropy is None else args.target_entropy
    agent = make_agent(obs_dim, action_dim, args)

    size = min(args.buffer_size, args.total_timesteps)
    buffer = {
        "obs": np.zeros((size, obs_dim), np.float32),
        "actions": np.zeros((size, action_dim), np.float32),  # in [-1, 1], the actor's own scale
        "rewards": np.zeros((size, 1), np.float32),
        "next_obs": np.zeros((size, obs_dim), np.float32),
        "dones": np.zeros((size, 1), np.float32),
    }
    obs, _ = env.reset(seed=args.seed)
    subnet = int(torch.randint(args.subnets, ()))  # the actor subnet that drives this episode
    episode_return, n_updates, start = 0.0, 0, time.time()
    for t in range(args.total_timesteps):
        if t < args.learning_starts:
            action = rng.uniform(-1, 1, action_dim).astype(np.float32)
        else:
            with torch.no_grad():
                action = agent.actor.sample(torch.as_tensor(obs)[None], subnet, torch.randn(1, action_dim))[0][0].numpy()
        next_obs, reward, terminated, truncated, _ = env.step(low + (action + 1) / 2 * (high - low))
        row = t % size
        for key, value in zip(buffer, (obs, action, reward, next_obs, terminated)):
            buffer[key][row] = value
        obs, episode_return = next_obs, episode_return + float(reward)
        if terminated or truncated:
            print(f"t={t + 1} return={episode_return:.1f} subnet={subnet} sps={(t + 1) / (time.time() - start):.0f}")
            obs, _ = env.reset()
            subnet, episode_return = int(torch.randint(args.subnets, ())), 0.0  # a fresh subnet per episode

        if t + 1 >= args.learning_starts:
            G, B = args.replay_ratio, args.batch_size
            rows = rng.integers(0, min(t + 1, size), G * B)  # every minibatch of this env step in one draw
            batch = Batch(*(torch.as_tensor(buffer[key][rows]).view(G, B, -1) for key in buffer))
            draws = [draw_subnets(args.subnets) for _ in range(G)]
            due = sum((n_updates + g + 1) % args.policy_delay == 0 for g in range(G))
            noise = [torch.randn(B, action_dim) for _ in range(G + due)]
            update(agent, batch, draws, noise, n_updates, args, target_entropy)
            n_updates += G
    return evaluate(agent.actor, args, low, high)


def evaluate(actor: Actor, args: Args, low: np.ndarray, high: np.ndarray, episodes: int = 10) -> float:
    """Deterministic episodes, acting with the mean of every subnet's deterministic action."""
    env = gym.make(args.env_id)
    returns = []
    for episode in range(episodes):
        obs, _ = env.reset(seed=args.seed + 1000 + episode)
        done, total = False, 0.0
        while not done:
            with torch.no_grad():
                mean, _ = actor(torch.as_tensor(obs, dtype=torch.float32)[None], list(range(args.subnets)))
                action = torch.tanh(mean).mean(dim=0)[0].numpy()
            obs, reward, terminated, truncated, _ = env.step(low + (action + 1) / 2 * (high - low))
            total, done = total + float(reward), terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for name, default in vars(Args()).items():
        if isinstance(default, tuple):
            parser.add_argument(f"--{name.replace('_', '-')}", type=int, nargs="+", default=list(default))
        elif isinstance(default, bool):
            parser.add_argument(f"--{name.replace('_', '-')}", type=lambda v: v.lower() in ("1", "true"), default=default)
        else:
            parser.add_argument(f"--{name.replace('_', '-')}", type=type(default) if default is not None else float)
    parsed = {k: v for k, v in vars(parser.parse_args()).items() if v is not None}
    arguments = Args(**{**vars(Args()), **parsed, "hidden": tuple(parsed.get("hidden", Args.hidden))})
    print(f"mean evaluation return: {main(arguments):.1f}")
