"""Training stages after the first: what changes at a given policy step of a run.

The turning stage is go2_sata_robot's: the hand-made recipe trained go2_sata_fast (the paper's reward and
commands) to iteration 600 and only then go2_sata_fast_turning's yaw weight and pure turns; the turning
reward from the first iteration delays standing up (docs/training_log.md, session 10: standing fraction 0.004
at iteration 300 against 0.04), and a from-scratch go2_sata_robot run with it had 0.5 % standing at iteration
470 (G 0.73). The step counts from the run's first policy step (24 per iteration) and checkpoints keep it.
"""

from dataclasses import dataclass


@dataclass
class TurningStageCfg:
    # policy steps into the run from which the robot is taught to turn in place; 0: no stage (the task's own
    # reward and commands throughout)
    from_steps: int = 0
    tracking_yaw: float = 25.0  # the tracking-yaw weight from then on (go2_sata_turning's)
    min_lin_vel_norm: float = 0.25  # [m/s] and linear commands below this become pure turns


def in_turning_stage(cfg: TurningStageCfg, policy_step: int) -> bool:
    return 0 < cfg.from_steps <= policy_step


def final_stage(env_cfg) -> None:
    """A task's config as its training ends (evaluation, fitting and deployment run there): its turning stage's
    weight and command rule in place, no stage left to enter."""
    turning = env_cfg.turning
    if turning.from_steps:
        env_cfg.rewards.scales.tracking_yaw = turning.tracking_yaw
        env_cfg.commands.min_lin_vel_norm = turning.min_lin_vel_norm
        turning.from_steps = 0
