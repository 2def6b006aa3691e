"""
A long run's replay buffer kept at the cost of its actions, so a repository can carry it across machines cheaply.

Each stash appends one *chunk* for the transitions added since the previous one: their actions, the observations where
the trajectory jumps (an episode's first observation), and a SHA-256 of every buffer array over the chunk. A chunk is
never rewritten, so each transition enters a git history once. :func:`rebuild_buffer` re-simulates the environment
from them (MuJoCo is deterministic on one build) and checks every array against its checksum, so a rebuilt buffer is
the saved one bit for bit, or the rebuild stops naming the first chunk and array that differ.

An episode's first observation fixes how its reset drew the initial state: by continuing the env's generator (an
automatic reset, or a resume at an episode boundary, whose generator the checkpoint restores), or by a generator seeded
again (the run's start, or a resume between episodes). The rebuild tries those in turn and keeps the one that gives
the stored observation exactly.
"""

import hashlib
import json
import pickle
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.buffers import ReplayBuffer

MANIFEST = "manifest.json"
_CHUNK = re.compile(r"^chunk_(\d+)_(\d+)\.npz$")
#: the buffer arrays a chunk's checksums cover, in ReplayBuffer's names
ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")


class StashError(ValueError):
    """A stash that does not belong to the buffer given, or one whose rebuild differs from what was stashed."""


