"""Value-estimation bias (the paper's Section 4.2), measured with REDQ's protocol."""

import dataclasses
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    VecCheckNan,
    VecEnv,
    VecEnvWrapper,
    VecMonitor,
    VecNormalize,
    VecTransposeImage,
    sync_envs_normalization,
)

from sb3_omnet.common.validation import check_int
from sb3_omnet.core.policies import EnsembleActor

VALUE_BIAS_FILE = "value_bias.npz"  # what the callback writes in the run folder
_MONITOR = "stable_baselines3.common.monitor:Monitor"  # records episodes only: not needed to rebuild the env


def env_like(training_env: VecEnv) -> VecEnv:
    """
    One env built as the training env's first one: its gymnasium spec (id, ``env_kwargs`` and the wrappers that
    record their arguments, ``gymnasium.utils.RecordConstructorArgs``) and its VecEnv wrappers (``VecNormalize``
    in evaluation mode, whose statistics :class:`ValueBiasCallback` syncs from training; ``VecTransposeImage``).

    :param training_env: the model's training env
    :raises ValueError: for what cannot be rebuilt (a wrapper that does not record its arguments, another VecEnv
        wrapper): then pass ``eval_env``, built as the training env
    """
    vec_wrappers = []
    base = training_env
    while isinstance(base, VecEnvWrapper):
        vec_wrappers.append(base)
        base = base.venv
    spec = base.get_attr("spec")[0]
    if spec is None:
        raise ValueError("ValueBiasCallback: the training env has no gymnasium spec to rebuild it from: pass eval_env")
    wrappers = tuple(w for w in spec.additional_wrappers if w.entry_point != _MONITOR)
    opaque = [w.name for w in wrappers if w.kwargs is None]
    if opaque:
        raise ValueError(
            f"ValueBiasCallback: the training env's wrapper(s) {', '.join(opaque)} do not record their arguments, so the "
            "env cannot be rebuilt with them: pass eval_env, built as the training env"
        )
    rebuilt = dataclasses.replace(spec, additional_wrappers=wrappers)
    env: VecEnv = DummyVecEnv([lambda: gym.make(rebuilt)])
    for wrapper in reversed(vec_wrappers):  # innermost first
        if isinstance(wrapper, VecNormalize):
            env = VecNormalize(env, training=False, norm_obs=wrapper.norm_obs, norm_reward=False, clip_obs=wrapper.clip_obs,
                               epsilon=wrapper.epsilon, norm_obs_keys=wrapper.norm_obs_keys)  # fmt: skip
        elif isinstance(wrapper, VecTransposeImage):
            env = VecTransposeImage(env, skip=wrapper.skip)
        elif not isinstance(wrapper, (VecMonitor, VecCheckNan)):
            raise ValueError(
                f"ValueBiasCallback: cannot rebuild the training env's {type(wrapper).__name__}: pass eval_env, "
                "built as the training env"
            )
    return env


def _as_vec_env(env: gym.Env | VecEnv | str | None) -> VecEnv | None:
    if env is None or isinstance(env, VecEnv):
        if env is not None and env.num_envs != 1:
            raise ValueError(f"eval_env: a VecEnv with {env.num_envs} envs; ValueBiasCallback runs one")
        return env
    made = gym.make(env) if isinstance(env, str) else env
    return DummyVecEnv([lambda: made])


