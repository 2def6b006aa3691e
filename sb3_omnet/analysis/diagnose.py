"""
``sb3-omnet diagnose RUN``: the policy diagnostics of a run's checkpoints, on observations from its replay buffer,
beside its evaluation returns: the numbers a training logs at its actor updates, for runs that did not log them and
at exactly the env steps chosen; on MuJoCo envs also the one-step Monte-Carlo probe (:func:`one_step_probe`).
"""

import json
import re
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

from sb3_omnet.core.diagnostics import action_gradient_stats, policy_stats, readouts
from sb3_omnet.core.ensemble_sac import EnsembleSAC

COLUMNS = (
    ("train/ent_coef", "ent_coef"),
    ("train/entropy", "entropy"),
    ("train/target_entropy", "target"),
    ("train/action_std", "action std"),
    ("train/saturated_actions", "saturated"),
    ("train/q_grad_norm", "dQ/da norm"),
    ("train/q_grad_ratio", "ratio to members'"),
    ("train/q_grad_cosine", "members' cosine"),
    ("train/q_action_spread", "Q spread over actions"),
    ("train/actor_subnet_spread", "actor subnets' spread"),
    ("train/critic_dead_units_0", "critic dead 1st"),
    ("train/critic_dead_units_1", "critic dead 2nd"),
    ("train/actor_dead_units_0", "actor dead 1st"),
    ("train/actor_dead_units_1", "actor dead 2nd"),
    ("probe/return_change", "probe: return change"),
    ("probe/q_change", "probe: Q change"),
)


def model_diagnostics(model: EnsembleSAC, observations: th.Tensor) -> dict[str, float]:
    """
    The statistics an actor update of ``model`` logs, computed on ``observations`` and averaged over the actor's
    subnets (a training step logs one random subnet's).

    :param model: a model of this package
    :param observations: observations, batch first
    :return: logger-style keys (``train/entropy``, ...) with float values, with ``train/ent_coef`` and
        ``train/target_entropy``
    """
    actor = model.actor
    model.policy.set_training_mode(True)  # as in training: DroQ's dropout stays on
    per_subnet = []
    for subnet in range(actor.n_members) if actor.has_subnets else [None]:
        with th.no_grad():
            actions, log_prob = actor.action_log_prob(observations, None if subnet is None else [subnet])
        stats = policy_stats(log_prob, actor.action_dist)
        stats.update(action_gradient_stats(model.critic, observations, actions, model.actor_q_reduction))
        stats.update(readouts(model.critic, actor, observations, actions, model.actor_q_reduction))
        per_subnet.append(stats)
    result = {f"train/{key}": float(th.stack([s[key] for s in per_subnet]).mean()) for key in per_subnet[0]}
    result["train/ent_coef"] = float(model._ent_coef())
    result["train/target_entropy"] = float(model.target_entropy) if isinstance(model.target_entropy, float) else np.nan
    return result


def one_step_probe(model: EnsembleSAC, env_id: str, n_probes: int = 10, horizon: int = 200, seed: int = 0) -> dict[str, float]:
    """
    Whether one deviation from the policy changes where it goes: from ``n_probes`` states that the deterministic
    policy reaches (a random 0-99 steps into an episode), the discounted return-to-go over ``horizon`` steps of
    following the policy, against taking one uniform random action first and then following it, from the same
    simulator state (MuJoCo's ``set_state``). A gait that absorbs any one-step deviation gives a small change, and no
    critic trained on it could point out of it.

    :param model: the policy (its deterministic actions) and its critic
    :param env_id: a MuJoCo env of gymnasium
    :return: ``probe/return_change`` (mean |G(random first) - G(policy)|), ``probe/return_to_go`` (mean G(policy)),
        ``probe/q_change`` (the critic's mean |Q(s, random) - Q(s, policy)| at the same states), or ``{}`` where the
        env is not a MuJoCo env
    :raise ValueError: where ``env_id`` is not registered
    """
    env = gym.make(env_id)
    sim = env.unwrapped
    if not hasattr(sim, "set_state") or not hasattr(sim, "data"):
        env.close()
        return {}
    rng = np.random.default_rng(seed)
    env.action_space.seed(seed)
    gamma = model.gamma
    changes, returns, q_changes = [], [], []

    def policy(obs: np.ndarray) -> np.ndarray:
        return model.predict(obs, deterministic=True)[0]

    def return_to_go(first: np.ndarray, snapshot: tuple[np.ndarray, np.ndarray, int]) -> float:
        sim.set_state(snapshot[0], snapshot[1])
        env._elapsed_steps = snapshot[2]  # type: ignore[attr-defined]
        total, action = 0.0, first
        for t in range(horizon):
            obs, reward, terminated, truncated, _ = env.step(action)
            total += gamma**t * float(reward)
            if terminated or truncated:
                break
            action = policy(obs)
        return total

    for probe in range(n_probes):
        obs, _ = env.reset(seed=seed + probe)
        for _ in range(int(rng.integers(0, 100))):
            obs, _, terminated, truncated, _ = env.step(policy(obs))
            if terminated or truncated:
                obs, _ = env.reset()
        snapshot = (sim.data.qpos.copy(), sim.data.qvel.copy(), getattr(env, "_elapsed_steps", 0))
        own, deviation = policy(obs), env.action_space.sample()
        followed, deviated = return_to_go(own, snapshot), return_to_go(deviation, snapshot)
        changes.append(abs(deviated - followed))
        returns.append(followed)
        with th.no_grad():
            obs_t = th.as_tensor(obs, dtype=th.float32).unsqueeze(0).repeat(2, 1)
            scaled = th.as_tensor(model.policy.scale_action(np.stack([own, deviation])), dtype=th.float32)
            q = model.critic.all_q_values(obs_t, scaled).mean(dim=0)[:, 0]
        q_changes.append(float((q[1] - q[0]).abs()))
    env.close()
    return {"probe/return_change": float(np.mean(changes)), "probe/return_to_go": float(np.mean(returns)),
            "probe/q_change": float(np.mean(q_changes))}  # fmt: skip


