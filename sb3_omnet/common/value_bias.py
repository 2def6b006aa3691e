"""Value-estimation bias (the paper's Section 4.2), measured with REDQ's protocol."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from sb3_omnet.common.policies import EnsembleActor


def soft_returns(rewards: np.ndarray, next_log_probs: np.ndarray, gamma: float, alpha: float) -> np.ndarray:
    """
    Monte-Carlo returns with SAC's entropy bonus, REDQ's target for the bias:
    ``G_t = r_t + gamma (G_{t+1} - alpha log pi(a_{t+1}|s_{t+1}))``, with ``G_T = r_T`` at the episode's last step.

    :param rewards: ``r_0 .. r_T``
    :param next_log_probs: ``log pi(a_{t+1}|s_{t+1})`` for ``t = 0 .. T`` (the last entry is unused)
    :param gamma: discount factor
    :param alpha: entropy coefficient
    """
    returns = np.zeros(len(rewards), dtype=np.float64)
    following = 0.0
    for t in range(len(rewards) - 1, -1, -1):
        returns[t] = rewards[t] + (gamma * (following - alpha * next_log_probs[t]) if t < len(rewards) - 1 else 0.0)
        following = returns[t]
    return returns


class ValueBiasCallback(BaseCallback):
    """
    Every ``eval_freq`` env steps, roll out the current stochastic policy on ``eval_env`` (for a subnet actor: one
    random subnet per episode, as in training), keep the first ``keep_first`` states of each episode until
    ``n_pairs`` (s, a) pairs are collected, and compare the critic's estimate (mean over critics or subnets) with
    the soft Monte-Carlo return. Logs ``bias/mean`` (mean of Q - G), ``bias/normalized_mean`` and
    ``bias/normalized_std`` (Q - G divided by ``max(|mean G|, 10)``) and ``bias/mc_return``, and appends them to
    ``<log_path>/value_bias.npz``. Works for every algorithm of this package and for SB3's SAC.

    :param eval_env: a gymnasium env (not vectorised) like the training env, or its id; ``None``: a new env made
        from the training env's id (rl_zoo3's ``callback: sb3_omnet.common.value_bias.ValueBiasCallback``)
    :param eval_freq: env steps between measurements
    :param n_pairs: (s, a) pairs per measurement (REDQ: 1000)
    :param keep_first: states kept from the start of each episode (REDQ: about 350)
    :param log_path: folder of ``value_bias.npz`` (``None``: the run folder under ``sb3-omnet train``, else the
        logger's folder)
    :param seed: seed of the evaluation env's first reset
    :param verbose: 1 prints each measurement
    """

    def __init__(
        self,
        eval_env: gym.Env | str | None = None,
        eval_freq: int = 5000,
        n_pairs: int = 1000,
        keep_first: int = 350,
        log_path: str | None = None,
        seed: int | None = 0,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        for name, value in (("eval_freq", eval_freq), ("n_pairs", n_pairs), ("keep_first", keep_first)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"{name}={value!r} is not allowed: use an int >= 1")
        self.eval_env = gym.make(eval_env) if isinstance(eval_env, str) else eval_env
        self.eval_freq, self.n_pairs, self.keep_first = eval_freq, n_pairs, keep_first
        self.log_path, self.seed = log_path, seed
        self.history: dict[str, list[float]] = {"timesteps": [], "mean": [], "normalized_mean": [], "normalized_std": []}

    def _init_callback(self) -> None:
        if self.eval_env is None:  # a fresh env like the training env (its id, without the training env's wrappers)
            spec = self.training_env.get_attr("spec")[0]
            if spec is None:
                raise ValueError("ValueBiasCallback: the training env has no gymnasium id: pass eval_env")
            self.eval_env = gym.make(spec.id)
        self._measured_up_to = self.model.num_timesteps // self.eval_freq
        folder = self.log_path or self.logger.get_dir()
        path = Path(folder) / "value_bias.npz" if folder is not None else None
        if self.model.num_timesteps > 0 and path is not None and path.is_file():  # a resumed run continues its file
            with np.load(path) as data:
                keep = data["timesteps"] <= self.model.num_timesteps
                self.history = {key: [float(v) for v in data[key][keep]] for key in self.history}

    def _on_step(self) -> bool:
        if self.num_timesteps // self.eval_freq > self._measured_up_to:  # on the env-step grid, also after a resume
            self._measured_up_to = self.num_timesteps // self.eval_freq
            self.measure()
        return True

    def _alpha(self) -> float:
        log_ent_coef = getattr(self.model, "log_ent_coef", None)
        if log_ent_coef is not None:
            return float(th.exp(log_ent_coef.detach()).item())
        return float(self.model.ent_coef_tensor.item())  # type: ignore[attr-defined]

    @th.no_grad()
    def _episode(self, seed: int | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One stochastic episode: observations, scaled actions and the soft returns of its first states."""
        model = self.model
        actor = model.actor  # type: ignore[attr-defined]
        subnet = actor.draw_subnets(1) if isinstance(actor, EnsembleActor) and actor.has_subnets else None
        assert self.eval_env is not None, "made in _init_callback"
        obs, _ = self.eval_env.reset(seed=seed)
        observations, actions, rewards, log_probs = [], [], [], []
        done = False
        while not done:
            obs_tensor, _ = model.policy.obs_to_tensor(obs)
            if isinstance(actor, EnsembleActor):
                action, log_prob = actor.action_log_prob(obs_tensor, subnet)
            else:  # SB3's SAC actor
                action, log_prob = actor.action_log_prob(obs_tensor)
            scaled = action.cpu().numpy()[0]
            obs_next, reward, terminated, truncated, _ = self.eval_env.step(model.policy.unscale_action(scaled))
            observations.append(np.asarray(obs, dtype=np.float32).reshape(-1))
            actions.append(scaled)
            rewards.append(float(reward))
            log_probs.append(float(log_prob.reshape(-1)[0]))
            obs, done = obs_next, terminated or truncated
        returns = soft_returns(np.array(rewards), np.append(log_probs[1:], 0.0), model.gamma, self._alpha())  # type: ignore[attr-defined]
        keep = min(self.keep_first, len(rewards))
        return np.array(observations[:keep]), np.array(actions[:keep]), returns[:keep]

    @th.no_grad()
    def critic_estimate(self, observations: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """:return: the critic's Q (mean over critics or subnets) for each pair"""
        obs = th.as_tensor(observations, device=self.model.device)
        act = th.as_tensor(actions, device=self.model.device, dtype=th.float32)
        critic = self.model.critic  # type: ignore[attr-defined]
        if hasattr(critic, "all_q_values"):
            q = critic.all_q_values(obs, act).mean(dim=0)
        else:
            q = th.cat(critic(obs, act), dim=1).mean(dim=1, keepdim=True)
        return q.cpu().numpy().reshape(-1)

    def measure(self) -> dict[str, float]:
        """Run one measurement now, log it and return it."""
        was_training = self.model.policy.training
        self.model.policy.set_training_mode(False)
        batches: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        episode = 0
        while sum(len(returns) for _, _, returns in batches) < self.n_pairs:
            seed = None if self.seed is None or episode > 0 else self.seed + len(self.history["timesteps"])
            batches.append(self._episode(seed))
            episode += 1
        observations, actions, returns = (np.concatenate([b[i] for b in batches]) for i in range(3))
        bias = self.critic_estimate(observations, actions) - returns
        normalized = bias / max(abs(float(returns.mean())), 10.0)
        result = {
            "mean": float(bias.mean()),
            "normalized_mean": float(normalized.mean()),
            "normalized_std": float(normalized.std()),
        }
        self.model.policy.set_training_mode(was_training)
        for key, value in result.items():
            self.logger.record(f"bias/{key}", value)
            self.history[key].append(value)
        self.logger.record("bias/mc_return", float(returns.mean()))
        self.history["timesteps"].append(float(self.num_timesteps))
        folder = self.log_path or self.logger.get_dir()
        if folder is not None:
            Path(folder).mkdir(parents=True, exist_ok=True)
            arrays: dict[str, np.ndarray] = {k: np.array(v) for k, v in self.history.items()}
            np.savez(Path(folder) / "value_bias.npz", **arrays)  # type: ignore[arg-type]
        if self.verbose:
            print(f"value bias at {self.num_timesteps} steps: {result}")
        return result
