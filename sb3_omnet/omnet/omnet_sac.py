"""
OMNetSAC: SAC whose critic and actor are each ONE network holding N masked subnetworks (the OMNet paper).

OMNet is an ensemble method whose members share one network. On the shared high-replay-ratio core
(:class:`sb3_omnet.core.ensemble_sac.EnsembleSAC`, where the update step reads top to bottom) it is
the ensemble configuration below, with ``N = subnets`` members that are masked views of one critic:

- critic step (every gradient step): train ONE random subnet i on
  ``y = r + gamma (1 - done) (min(Q'_{i1'}, Q'_{i2'})(s', a') - alpha log pi_{i''}(a'|s'))``,
  ``a' ~ pi_{i''}(.|s')``, with ``i1' != i2'`` random target subnets and ``i''`` a random actor subnet;
- actor step (every ``policy_delay`` gradient steps): a random actor subnet i maximises the mean Q of
  ALL N critic subnets, then the entropy coefficient is updated as in SAC;
- rollouts: each episode of each env is driven by one actor subnet drawn at its start
  (:class:`sb3_omnet.callbacks.subnet_episodes.SubnetEpisodeCallback`).

To read the whole update in one sitting, plain PyTorch and top to bottom, see ``examples/omnet_single_file.py``: the
same step, which ``tests/test_single_file.py`` checks against :meth:`OMNetSAC.train` parameter for parameter.
"""

from typing import Any, ClassVar

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback

from sb3_omnet.callbacks.subnet_episodes import SubnetEpisodeCallback
from sb3_omnet.common.validation import check_int
from sb3_omnet.core.arguments import take_aliases
from sb3_omnet.core.callbacks import callback_list
from sb3_omnet.core.ensemble_sac import EnsembleSAC
from sb3_omnet.omnet.policies import OMNET_POLICIES, OMNetSACPolicy


class OMNetSAC(EnsembleSAC):
    """
    OMNet on SAC, with the paper's settings by default: 5 subnets of sparsity 0.5 (policy kwargs), ONE critic
    network, layer normalisation, replay ratio 20, policy delay 20, batch 256, lr 3e-4, tau 0.005,
    gamma 0.99, learned entropy coefficient and 5000 warm-up steps.

    :param policy: ``"OMNetSACPolicy"`` (alias ``"MlpPolicy"``), ``"CnnPolicy"`` (images), ``"MultiInputPolicy"``
        (``Dict`` observations) or a policy class
    :param env: the environment or its registered id
    :param n_target_members: the TD target is the min over this many distinct random subnets (the paper: 2)
    :param n_updated_members: how many distinct random critic subnets each gradient step trains (the paper: 1);
        more is an ablation, with the sum of their MSE losses as REDQ's critics have
    :param n_target_subnets: the paper's name of ``n_target_members`` (an alias: give one of them)
    :param n_updated_subnets: the paper's name of ``n_updated_members`` (an alias)
    :param masked_updates: True (default): each optimizer step changes only the trained subnet's weights and
        their Adam moments; False: plain Adam, whose moments also move weights outside the subnet
    :param kwargs: every other argument of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`
        (``learning_rate``, ``gradient_steps``, ``policy_delay``, ``learning_starts``, ``seed``, ...)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {**OMNET_POLICIES.aliases(), "OMNetSACPolicy": OMNetSACPolicy}
    policy: OMNetSACPolicy
    aliases: ClassVar[dict[str, str]] = {"n_target_subnets": "n_target_members", "n_updated_subnets": "n_updated_members"}
    fixed_arguments = ("actor_q_reduction",)

    def __init__(
        self,
        policy: str | type[OMNetSACPolicy],
        env: GymEnv | str,
        n_target_members: int = 2,
        n_updated_members: int = 1,
        n_target_subnets: int | None = None,
        n_updated_subnets: int | None = None,
        masked_updates: bool = True,
        **kwargs: Any,
    ) -> None:
        for fixed in self.fixed_arguments:
            if fixed in kwargs:
                raise ValueError(f"{fixed} is fixed by OMNet (the actor maximises the mean Q of all subnets)")
        given = {"n_target_members": n_target_members, "n_updated_members": n_updated_members,
                 "n_target_subnets": n_target_subnets, "n_updated_subnets": n_updated_subnets}  # fmt: skip
        members = take_aliases("OMNetSAC", self.aliases, given, {"n_target_members": 2, "n_updated_members": 1})
        for name, paper in (("n_target_members", 2), ("n_updated_members", 1)):
            check_int(name, members[name], why=f"(the paper: {paper})")
        super().__init__(
            policy,
            env,
            n_updated_members=members["n_updated_members"],
            n_target_members=members["n_target_members"],
            actor_q_reduction="mean",
            masked_updates=masked_updates,
            **kwargs,
        )

    def _setup_model(self) -> None:
        super()._setup_model()
        self._start_rollouts()
        old_counts = self.__dict__.pop("rollout_episode_counts", None)  # loading a model saved by 0.1.0 before the rename
        if old_counts is not None and self.actor.acting is not None:
            self.actor.acting.episode_counts = th.as_tensor(old_counts, dtype=th.long)
            self.actor.subnet = self.actor.acting.rollout  # type: ignore[assignment]  # SB3 loads the saved "actor.subnet" here

    def _start_rollouts(self) -> None:
        """One fresh actor subnet per env (at construction and whenever ``learn`` resets the envs)."""
        if self.actor.acting is not None:
            self.actor.acting.start_rollouts(self.n_envs)

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, BaseCallback]:
        envs_reset = reset_num_timesteps or self._last_obs is None
        result = super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)
        if envs_reset:
            self._start_rollouts()
        return result

    def _init_callback(self, callback: MaybeCallback, progress_bar: bool = False) -> BaseCallback:
        callbacks = callback_list(callback)
        if self.actor.acting is not None and not any(isinstance(c, SubnetEpisodeCallback) for c in callbacks):
            callbacks.insert(0, SubnetEpisodeCallback())
        return super()._init_callback(callbacks, progress_bar)

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        if self.actor.acting is None:
            return state_dicts, variables
        return state_dicts, [*variables, "actor.acting.rollout", "actor.acting.episode_counts"]

    def save(self, *args: Any, **kwargs: Any) -> None:
        # SB3 rebuilds the policy from policy_kwargs: an eval_subnets set on model.actor.acting is saved through them
        if self.actor.acting is not None:
            self.policy_kwargs = {**self.policy_kwargs, "eval_subnets": self.actor.acting.eval_subnets}
        super().save(*args, **kwargs)

    @classmethod
    def load(cls, *args: Any, **kwargs: Any) -> "OMNetSAC":
        model = super().load(*args, **kwargs)
        model.actor.__dict__.pop("subnet", None)  # 0.1.0's name of acting.rollout, which the load has filled
        return model

    def resume_episodes(self) -> bool:
        exact = super().resume_episodes()
        if not exact:  # new episodes get new subnets; at an episode boundary the saved ones are the right ones
            self._start_rollouts()
        return exact

    def _sample_action(
        self, learning_starts: int, action_noise: ActionNoise | None = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.actor.acting is None:
            return super()._sample_action(learning_starts, action_noise, n_envs)
        with self.actor.acting.rollouts():  # each env acts with its episode's subnet
            return super()._sample_action(learning_starts, action_noise, n_envs)
