"""The TensorBoard dashboard: a custom-scalars layout that groups this package's logged values."""

from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import TensorBoardOutputFormat
from tensorboard.compat.proto.event_pb2 import Event, SessionLog

# category -> chart -> ["Multiline", [tag regexes]] (TensorBoard's custom_scalars plugin format); the curves of one
# chart share a unit, so that one axis reads them all
LAYOUT: dict[str, dict[str, list]] = {
    "Returns": {
        "train episode return": ["Multiline", [r"rollout/ep_rew_mean"]],
        "evaluation return": ["Multiline", [r"eval/mean_reward"]],
        "return per actor subnet": ["Multiline", [r"subnets/ep_rew_mean_\d+"]],
    },
    "Losses": {
        "critic loss": ["Multiline", [r"train/critic_loss"]],
        "actor loss": ["Multiline", [r"train/actor_loss"]],
        "entropy coefficient": ["Multiline", [r"train/ent_coef$"]],
        "entropy coefficient loss": ["Multiline", [r"train/ent_coef_loss"]],
    },
    "Value estimation": {
        "Q spread across critics / subnets": ["Multiline", [r"train/q_std"]],
        "Q bias (Q - G) and the soft return G": ["Multiline", [r"bias/mean$", r"bias/mc_return"]],
        "normalized Q bias (Q - G) / |mean G|": ["Multiline", [r"bias/normalized_.*"]],
    },
    "Policy": {
        "policy entropy and its target": ["Multiline", [r"train/entropy", r"train/target_entropy"]],
        "action std": ["Multiline", [r"train/action_std"]],
        "saturated fraction of actions": ["Multiline", [r"train/saturated_actions"]],
        "action-gradient of the Q the actor maximises": ["Multiline", [r"train/q_grad_norm"]],
        "agreement of the members' action-gradients": ["Multiline", [r"train/q_grad_ratio", r"train/q_grad_cosine"]],
        "Q spread over random actions (the critic's action-sensitivity)": ["Multiline", [r"train/q_action_spread"]],
        "spread of the actor subnets' actions": ["Multiline", [r"train/actor_subnet_spread"]],
        "dead units per hidden layer": ["Multiline", [r"train/(critic|actor)_dead_units_\d+"]],
    },
    "Subnets": {
        "critic subnet (or member) updates": ["Multiline", [r"(subnets|members)/critic_updates_\d+"]],
        "actor subnet updates": ["Multiline", [r"subnets/actor_updates_\d+"]],
        "rollout episodes per actor subnet": ["Multiline", [r"subnets/rollout_episodes_\d+"]],
    },
    "Speed": {
        "env steps per second": ["Multiline", [r"time/fps"]],
        "gradient steps per second": ["Multiline", [r"time/grad_steps_per_sec"]],
    },
}


class TensorBoardLayoutCallback(BaseCallback):
    """
    Write :data:`LAYOUT` into the run's TensorBoard events at the start of training, so that
    ``tensorboard --logdir runs`` opens with grouped charts comparing every run of the folder.

    A run resumed from a checkpoint at step T also writes TensorBoard's restart marker at T + 1 (what
    ``SummaryWriter(purge_step=T + 1)`` writes): TensorBoard then hides the points an interrupted attempt logged
    after T, which the resumed run logs again.
    """

    def _on_training_start(self) -> None:
        for output in self.model.logger.output_formats:
            if isinstance(output, TensorBoardOutputFormat):
                if self.model.num_timesteps > 0:
                    restart = Event(step=self.model.num_timesteps + 1, session_log=SessionLog(status=SessionLog.START))
                    file_writer = output.writer.file_writer
                    assert file_writer is not None, "SB3's SummaryWriter opens its file when created"
                    file_writer.add_event(restart)
                output.writer.add_custom_scalars(LAYOUT)
                output.writer.flush()

    def _on_step(self) -> bool:
        return True
