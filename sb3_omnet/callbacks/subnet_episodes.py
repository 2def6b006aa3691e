"""The subnet actor's rollout callback: OMNet draws one actor subnet per rollout episode (Section 3.3)."""

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback


class SubnetEpisodeCallback(BaseCallback):
    """
    At the end of each episode of each env (random warm-up episodes included), log which actor subnet
    drove it and draw the subnet that drives that env's next episode. ``OMNetSAC.learn`` adds it to the
    user's callbacks by itself.

    Logged: ``subnets/rollout_episodes_<k>`` (episodes driven by subnet k so far) and
    ``subnets/ep_rew_mean_<k>`` (mean return of those episodes since the last log dump).

    :param verbose: verbosity level
    """

    def _on_step(self) -> bool:
        acting = self.model.actor.acting  # type: ignore[attr-defined]
        dones = np.flatnonzero(self.locals["dones"])
        if len(dones) == 0 or acting is None:
            return True
        for env, subnet in zip(dones, acting.end_episodes(dones)):
            episode = self.locals["infos"][env].get("episode")
            if episode is not None:
                self.logger.record_mean(f"subnets/ep_rew_mean_{subnet}", float(episode["r"]))
        for subnet, count in enumerate(acting.episode_counts.tolist()):
            self.logger.record(f"subnets/rollout_episodes_{subnet}", count)
        return True
