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

from legged_gym.actuators.delay import Delay


@dataclass
class PDActuatorCfg:
    stiffness: float = 20.0  # Kp [N m/rad]
    damping: float = 0.5  # Kd [N m s/rad]
    action_scale: float = 0.25  # [rad] per unit of action


class PDActuator:
    """Batched PD law, `(num_envs, num_joints)` torch tensors; the interface of `BiomechanicalActuator`."""

    def __init__(self, cfg: PDActuatorCfg, num_envs: int, torque_bound: torch.Tensor, dt: float,
                 default_dof_pos: torch.Tensor, max_delay: int = 0):
        self.cfg = cfg
        self.dt = dt
        self.torque_bound = torque_bound
        self.default_dof_pos = default_dof_pos
        self.zeta = torch.zeros(num_envs, torque_bound.shape[0])  # no fatigue: observed as zeros
        self.tau = torch.zeros(num_envs, torque_bound.shape[0])
        self.delay = Delay(num_envs, torque_bound.shape[0], max_delay)  # zero action in flight: the default pose

    def reset(self, env_ids: torch.Tensor, zeta0: torch.Tensor) -> None:
        self.tau[env_ids] = 0.0

    def compute(self, action: torch.Tensor, q: torch.Tensor, qdot: torch.Tensor, tau_limit: float,
                hold: torch.Tensor) -> torch.Tensor:
        """One substep's torques, toward the target sent `delay` substeps ago; `tau_limit` and `hold` belong to
        the biomechanical model and are unused."""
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
