"""SATA's biomechanical torque model (paper Sec. III-A, Table III).

The policy's action `a` is a torque request. Per joint and per physics substep
(the action is held across substeps, as in the release):

    activation   alpha_cur = tanh(a * kappa / tau_limit)
    smoothing    alpha_t   = gamma * alpha_cur + (1 - gamma) * alpha_{t-1}
    Hill muscle  tau       = tau_limit * alpha_t * (1 - sign(alpha_t) * qdot / qdot_limit)
    fatigue      zeta_t    = (zeta_{t-1} + |tau| * dt) * beta

Each stage can be switched off for the paper's ablations. The Hill factor is
unbounded above (a joint moving against its activation exceeds 1), so only the
motor's own torque bound (its MJCF ctrlrange) clips tau; the clipped tau is what
the policy observes, and what the motors get `latency` substeps later (`delay.py`).

Where the Hill stage runs (`hill_on_motor`): its velocity term is a damping
gain, tau_limit alpha (1 - sign(alpha) qdot / qdot_limit) = r - kd qdot with the
request r = tau_limit alpha and kd = |r| / qdot_limit, which a Go2's motor driver
applies itself (lowcmd: tau + kd (dq - qdot) with dq = 0). Sent that way, only r
and kd cross the wire and are late; the damping meets that instant's qdot, as
the PD baseline's law does. Without latency both are the same torque, bit for bit.
"""

from dataclasses import dataclass

import torch

from legged_gym.actuators.base import Actuator
from legged_gym.robots.go2 import QDOT_LIMIT


@dataclass
class BiomechanicalActuatorCfg:
    class_name: str = "BiomechanicalActuator"
    kappa: float = 5.0  # action scale (release: action_scale)
    gamma: float = 0.6  # smoothing ("hysteresis") of the activation
    beta: float = 0.9  # fatigue decay per substep
    qdot_limit: tuple[float, float, float] = QDOT_LIMIT  # hip, thigh, calf [rad/s]
    activation: bool = True  # tanh saturation; off: alpha = a * kappa / tau_limit
    smoothing: bool = True  # off: alpha_t = alpha_cur
    hill: bool = True  # off: tau = tau_limit * alpha
    fatigue: bool = True  # off: zeta = 0
    # the Hill stage on the motor driver, as its damping gain: the request and kd are late, qdot is not (above)
    hill_on_motor: bool = False


class BiomechanicalActuator(Actuator):
    """Batched actuator state and equations; the torque crosses the wire to the motors (`delay`)."""

    def __init__(self, cfg: BiomechanicalActuatorCfg, num_envs: int, torque_bound: torch.Tensor, dt: float,
                 default_dof_pos: torch.Tensor, max_delay: int = 0, keep_sent: int = 0):
        super().__init__(cfg, num_envs, torque_bound, dt, default_dof_pos, max_delay, keep_sent)
        num_joints = torque_bound.shape[0]
        if num_joints % 3:
            raise ValueError(f"Expected hip, thigh, calf per leg; got {num_joints} joints.")
        self.qdot_limit = torch.tensor(cfg.qdot_limit, dtype=torch.float32).repeat(num_joints // 3)
        self.alpha = torch.zeros(num_envs, num_joints)  # activation alpha_t
        self.hold = torch.zeros(num_envs, dtype=torch.bool)  # lost actions: the activation keeps its value
        self.tau_limit = None  # the growth schedule's, set before the first step

    def reset(self, env_ids: torch.Tensor, zeta0: torch.Tensor) -> None:
        self.alpha[env_ids] = 0.0
        self.tau[env_ids] = 0.0
        self.zeta[env_ids] = zeta0 if self.cfg.fatigue else 0.0

    def set_torque_limit(self, tau_limit: float) -> None:
        self.tau_limit = tau_limit

    def lose_actions(self, lost: torch.Tensor) -> None:
        self.hold = lost

    def compute(self, action: torch.Tensor, q: torch.Tensor, qdot: torch.Tensor) -> torch.Tensor:
        """One substep: the torques reaching the motors for joint velocities `qdot` (positions `q` unused): computed
        `delay` substeps ago, or, with the Hill stage on the motor, the request sent then meeting this `qdot`."""
        cfg, tau_limit, hold = self.cfg, self.tau_limit, self.hold
        drive = action * (cfg.kappa / tau_limit)
        alpha_cur = torch.tanh(drive) if cfg.activation else drive
        alpha = cfg.gamma * alpha_cur + (1.0 - cfg.gamma) * self.alpha if cfg.smoothing else alpha_cur
        # action loss: the activation keeps its previous value
        self.alpha = torch.where(hold.unsqueeze(1), self.alpha, alpha)
        request = tau_limit * self.alpha
        self.tau = self._motor_law(request, qdot)
        if cfg.fatigue:
            self.zeta = (self.zeta + self.tau.abs() * self.dt) * cfg.beta
        if cfg.hill_on_motor:
            return self._motor_law(self.delay(request), qdot)
        return self.delay(self.tau)

    def _motor_law(self, request: torch.Tensor, qdot: torch.Tensor) -> torch.Tensor:
        """The Hill stage and the motor's bound on a torque request (r - kd qdot, kd = |r| / qdot_limit)."""
        tau = request * (1.0 - torch.sign(request) * qdot / self.qdot_limit) if self.cfg.hill else request
        return torch.clamp(tau, -self.torque_bound, self.torque_bound)

    def torque_request(self, action: torch.Tensor) -> torch.Tensor:
        """The policy's request in torque units, kappa a (what the paper plots against tau)."""
        return action * self.cfg.kappa

    def deploy_spec(self, tau_limit: float) -> dict:
        """What a robot-side implementation needs, for deploy.json (at the deployed torque limit)."""
        cfg = self.cfg
        on_motor = cfg.hill_on_motor and cfg.hill
        return {"type": "biomechanical",
                "equations": ["alpha_cur = tanh(a * kappa / tau_limit)",
                              "alpha = gamma * alpha_cur + (1 - gamma) * alpha_prev",
                              "tau = clip(tau_limit * alpha * (1 - sign(alpha) * qdot / qdot_limit), -torque_bound, torque_bound)",
                              "zeta = (zeta_prev + |tau| * sim_dt) * beta"],
                "stages": {"activation": cfg.activation, "smoothing": cfg.smoothing, "hill": cfg.hill,
                           "fatigue": cfg.fatigue},
                "hill_on_motor": on_motor,
                "lowcmd": ("tau = tau_limit * alpha, kd = |tau| / qdot_limit: the motor driver applies the Hill "
                           "stage, tau - kd * qdot" if on_motor else "tau, kd = 0"),
                "kappa": cfg.kappa, "gamma": cfg.gamma, "beta": cfg.beta, "tau_limit": tau_limit,
                "qdot_limit": self.qdot_limit.tolist(), "torque_bound": self.torque_bound.tolist()}