def run_env_id(run: Path) -> str | None:
    """:return: the env id a run trained on (its monitor file's header), or ``None``"""
    monitor = run / "0.monitor.csv"
    if not monitor.is_file():
        return None
    with open(monitor) as file:
        header = file.readline()
    return json.loads(header[1:]).get("env_id") if header.startswith("#") else None


def buffer_observations(buffer: Any, env_steps: int, n: int, rng: np.random.Generator) -> th.Tensor:
    """
    ``n`` observations drawn uniformly from the first ``env_steps`` transitions of a replay buffer: what the
    buffer held at that step, if it never wrapped around.
    """
    rows = env_steps // buffer.n_envs
    if buffer.full or rows > buffer.pos:
        raise ValueError(f"the replay buffer holds {buffer.pos * buffer.n_envs} transitions, fewer than {env_steps}")
    held = buffer.observations[:rows].reshape(rows * buffer.n_envs, *buffer.obs_shape)
    return th.as_tensor(held[rng.integers(len(held), size=n)], dtype=th.float32)


def checkpoint_steps(path: Path) -> int:
    return int(re.findall(r"_(\d+)_steps", path.name)[0])


def find_checkpoints(run: Path, steps: list[int] | None = None) -> dict[int, Path]:
    """
    :param run: a run folder with checkpoints ``rl_model_<N>_steps.zip``
    :param steps: the env steps wanted (default: every checkpoint)
    :return: env step -> checkpoint, in the order of the steps
    :raises ValueError: without checkpoints, or without one at a wanted step
    """
    checkpoints = {checkpoint_steps(p): p for p in run.glob("rl_model_*_steps.zip")}
    if not checkpoints:
        raise ValueError(f"{run}: no checkpoints rl_model_<N>_steps.zip (train with --save-freq)")
    chosen = sorted(checkpoints) if steps is None else steps
    missing = sorted(set(chosen) - set(checkpoints))
    if missing:
        raise ValueError(f"{run}: no checkpoint at env steps {missing} (have: {sorted(checkpoints)})")
    return {step: checkpoints[step] for step in chosen}


def diagnose_run(
    run: Path, algorithm: type[EnsembleSAC], steps: list[int] | None = None, n: int = 2560, seed: int = 0, probe: bool = True
) -> dict[int, dict[str, float]]:
    """
    :param run: a run folder with checkpoints (``rl_model_<N>_steps.zip``) and a replay buffer saved at or after the last
    :param algorithm: the class that trained it
    :param steps: env steps to report (default: every checkpoint)
    :param n: observations per checkpoint
    :param seed: seed of the draw of observations and of the policy's samples
    :param probe: also :func:`one_step_probe`, on the env of the run's monitor file (MuJoCo envs only)
    :return: env step -> diagnostics (with ``eval/mean_reward`` where an evaluation ran at that step)
    """
    buffers = sorted(run.glob("rl_model_replay_buffer_*_steps.pkl"), key=checkpoint_steps)
    if not buffers:
        raise ValueError(f"{run}: needs checkpoints and a replay buffer (train with --save-freq)")
    if list(run.glob("**/vecnormalize.pkl")):
        raise ValueError(f"{run}: observations are normalised (VecNormalize), which diagnose does not support")
    checkpoints = find_checkpoints(run, steps)
    chosen = list(checkpoints)
    evaluations: dict[int, float] = {}
    if (run / "evaluations.npz").is_file():
        data = np.load(run / "evaluations.npz")
        evaluations = {int(t): float(r.mean()) for t, r in zip(data["timesteps"], data["results"])}
    model = algorithm.load(checkpoints[chosen[0]], device="cpu")
    model.load_replay_buffer(buffers[-1])
    buffer = model.replay_buffer
    rng = np.random.default_rng(seed)
    results = {}
    for step in chosen:
        model = algorithm.load(checkpoints[step], device="cpu")
        observations = buffer_observations(buffer, step, n, rng)
        th.manual_seed(seed)
        results[step] = model_diagnostics(model, observations)
        env_id = run_env_id(run) if probe else None
        if env_id is not None:
            results[step].update(one_step_probe(model, env_id, seed=seed))
        if step in evaluations:
            results[step]["eval/mean_reward"] = evaluations[step]
    return results


def markdown_table(results: dict[str, dict[int, dict[str, float]]]) -> str:
    """
    :param results: run label -> :func:`diagnose_run`'s result
    :return: one row per env step and run (steps first, then the runs in order): evaluation return, every diagnostic
    """
    lines = ["| env step | run | eval return | " + " | ".join(title for _, title in COLUMNS) + " |"]
    lines.append("|---" * (len(COLUMNS) + 3) + "|")
    steps = sorted({step for by_step in results.values() for step in by_step})
    for step in steps:
        for label, by_step in results.items():
            if step not in by_step:
                continue
            values = by_step[step]
            cells = [f"{values[key]:.3g}" if key in values else "" for key, _ in COLUMNS]
            ret = values.get("eval/mean_reward")
            lines.append(f"| {step} | {label} | {'' if ret is None else f'{ret:.0f}'} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
