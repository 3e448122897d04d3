"""The policy's two inputs built from deploy.json alone, as a robot computes them every policy step.

deploy.json (`spec.py`) lists each observation and history entry with
its `source`; this module maps a source to the quantity it names, scales it,
concatenates the entries in order and clips the observation. The history
keeps the newest frame last, starts as copies of the first frame, gets the
current frame before the policy is called, and is not clipped.
"""

from dataclasses import dataclass

import mujoco
import numpy as np

from legged_gym.utils.errors import ConfigError

SENT_SOURCE = "actuator.tau_sent"  # the torques the robot side sent at the last substeps, newest first


@dataclass
class RobotState:
    """One reading of the robot's sensors; joints in deploy.json's `joint_names` order."""
    quat: np.ndarray  # base orientation (w, x, y, z), base -> world
    gyro: np.ndarray  # base angular velocity [rad/s], base frame
    acc: np.ndarray  # specific force [m/s^2], base frame: what an accelerometer reads, +9.81 up at rest
    q: np.ndarray  # joint angles [rad]
    qdot: np.ndarray  # joint velocities [rad/s]


@dataclass
class ActuatorState:
    """What the robot side itself produced: the last torque, fatigue and action, and the torques of the last
    substeps, newest first, flattened (zeros before the first step)."""
    tau: np.ndarray
    zeta: np.ndarray
    action: np.ndarray
    sent: np.ndarray


def body_frame(quat: np.ndarray, v: np.ndarray) -> np.ndarray:
    """World vector v in the frame of orientation quat (w, x, y, z)."""
    inv, out = np.zeros(4), np.zeros(3)
    mujoco.mju_negQuat(inv, np.asarray(quat, dtype=np.float64))
    mujoco.mju_rotVecQuat(out, np.asarray(v, dtype=np.float64), inv)
    return out


def projected_gravity(quat: np.ndarray) -> np.ndarray:
    """The unit gravity direction (0, 0, -1) in the base frame."""
    return body_frame(quat, np.array([0.0, 0.0, -1.0]))


def source_values(state: RobotState, own: ActuatorState, cmd: np.ndarray, q_default: np.ndarray) -> dict:
    """Every `source` deploy.json may name, unscaled."""
    return {"imu.gyroscope": state.gyro, "imu.quaternion": projected_gravity(state.quat),
            "imu.accelerometer": state.acc, "joints.position": state.q - q_default, "joints.velocity": state.qdot,
            "command": cmd, "actuator.tau": own.tau, "actuator.zeta": own.zeta, "policy.action": own.action,
            SENT_SOURCE: own.sent}


class ObservationBuilder:
    """deploy.json's observation and history, for one robot."""

    def __init__(self, spec: dict):
        self.entries = spec["observation"]["entries"]
        self.clip = spec["observation"]["clip"]
        self.frame_entries = spec["history"]["frame"]
        self.length = spec["history"]["length"]
        self.q_default = np.asarray(spec["default_joint_pos"], dtype=np.float64)
        self.history = None

    def reset(self) -> None:
        self.history = None

    def __call__(self, state: RobotState, own: ActuatorState, cmd) -> tuple[np.ndarray, np.ndarray]:
        """(observation, flattened history) for this policy step; pushes the current frame."""
        values = source_values(state, own, np.asarray(cmd, dtype=np.float64), self.q_default)
        obs = self._concat(self.entries, values).clip(-self.clip, self.clip)
        frame = self._concat(self.frame_entries, values)
        if self.history is None:
            self.history = np.tile(frame, (self.length, 1))
        else:
            self.history = np.vstack([self.history[1:], frame])
        return obs, self.history.reshape(-1)

    @staticmethod
    def _concat(entries, values) -> np.ndarray:
        parts = []
        for e in entries:
            v = np.asarray(values[e["source"]], dtype=np.float64) * np.asarray(e["scale"])
            if v.shape != (e["size"],):
                raise ConfigError(f"deploy.json entry {e['name']!r} has size {e['size']}, its source gives {v.shape}")
            parts.append(v)
        return np.concatenate(parts)
