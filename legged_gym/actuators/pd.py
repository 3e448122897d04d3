"""Joint PD control, the position-based baseline's actuator (legged_gym / unitree_rl_gym's `control_type = "P"`).

The policy's action is a joint-position offset. Per joint and per physics
substep, with the action held across the substeps of a policy step:

    q_target = q_default + action_scale * a
    tau      = clip(Kp (q_target - q) - Kd qdot, -bound, bound)

`bound` is the motor's torque bound (its MJCF ctrlrange). The PD law runs on
the motor driver, as a Go2's does: with actuation latency the target crosses
the wire `latency` substeps late (`delay.py`) and meets that instant's q and
qdot. No activation, smoothing or fatigue (`zeta` stays 0).
"""

from dataclasses import dataclass

import torch

from legged_gym.actuators.base import Actuator


@dataclass
class PDActuatorCfg:
    class_name: str = "PDActuator"
    stiffness: float = 20.0  # Kp [N m/rad]
    damping: float = 0.5  # Kd [N m s/rad]
    action_scale: float = 0.25  # [rad] per unit of action


class PDActuator(Actuator):
    """Batched PD law; the target crosses the wire to the motor drivers (`delay`). No growth, no action loss."""

    def compute(self, action: torch.Tensor, q: torch.Tensor, qdot: torch.Tensor) -> torch.Tensor:
        """One substep's torques, toward the target sent `delay` substeps ago."""
        cfg = self.cfg
        target = self.default_dof_pos + cfg.action_scale * self.delay(action)
        tau = cfg.stiffness * (target - q) - cfg.damping * qdot
        self.tau = torch.clamp(tau, -self.torque_bound, self.torque_bound)
        return self.tau

    def torque_request(self, action: torch.Tensor) -> torch.Tensor:
        """The policy's request in torque units: the stiffness torque of its target offset, Kp x scale x a."""
        return action * (self.cfg.stiffness * self.cfg.action_scale)

    def deploy_spec(self, tau_limit: float) -> dict:
        """What a robot-side implementation needs, for deploy.json (`tau_limit` does not apply)."""
        cfg = self.cfg
        return {"type": "pd",
                "equations": ["q_target = default_joint_pos + action_scale * a",
                              "tau = clip(stiffness * (q_target - q) - damping * qdot, -torque_bound, torque_bound)"],
                "stiffness": cfg.stiffness, "damping": cfg.damping, "action_scale": cfg.action_scale,
                "torque_bound": self.torque_bound.tolist()}
