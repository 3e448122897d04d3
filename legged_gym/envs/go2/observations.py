"""The Go2's observation terms, one record each: the env's source, the robot's source, scale, noise, units and
meaning. A task's observation is a layout of these names (`Go2Robot.OBS_LAYOUT`); the estimator's history
frame is `HISTORY_FRAME`; the export writes both to deploy.json from this table, and the robot side
(`deploy/observation.py`) computes each `robot_source` from the robot's sensors.

Adding an observation is one record here and its name in a layout.
"""

from dataclasses import dataclass
from typing import Callable, Optional

ACC_SCALE = 0.1  # IMU specific force [m/s^2] to O(1) estimator inputs
# substeps of sent torques a policy may observe: with up to 25 ms (5 substeps) of actuation latency, every
# torque not yet at the motors is among the last 5 sent
SENT_FRAMES = 5
SENT_SOURCE = "actuator.tau_sent"


@dataclass(frozen=True)
class ObsTerm:
    name: str
    per_joint: bool  # one value per joint; otherwise 3
    scale: Callable  # (cfg.obs_scales) -> the scale, a number or one per component
    noise: Optional[Callable]  # (cfg.noise) -> uniform half-width before scaling (x noise_level); None: none
    env_source: Callable  # (env) -> (num_envs, size) unscaled values
    robot_source: str  # deploy.json's `source`: what a robot reads it from
    frame: str
    units: str
    meaning: str
    frames: int = 1  # values per component: substeps of a record, newest first


TERMS = {t.name: t for t in (
    ObsTerm("v", False, lambda s: s.lin_vel, lambda n: n.lin_vel, lambda env: env.base_lin_vel,
            "estimator", "base", "m/s", "base linear velocity; the velocity estimator's output at deployment"),
    ObsTerm("w", False, lambda s: s.ang_vel, lambda n: n.ang_vel, lambda env: env.base_ang_vel,
            "imu.gyroscope", "base", "rad/s", "base angular velocity, as the IMU gyroscope reads it"),
    ObsTerm("g", False, lambda s: 1.0, lambda n: n.gravity, lambda env: env.projected_gravity,
            "imu.quaternion", "base", "1", "gravity direction (0, 0, -1) rotated into the base frame by the "
            "inverse of the IMU orientation quaternion (w, x, y, z)"),
    ObsTerm("cmd", False, lambda s: list(s.commands), None, lambda env: env.commands,
            "command", "base, heading-aligned", "m/s, m/s, rad/s", "the operator's command [vx, vy, yaw rate]"),
    ObsTerm("q - q_default", True, lambda s: s.dof_pos, lambda n: n.dof_pos,
            lambda env: env.dof_pos - env.default_dof_pos,
            "joints.position", "joint", "rad", "joint angle minus default_joint_pos"),
    ObsTerm("qdot", True, lambda s: s.dof_vel, lambda n: n.dof_vel, lambda env: env.dof_vel,
            "joints.velocity", "joint", "rad/s", "joint velocity"),
    ObsTerm("tau", True, lambda s: 1.0, None, lambda env: env.actuator.tau,
            "actuator.tau", "joint", "N m", "the actuator's torque at the last physics substep of the previous "
            "policy step, after its clip to torque_bound (before any safety ramp); zeros before the first step"),
    ObsTerm("zeta", True, lambda s: 1.0, lambda n: n.fatigue, lambda env: env.actuator.zeta,
            "actuator.zeta", "joint", "N m s", "the actuator's fatigue after that substep; zeros at start"),
    ObsTerm("last_action", True, lambda s: 1.0, None, lambda env: env.actions,
            "policy.action", "joint", "1", "the policy's previous output, after the action clip; zeros at start"),
    ObsTerm("tau_sent", True, lambda s: 1.0, None, lambda env: env.actuator.sent(SENT_FRAMES).flatten(1),
            SENT_SOURCE, "joint", "N m", f"the actuator's torques at the last {SENT_FRAMES} physics substeps, newest "
            "first, as sent to the motors: the ones actuation latency still holds back are among them; zeros before "
            "the first step", frames=SENT_FRAMES),
    ObsTerm("acc", False, lambda s: ACC_SCALE, None, lambda env: env.imu_acc,
            "imu.accelerometer", "base (IMU site)", "m/s^2", "specific force as an accelerometer reads it: "
            "gravity included, +9.81 on z when the robot rests level"),
)}

# every Go2 policy's estimator reads the same sensors: 11 frames of these, as the policy sees them
HISTORY_FRAME = ("q - q_default", "qdot", "acc", "w", "g")
