"""The Go2's observation terms, one record each: the env's source, the robot's source, scale, noise, units and
meaning. A task's observation is a layout of these names (`Go2Robot.OBS_LAYOUT`); the estimator's history
frame is `HISTORY_FRAME`; the export writes both to deploy.json from this table, and the robot side
(`deploy/observation.py`) computes each `robot_source` from the robot's sensors.

Each term also states its left-right mirror (`MIRRORS`), from which the symmetry extension mirrors whole
observations (`mirror_map`). Adding an observation is one record here and its name in a layout.
"""

from dataclasses import dataclass
from typing import Callable, Optional

from legged_gym.robots import go2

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
    mirror: str  # a key of MIRRORS: how the term reads on the robot mirrored left to right
    frames: int = 1  # values per component: substeps of a record, newest first


TERMS = {t.name: t for t in (
    ObsTerm("v", False, lambda s: s.lin_vel, lambda n: n.lin_vel, lambda env: env.base_lin_vel,
            "estimator", "base", "m/s", "base linear velocity; the velocity estimator's output at deployment",
            mirror="polar"),
    ObsTerm("w", False, lambda s: s.ang_vel, lambda n: n.ang_vel, lambda env: env.base_ang_vel,
            "imu.gyroscope", "base", "rad/s", "base angular velocity, as the IMU gyroscope reads it", mirror="axial"),
    ObsTerm("g", False, lambda s: 1.0, lambda n: n.gravity, lambda env: env.projected_gravity,
            "imu.quaternion", "base", "1", "gravity direction (0, 0, -1) rotated into the base frame by the "
            "inverse of the IMU orientation quaternion (w, x, y, z)", mirror="polar"),
    ObsTerm("cmd", False, lambda s: list(s.commands), None, lambda env: env.commands,
            "command", "base, heading-aligned", "m/s, m/s, rad/s", "the operator's command [vx, vy, yaw rate]",
            mirror="command"),
    ObsTerm("q - q_default", True, lambda s: s.dof_pos, lambda n: n.dof_pos,
            lambda env: env.dof_pos - env.default_dof_pos,
            "joints.position", "joint", "rad", "joint angle minus default_joint_pos", mirror="joint"),
    ObsTerm("qdot", True, lambda s: s.dof_vel, lambda n: n.dof_vel, lambda env: env.dof_vel,
            "joints.velocity", "joint", "rad/s", "joint velocity", mirror="joint"),
    ObsTerm("tau", True, lambda s: 1.0, None, lambda env: env.actuator.tau,
            "actuator.tau", "joint", "N m", "the actuator's torque at the last physics substep of the previous "
            "policy step, after its clip to torque_bound (before any safety ramp); zeros before the first step",
            mirror="joint"),
    ObsTerm("zeta", True, lambda s: 1.0, lambda n: n.fatigue, lambda env: env.actuator.zeta,
            "actuator.zeta", "joint", "N m s", "the actuator's fatigue after that substep; zeros at start",
            mirror="joint_magnitude"),
    ObsTerm("last_action", True, lambda s: 1.0, None, lambda env: env.actions,
            "policy.action", "joint", "1", "the policy's previous output, after the action clip; zeros at start",
            mirror="joint"),
    ObsTerm("tau_sent", True, lambda s: 1.0, None, lambda env: env.actuator.sent(SENT_FRAMES).flatten(1),
            SENT_SOURCE, "joint", "N m", f"the actuator's torques at the last {SENT_FRAMES} physics substeps, newest "
            "first, as sent to the motors: the ones actuation latency still holds back are among them; zeros before "
            "the first step", mirror="joint", frames=SENT_FRAMES),
    ObsTerm("acc", False, lambda s: ACC_SCALE, None, lambda env: env.imu_acc,
            "imu.accelerometer", "base (IMU site)", "m/s^2", "specific force as an accelerometer reads it: "
            "gravity included, +9.81 on z when the robot rests level", mirror="polar"),
)}

# every Go2 policy's estimator reads the same sensors: 11 frames of these, as the policy sees them
HISTORY_FRAME = ("q - q_default", "qdot", "acc", "w", "g")

# the mirror of a base-frame 3-vector, one sign per component: the robot mirrored in its sagittal (x-z) plane
MIRRORS = {
    "polar": (1.0, -1.0, 1.0),  # velocity, gravity, specific force: y changes sign
    "axial": (-1.0, 1.0, -1.0),  # angular velocity: roll and yaw rates change sign, pitch rate does not
    "command": (1.0, -1.0, -1.0),  # [vx, vy, yaw rate]: sideways and turning commands change sign
    "joint": None,  # per joint, signed: legs swapped, hips negated (`go2.mirror_joints`)
    "joint_magnitude": None,  # per joint, unsigned (fatigue): legs swapped
}


def mirror_map(names, joint_names) -> tuple[list[int], list[float]]:
    """The mirror of the concatenation of terms `names`: `mirrored[i] = sign[i] * x[index[i]]`."""
    index, sign = [], []
    joint_index, joint_sign = go2.mirror_joints(joint_names)
    for name in names:
        term = TERMS[name]
        if term.per_joint:
            width, part_index = len(joint_names), joint_index
            part_sign = joint_sign if term.mirror == "joint" else [1.0] * width
        else:
            width, part_index, part_sign = 3, [0, 1, 2], list(MIRRORS[term.mirror])
        for _ in range(term.frames):
            start = len(index)
            index += [start + i for i in part_index]
            sign += part_sign
    return index, sign
