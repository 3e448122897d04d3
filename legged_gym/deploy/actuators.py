"""The actuators as deploy.json describes them, for one robot in numpy: the biomechanical model and the PD law.

Each runs every physics substep (sim_dt) with the policy's action held, on the
joint state of that substep; `tau` is the torque it produced last (after the
clip), the value the next observation reports. What it returns is the command
for the motor drivers (`MotorCommand`): that torque, or, for an export whose Hill
stage runs on the motor (`hill_on_motor`), the torque request and its damping gain.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class MotorCommand:
    """One substep's lowcmd per joint: the motor driver applies clip(tau - kd qdot, -bound, bound) with its own
    qdot of the moment the command arrives."""
    tau: np.ndarray
    kd: np.ndarray

    def torque(self, qdot: np.ndarray, bound: np.ndarray) -> np.ndarray:
        return np.clip(self.tau - self.kd * qdot, -bound, bound)

    def capped(self, tau: np.ndarray) -> "MotorCommand":
        """This command with its torque lowered to `tau` (the safety layer's soft start) and kd scaled with it, so
        that a Hill stage on the motor acts on the capped request."""
        scale = np.divide(np.abs(tau), np.abs(self.tau), out=np.zeros_like(self.kd), where=self.tau != 0)
        return MotorCommand(tau, self.kd * scale)


class BiomechanicalActuator:
    def __init__(self, spec: dict):
        a = spec["actuator"]
        self.kappa, self.gamma, self.beta, self.tau_limit = a["kappa"], a["gamma"], a["beta"], a["tau_limit"]
        self.stages = a["stages"]
        self.hill_on_motor = a.get("hill_on_motor", False)  # exports from before it ran the Hill stage here
        self.qdot_limit, self.bound = np.array(a["qdot_limit"]), np.array(a["torque_bound"])
        self.dt = spec["control"]["sim_dt"]
        self.reset()

    def reset(self) -> None:
        self.alpha = self.tau = self.zeta = np.zeros(len(self.bound))

    def step(self, action: np.ndarray, q: np.ndarray, qdot: np.ndarray) -> MotorCommand:
        drive = action * self.kappa / self.tau_limit
        alpha = np.tanh(drive) if self.stages["activation"] else drive
        if self.stages["smoothing"]:
            alpha = self.gamma * alpha + (1 - self.gamma) * self.alpha
        self.alpha = alpha
        request = self.tau_limit * alpha
        kd = np.abs(request) / self.qdot_limit if self.stages["hill"] else np.zeros_like(request)
        hill = MotorCommand(request, kd)
        self.tau = hill.torque(qdot, self.bound)
        if self.stages["fatigue"]:
            self.zeta = (self.zeta + np.abs(self.tau) * self.dt) * self.beta
        return hill if self.hill_on_motor else MotorCommand(self.tau, np.zeros_like(self.tau))


class PDActuator:
    """No fatigue: zeta stays 0."""

    def __init__(self, spec: dict):
        a = spec["actuator"]
        self.kp, self.kd, self.scale = a["stiffness"], a["damping"], a["action_scale"]
        self.q0, self.bound = np.array(spec["default_joint_pos"]), np.array(a["torque_bound"])
        self.reset()

    def reset(self) -> None:
        self.tau = self.zeta = np.zeros(len(self.bound))

    def step(self, action: np.ndarray, q: np.ndarray, qdot: np.ndarray) -> MotorCommand:
        target = self.q0 + self.scale * action
        self.tau = np.clip(self.kp * (target - q) - self.kd * qdot, -self.bound, self.bound)
        return MotorCommand(self.tau, np.zeros_like(self.tau))


ACTUATORS = {"biomechanical": BiomechanicalActuator, "pd": PDActuator}


def make_actuator(spec: dict):
    return ACTUATORS[spec["actuator"]["type"]](spec)
