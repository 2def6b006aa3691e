"""
What one ``train`` call of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC` records and logs: its losses and
statistics stay on the device as 0-dim tensors until ONE device-to-host copy per env step, with the update counters.
"""

from dataclasses import dataclass, field
from typing import TypeVar

import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.type_aliases import MaybeCallback

from sb3_omnet.common.tensorboard import TensorBoardLayoutCallback
from sb3_omnet.core.callbacks import callback_list

SelfLoggedSAC = TypeVar("SelfLoggedSAC", bound="LoggedSAC")


class LoggedSAC(SAC):
    """SB3's ``SAC`` whose TensorBoard runs are named after the algorithm and get this package's dashboard."""

    def learn(
        self: SelfLoggedSAC,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfLoggedSAC:
        """SB3's ``learn``; the TensorBoard run is named after the algorithm (``OMNetSAC_1``, not SAC's ``SAC_1``)."""
        name = type(self).__name__ if tb_log_name is None else tb_log_name
        return super().learn(total_timesteps, callback, log_interval, name, reset_num_timesteps, progress_bar)

    def _init_callback(self, callback: MaybeCallback, progress_bar: bool = False) -> BaseCallback:
        # the TensorBoard dashboard for every run that logs to TensorBoard, not only the command line's
        callbacks = callback_list(callback)
        if not any(isinstance(c, TensorBoardLayoutCallback) for c in callbacks):
            callbacks.append(TensorBoardLayoutCallback())
        return super()._init_callback(callbacks, progress_bar)


@dataclass
class TrainRecord:
    """What one ``train`` call did, for its logs and update counters (losses and statistics as 0-dim tensors)."""

    critic_steps: list[int] = field(default_factory=list)  # the gradient steps that ran (not skipped as non-finite)
    critic_losses: list[th.Tensor] = field(default_factory=list)
    actor_steps: list[int] = field(default_factory=list)  # the gradient steps with an actor update
    actor_stats: list[dict[str, th.Tensor]] = field(default_factory=list)  # per actor update: logger key -> value


def count_updates(counts: th.Tensor, members: th.Tensor | None, steps: list[int]) -> None:
    """
    Add the members trained at ``steps`` to ``counts`` (in place).

    :param members: each gradient step's trained members, ``(G, k)``; ``None``: every member at each step
    :param steps: the gradient steps that ran (those skipped as non-finite left out)
    """
    if not steps:
        return
    if members is None:
        counts += len(steps)
        return
    if len(steps) < members.shape[0]:
        members = members[th.as_tensor(steps)]
    counts += th.bincount(members.flatten(), minlength=len(counts)).to(counts.device)


def fetch_scalars(
    record: TrainRecord, ent_coef: th.Tensor, critic_counts: th.Tensor, actor_counts: th.Tensor
) -> tuple[dict[str, float], list[float], list[float]]:
    """
    The env step's scalars with ONE device-to-host copy: each actor statistic is the mean over the actor updates that
    computed it.

    :return: logger key -> value, the critic members' update counts, the actor subnets'
    """
    nan = th.full((), float("nan"), device=ent_coef.device)
    scalars = {
        "train/critic_loss": th.stack(record.critic_losses).mean() if record.critic_losses else nan,
        "train/ent_coef": ent_coef.view(()).float(),
    }
    for key in dict.fromkeys(key for stats in record.actor_stats for key in stats):
        scalars[key] = th.stack([stats[key] for stats in record.actor_stats if key in stats]).mean()
    values = th.cat([th.stack(list(scalars.values())), critic_counts.float(), actor_counts.float()]).cpu().tolist()
    counts = values[len(scalars) :]
    return dict(zip(scalars, values)), counts[: len(critic_counts)], counts[len(critic_counts) :]


def write_logs(
    logger: Logger,
    logged: dict[str, float],
    n_updates: int,
    skipped: tuple[int, int, int],
    target_entropy: float | None,
    critic_counts: list[float] | None,
    critic_group: str,
    actor_counts: list[float] | None,
) -> None:
    """
    Record one env step's training logs.

    :param skipped: gradient steps, actor and Polyak updates dropped as non-finite (logged once there are any)
    :param target_entropy: the learned coefficient's target (``None``: a fixed coefficient, not logged)
    :param critic_counts: each critic member's update count (``None``: every member trained at every step, not logged)
    :param critic_group: the logger group of those counts (``"subnets"`` or ``"members"``)
    :param actor_counts: each actor subnet's update count (``None``: a dense actor)
    """
    if any(skipped):
        for name, skips in zip(("skipped_updates", "skipped_actor_updates", "skipped_polyak_updates"), skipped):
            logger.record(f"train/{name}", skips)
    logger.record("train/n_updates", n_updates, exclude="tensorboard")
    for key, value in logged.items():
        logger.record(key, value)
    if target_entropy is not None:
        logger.record("train/target_entropy", target_entropy)
    for group, counts, name in ((critic_group, critic_counts, "critic"), ("subnets", actor_counts, "actor")):
        for k, count in enumerate(counts or ()):
            logger.record(f"{group}/{name}_updates_{k}", count)
