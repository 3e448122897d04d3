"""The interface between the env and an actuator: one law per class, chosen by its config's `class_name`.

Each policy step the env tells the actuator what the other modules decided (the growth schedule's torque
limit, domain randomization's lost actions) through hooks an actuator may ignore; every physics substep it
asks `compute` for the torques that reach the motors, actuation latency included (`delay.py`).
"""

import torch

from legged_gym.actuators.delay import Delay


class Actuator:
    """Batched over robots: `(num_envs, num_joints)` torch tensors."""

    def __init__(self, cfg, num_envs: int, torque_bound: torch.Tensor, dt: float, default_dof_pos: torch.Tensor,
                 max_delay: int = 0, keep_sent: int = 0):
        self.cfg = cfg
        self.dt = dt
        self.torque_bound = torque_bound
        self.default_dof_pos = default_dof_pos
        self.tau = torch.zeros(num_envs, torque_bound.shape[0])  # torque sent to the motors
        self.zeta = torch.zeros(num_envs, torque_bound.shape[0])  # fatigue; zeros for a law without it
        self.delay = Delay(num_envs, torque_bound.shape[0], max_delay, keep_sent)

    def reset(self, env_ids: torch.Tensor, zeta0: torch.Tensor) -> None:
        self.tau[env_ids] = 0.0

    def set_torque_limit(self, tau_limit: float) -> None:
        """The growth schedule's hook; a law without a growing torque limit has nothing to set."""

    def lose_actions(self, lost: torch.Tensor) -> None:
        """Domain randomization's action loss for this policy step, (num_envs,) bool; ignored by default."""

    def compute(self, action: torch.Tensor, q: torch.Tensor, qdot: torch.Tensor) -> torch.Tensor:
        """One substep's torques at the motors for the held action and this instant's joint state."""
        raise NotImplementedError

    def sent(self, count: int) -> torch.Tensor:
        """`(num_envs, count, num_joints)`: what crossed the wire at the last `count` substeps, newest first (SATA:
        torques; PD: targets), including what latency still holds back; needs `keep_sent` >= count."""
        return self.delay.recent(count)

    def torque_request(self, action: torch.Tensor) -> torch.Tensor:
        """The policy's request in torque units."""
        raise NotImplementedError

    def deploy_spec(self, tau_limit: float) -> dict:
        """What a robot-side implementation needs, for deploy.json, at the deployed torque limit."""
        raise NotImplementedError
