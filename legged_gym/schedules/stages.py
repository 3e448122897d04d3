"""Training stages after the first: what changes at a given policy step of a run.

go2_sata_robot's robot side starts with the turning stage: until then the robot learns to stand and walk as
go2_sata_fast does, against SATA's joint stops, and from then on its joints stop where the Go2's do
(`asset.mechanical_stops_from_steps`) and the soft-limit penalty weighs more (`joint_limits`), the one thing
keeping them in the trained range once the stops are the Go2's (go2_sata_robot has no joint-limit
termination); once the latency is in, its joints are randomized (`domain_rand.joint_dynamics.ramp_start_steps`,
opened over `ramp_steps`). With
the robot side from the first iteration four from-scratch runs lay on the ground to iteration 300-500
(docs/training.md).

The turning stage is go2_sata_robot's: the hand-made recipe trained go2_sata_fast (the paper's reward and
commands) to iteration 600 and only then go2_sata_fast_turning's yaw weight and pure turns; the turning
reward from the first iteration delays standing up (docs/training.md: standing fraction 0.004
at iteration 300 against 0.04), and a from-scratch go2_sata_robot run with it had 0.5 % standing at iteration
470 (G 0.73). The step counts from the run's first policy step (24 per iteration) and checkpoints keep it.
"""

from dataclasses import dataclass


@dataclass
class TurningStageCfg:
    # policy steps into the run from which the robot is taught to turn in place; 0: no stage (the task's own
    # reward and commands throughout)
    from_steps: int = 0
    tracking_yaw: float = 25.0  # the tracking-yaw weight of pure turns from then on (go2_sata_turning's)
    # and of commands with a linear part: at the paper's 5 a from-scratch go2_sata_robot never learned to turn in
    # place; at 25 with the paper's commands it stood still when asked for 1.5 m/s and a turn (docs/training.md)
    walking_tracking_yaw: float = 25.0
    # the tracking-x and -y weights from then on (the paper's 10 and 5 until then): against yaw weight 25 walking
    # at 1.5 m/s earned what standing still does, and a from-scratch go2_sata_robot stopped walking there by
    # iteration 900; at twice the paper's a run of it never did (docs/training.md)
    tracking_x: float = 20.0
    tracking_y: float = 10.0
    # the soft-limit penalty's weight from then on (the paper's -5 until then): with the Go2's stops and no
    # joint-limit termination this penalty alone keeps the joints in the trained range (docs/training.md)
    joint_limits: float = -20.0
    # [m/s^2] and the yaw-rate draw of a walking command scaled into |yaw| <= this / |(vx, vy)|, a turn the gait
    # can make at that speed (0: the task's draw); see `commands.max_turn_accel`
    max_turn_accel: float = 1.0
    min_lin_vel_norm: float = 0.25  # [m/s] and linear commands below this become pure turns
    pure_turn_share: float = 0.0  # and this share of all fresh commands too


def in_turning_stage(cfg: TurningStageCfg, policy_step: int) -> bool:
    return 0 < cfg.from_steps <= policy_step


def turning_reward_scales(cfg: TurningStageCfg) -> dict[str, float]:
    """The reward weights the turning stage sets (tracking yaw: on commands with a linear part)."""
    return {"tracking_x": cfg.tracking_x, "tracking_y": cfg.tracking_y, "tracking_yaw": cfg.walking_tracking_yaw,
            "joint_limits": cfg.joint_limits}


def ramp_fraction(step: int, start: int, steps: int) -> float:
    """How far a ramp of `steps` policy steps from `start` has come at `step`: 0 before it, 1 from its end (and
    at once when `steps` is 0)."""
    if step < start:
        return 0.0
    return 1.0 if steps <= 0 else min(1.0, (step - start) / steps)


def final_stage(env_cfg) -> None:
    """A task's config as its training ends (evaluation, fitting and deployment run there): its turning stage's
    yaw weights and command rules in place, the joint ranges open and the joint-limit termination on, no stage
    left to enter."""
    joints = env_cfg.domain_rand.joint_dynamics
    joints.ramp_start_steps = joints.ramp_steps = 0
    env_cfg.asset.termination_from_steps = env_cfg.asset.mechanical_stops_from_steps = 0
    turning = env_cfg.turning
    if turning.from_steps:
        env_cfg.rewards.pure_turn_tracking_yaw = turning.tracking_yaw
        for name, weight in turning_reward_scales(turning).items():
            setattr(env_cfg.rewards.scales, name, weight)
        env_cfg.commands.max_turn_accel = turning.max_turn_accel
        env_cfg.commands.min_lin_vel_norm = turning.min_lin_vel_norm
        env_cfg.commands.pure_turn_share = turning.pure_turn_share
        turning.from_steps = 0