def _digest(array: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()


def chunks(folder: str | Path) -> list[tuple[int, int, Path]]:
    """:return: the stash's chunks as ``(start, end, path)``, in order; :raise StashError: where they leave a gap"""
    found = sorted((int(m[1]), int(m[2]), p) for p in Path(folder).glob("chunk_*.npz") if (m := _CHUNK.match(p.name)))
    end = 0
    for start, stop, path in found:
        if start != end:
            raise StashError(f"{path}: starts at transition {start}, but the chunks before it end at {end}")
        end = stop
    return found


def _check_buffer(buffer: ReplayBuffer) -> None:
    if buffer.n_envs != 1 or buffer.optimize_memory_usage or buffer.full:
        raise StashError(
            "a stash holds a ReplayBuffer of one env, not full, without optimize_memory_usage "
            f"(this one: n_envs={buffer.n_envs}, optimize_memory_usage={buffer.optimize_memory_usage}, full={buffer.full})"
        )


def _checksums(buffer: ReplayBuffer, start: int, end: int) -> dict[str, str]:
    return {name: _digest(getattr(buffer, name)[start:end]) for name in ARRAYS}


def _jumps(buffer: ReplayBuffer, start: int, end: int) -> np.ndarray:
    """The transitions in [start, end) whose observation is not the previous one's next observation."""
    t = np.arange(max(start, 1), end)
    same = np.all(buffer.observations[t, 0] == buffer.next_observations[t - 1, 0], axis=-1)
    continuous = (buffer.dones[t - 1, 0] == 0) & same
    jumps = t[~continuous]
    return np.concatenate([[0], jumps]) if start == 0 and end > 0 else jumps


def append_chunk(buffer: ReplayBuffer, folder: str | Path, env_id: str, seed: int) -> Path | None:
    """
    Add to the stash in ``folder`` the transitions of ``buffer`` past its last chunk.

    :param buffer: the run's replay buffer (one env)
    :param folder: the stash's folder (created on the first call)
    :param env_id: the gymnasium id the run trained on
    :param seed: the seed of the run's training env
    :return: the new chunk, or ``None`` where the stash already holds every transition
    :raise StashError: where the stash's chunks are not this buffer's first transitions (another run)
    """
    _check_buffer(buffer)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    manifest = {
        "env_id": env_id,
        "seed": int(seed),
        "buffer_size": int(buffer.buffer_size),
        "handle_timeout_termination": bool(buffer.handle_timeout_termination),
    }
    path = folder / MANIFEST
    if path.exists():
        old = json.loads(path.read_text())
        if old != manifest:
            raise StashError(f"{path}: a stash of {old}, not of this run's {manifest}")
    else:
        path.write_text(json.dumps(manifest, indent=1) + "\n")
    end = 0
    for start, end, chunk in chunks(folder):
        with np.load(chunk) as stored:
            if end > buffer.pos or any(str(stored[f"sha256_{n}"]) != d for n, d in _checksums(buffer, start, end).items()):
                raise StashError(f"{chunk}: its transitions are not this buffer's (another run, or one restarted)")
    if end == buffer.pos:
        return None
    jumps = _jumps(buffer, end, buffer.pos)
    out = folder / f"chunk_{end:07d}_{buffer.pos:07d}.npz"
    arrays: dict[str, np.ndarray] = {
        "actions": buffer.actions[end : buffer.pos, 0],
        "jumps": jumps,
        "jump_observations": buffer.observations[jumps, 0],
        **{f"sha256_{n}": np.array(d) for n, d in _checksums(buffer, end, buffer.pos).items()},
    }
    np.savez_compressed(out, **arrays)  # type: ignore[arg-type]
    return out


def stash_buffer_file(buffer_path: str | Path, folder: str | Path, env_id: str, seed: int) -> Path | None:
    """:func:`append_chunk` for a buffer saved by ``model.save_replay_buffer`` (a pickle)."""
    with open(buffer_path, "rb") as file:
        buffer = pickle.load(file)
    return append_chunk(buffer, folder, env_id, seed)


def _resets(env: gym.Env, seed: int) -> Iterator[tuple[str, Callable[[], Any]]]:
    yield "the env's generator continued", lambda: env.reset()[0]
    yield "a generator seeded again", lambda: env.reset(seed=seed)[0]
    yield "a generator seeded again, its second draw", lambda: (env.reset(seed=seed), env.reset())[1][0]


def _reset_to(env: gym.Env, seed: int, observation: np.ndarray, where: int) -> np.ndarray:
    for _, reset in _resets(env, seed):
        obs = reset()
        if np.array_equal(obs, observation):
            return obs
    raise StashError(f"transition {where}: no reset of the env gives its stored first observation (another env or seed?)")


def rebuild_buffer(folder: str | Path, upto: int | None = None) -> ReplayBuffer:
    """
    Re-simulate the stash in ``folder`` into the replay buffer it was taken from.

    :param folder: the stash's folder
    :param upto: rebuild the first ``upto`` transitions (a chunk's end; default: every chunk)
    :return: the buffer, bit for bit as stashed
    :raise StashError: where a chunk's rebuilt arrays differ from their checksums (naming the chunk and the arrays)
    """
    folder = Path(folder)
    manifest = json.loads((folder / MANIFEST).read_text())
    found = chunks(folder)
    if upto is not None:
        if upto not in {end for _, end, _ in found}:
            raise StashError(f"{folder}: no chunk ends at transition {upto} (ends: {[end for _, end, _ in found]})")
        found = [c for c in found if c[1] <= upto]
    env = gym.make(manifest["env_id"])
    space = env.action_space
    assert isinstance(space, gym.spaces.Box)
    low, high = space.low, space.high
    buffer = ReplayBuffer(
        manifest["buffer_size"],
        env.observation_space,
        space,
        device="cpu",
        n_envs=1,
        handle_timeout_termination=manifest["handle_timeout_termination"],
    )
    obs: np.ndarray | None = None
    for start, end, path in found:
        with np.load(path) as stored:
            actions, jumps = stored["actions"], set(stored["jumps"].tolist())
            firsts = dict(zip(stored["jumps"].tolist(), stored["jump_observations"]))
            checks = {n: str(stored[f"sha256_{n}"]) for n in ARRAYS}
        for t in range(start, end):
            if t in jumps:
                obs = _reset_to(env, manifest["seed"], firsts[t], t)
            elif obs is None or buffer.dones[t - 1, 0]:
                raise StashError(f"{path}: transition {t} follows an episode's end but is not marked as a reset")
            scaled = actions[t - start]
            # SB3's unscale_action, as off-policy algorithms apply it to the buffer's action before env.step
            next_obs, reward, terminated, truncated, _ = env.step(low + (0.5 * (scaled + 1.0) * (high - low)))
            buffer.observations[t, 0] = obs
            buffer.next_observations[t, 0] = next_obs
            buffer.actions[t, 0] = scaled
            buffer.rewards[t, 0] = reward
            buffer.dones[t, 0] = terminated or truncated
            buffer.timeouts[t, 0] = truncated and not terminated
            obs = next_obs
        wrong = [n for n, d in _checksums(buffer, start, end).items() if d != checks[n]]
        if wrong:
            raise StashError(f"{path}: the rebuilt {', '.join(wrong)} differ from the stashed ones (another MuJoCo build?)")
    env.close()
    buffer.pos = found[-1][1] if found else 0
    return buffer


def rebuild_buffer_file(folder: str | Path, out: str | Path, upto: int | None = None) -> Path:
    """:func:`rebuild_buffer`, saved as ``model.save_replay_buffer`` saves (a pickle) to ``out``; :return: ``out``"""
    buffer = rebuild_buffer(folder, upto)
    out = Path(out)
    with open(out, "wb") as file:
        pickle.dump(buffer, file, protocol=pickle.HIGHEST_PROTOCOL)
    return out