def _concatenate(batches: list[Any]) -> Any:
    """Stack observations of shape ``(1, ...)`` (or dicts of them) into one batch."""
    if isinstance(batches[0], dict):
        return {key: np.concatenate([b[key] for b in batches]) for key in batches[0]}
    return np.concatenate(batches)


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
    ``<log_path>/value_bias.npz``. Works for every algorithm of this package, SB3's SAC and sb3-contrib's CrossQ and
    TQC (whose estimate is the mean of its critics' quantiles).

    :param eval_env: an env built as the training env (a gymnasium env, a VecEnv of one env, or an id); ``None``: built
        like the training env, by rl_zoo3's env factory under ``sb3-omnet train`` (wrappers, ``env_kwargs``,
        normalisation), else by :func:`env_like`. Rewards enter the returns as the critic saw them (normalised
        when the training env normalises rewards), observations as the policy sees them (``VecNormalize``
        statistics synced from the training env at each measurement)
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
        eval_env: gym.Env | VecEnv | str | None = None,
        eval_freq: int = 5000,
        n_pairs: int = 1000,
        keep_first: int = 350,
        log_path: str | None = None,
        seed: int | None = 0,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        for name, value in (("eval_freq", eval_freq), ("n_pairs", n_pairs), ("keep_first", keep_first)):
            check_int(name, value)
        self.eval_env = _as_vec_env(eval_env)
        self.eval_freq, self.n_pairs, self.keep_first = eval_freq, n_pairs, keep_first
        self.log_path, self.seed = log_path, seed
        self.history: dict[str, list[float]] = {"timesteps": [], "mean": [], "normalized_mean": [], "normalized_std": []}

    def _init_callback(self) -> None:
        if self.eval_env is None:
            self.eval_env = env_like(self.training_env)
        self._measured_up_to = self.model.num_timesteps // self.eval_freq
        folder = self.log_path or self.logger.get_dir()
        path = Path(folder) / VALUE_BIAS_FILE if folder is not None else None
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
    def _episode(self, seed: int | None) -> tuple[Any, np.ndarray, np.ndarray]:
        """One stochastic episode: observations, scaled actions and the soft returns of its first states."""
        model = self.model
        actor = model.actor  # type: ignore[attr-defined]
        acting = actor.acting if isinstance(actor, EnsembleActor) else None
        subnet = None if acting is None else acting.draw(1)  # one subnet per episode, as in training
        assert self.eval_env is not None, "made in _init_callback"
        reward_normalizer = model.get_vec_normalize_env()  # the critic learned from rewards normalised by it
        if seed is not None:
            self.eval_env.seed(seed)
        obs = self.eval_env.reset()
        observations, actions, rewards, log_probs = [], [], [], []
        done = False
        while not done:
            obs_tensor, _ = model.policy.obs_to_tensor(obs)  # type: ignore[arg-type]
            if isinstance(actor, EnsembleActor):
                action, log_prob = actor.action_log_prob(obs_tensor, subnet)
            else:  # SB3's SAC actor
                action, log_prob = actor.action_log_prob(obs_tensor)
            scaled = action.cpu().numpy()
            obs_next, reward, dones, _ = self.eval_env.step(model.policy.unscale_action(scaled))
            if reward_normalizer is not None and reward_normalizer.norm_reward:
                reward = reward_normalizer.normalize_reward(reward)
            observations.append(obs)
            actions.append(scaled[0])
            rewards.append(float(reward[0]))
            log_probs.append(float(log_prob.reshape(-1)[0]))
            obs, done = obs_next, bool(dones[0])  # at the end, obs_next is already the next episode's first
        returns = soft_returns(np.array(rewards), np.append(log_probs[1:], 0.0), model.gamma, self._alpha())  # type: ignore[attr-defined]
        keep = min(self.keep_first, len(rewards))
        return _concatenate(observations[:keep]), np.array(actions[:keep]), returns[:keep]

    @th.no_grad()
    def critic_estimate(self, observations: Any, actions: np.ndarray) -> np.ndarray:
        """:return: the critic's Q (mean over critics or subnets) for each pair (observations batch first)"""
        obs, _ = self.model.policy.obs_to_tensor(observations)
        act = th.as_tensor(actions, device=self.model.device, dtype=th.float32)
        critic = self.model.critic  # type: ignore[attr-defined]
        if hasattr(critic, "all_q_values"):
            q = critic.all_q_values(obs, act).mean(dim=0)
        else:
            out = critic(obs, act)  # SB3's SAC and CrossQ: one (B, 1) tensor per critic; TQC: (B, critics, quantiles)
            q = (th.cat(out, dim=1) if isinstance(out, (tuple, list)) else out.flatten(1)).mean(dim=1, keepdim=True)
        return q.cpu().numpy().reshape(-1)

    def measure(self) -> dict[str, float]:
        """Run one measurement now, log it and return it."""
        was_training = self.model.policy.training
        self.model.policy.set_training_mode(False)
        assert self.eval_env is not None, "made in _init_callback"
        sync_envs_normalization(self.training_env, self.eval_env)  # no-op without VecNormalize
        batches: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        episode = 0
        while sum(len(returns) for _, _, returns in batches) < self.n_pairs:
            seed = None if self.seed is None or episode > 0 else self.seed + len(self.history["timesteps"])
            batches.append(self._episode(seed))
            episode += 1
        observations = _concatenate([b[0] for b in batches])
        actions, returns = (np.concatenate([b[i] for b in batches]) for i in (1, 2))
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
