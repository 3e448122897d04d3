"""The safety layer between the policy and a real robot's motors.

Every control tick it caps the torque (ramped from 0 to the full bound over
the soft start) and checks the triggers; the first trigger latches damping
mode (kp = 0, kd = `damping`, tau = 0) until the program ends:
- a stale `lowstate`: the newest reading is older than `stale_s`;
- a joint past the robot's mechanical range (deploy.json's `mechanical_joint_limits`) by more than
  `mechanical_margin`: a reading a healthy robot cannot give (an encoder, a calibration or a stop has failed),
  never a joint the policy moved. A simulated stop yields under load, hence the margin: measured, a calf
  0.08 rad past it in this project's training scene, 0.16 (go2_sata) and 0.24 rad (go2_position) in Unitree's
  unitree_mujoco, whose joint limits are MuJoCo's default soft ones (docs/deploy.md);
- a base tilt over `max_tilt_deg` from upright;
- the remote's damping combination, or Ctrl-C (or SIGTERM): `trip`.
A joint past the range the policy was trained to keep (`joint_limits`, SATA's ranges) by more than
`joint_margin` is a warning, once per joint: the robot can go there, the policy should not.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from legged_gym.deploy.observation import RobotState, projected_gravity
from legged_gym.utils.errors import ConfigError


@dataclass
class SafetyCfg:
    soft_start_s: float = 1.0  # torque cap ramped from 0 to the motor bound
    stale_s: float = 0.020
    mechanical_margin: float = 0.3  # [rad] past the mechanical range: damping mode
    joint_margin: float = 0.2  # [rad] past the trained range: a warning
    max_tilt_deg: float = 60.0
    damping: float = 4.0  # kd [N m s/rad] in damping mode


class SafetyLayer:
    def __init__(self, cfg: SafetyCfg, spec: dict):
        self.cfg = cfg
        self.joint_names = spec["joint_names"]
        if "mechanical_joint_limits" not in spec:
            raise ConfigError("deploy.json has no mechanical_joint_limits (an export from before them), which the "
                              "safety layer protects: export the policy again with play.py.")
        mechanical = np.asarray(spec["mechanical_joint_limits"], dtype=np.float64)
        self.low, self.high = mechanical[:, 0] - cfg.mechanical_margin, mechanical[:, 1] + cfg.mechanical_margin
        trained = np.asarray(spec["joint_limits"], dtype=np.float64)
        self.warn_low, self.warn_high = trained[:, 0] - cfg.joint_margin, trained[:, 1] + cfg.joint_margin
        self.bound = np.asarray(spec["actuator"]["torque_bound"], dtype=np.float64)
        self.tripped: Optional[str] = None
        self.tripped_at: Optional[float] = None
        self.warned = np.zeros(len(self.joint_names), dtype=bool)
        self.warnings: list[tuple[float, str]] = []  # (t, text), each joint's first time past its trained range

    def trip(self, reason: str, t: float) -> None:
        if self.tripped is None:
            self.tripped, self.tripped_at = reason, t

    def check(self, state: RobotState, age_s: float, t: float) -> Optional[str]:
        """The reason for damping mode, latched at its first occurrence (None while all is well)."""
        if age_s > self.cfg.stale_s:
            self.trip(f"stale lowstate ({age_s * 1e3:.0f} ms old, limit {self.cfg.stale_s * 1e3:.0f} ms)", t)
        outside = np.flatnonzero((state.q < self.low) | (state.q > self.high))
        if outside.size:
            j = outside[0]
            self.trip(f"joint {self.joint_names[j]} at {state.q[j]:.2f} rad, past its mechanical range "
                      f"[{self.low[j]:.2f}, {self.high[j]:.2f}] (margin included)", t)
        self._warn_past_trained_range(state.q, t)
        tilt = np.degrees(np.arccos(np.clip(-projected_gravity(state.quat)[2], -1.0, 1.0)))
        if tilt > self.cfg.max_tilt_deg:
            self.trip(f"base tilted {tilt:.0f} deg (limit {self.cfg.max_tilt_deg:.0f})", t)
        return self.tripped

    def _warn_past_trained_range(self, q: np.ndarray, t: float) -> None:
        new = ((q < self.warn_low) | (q > self.warn_high)) & ~self.warned
        for j in np.flatnonzero(new):
            self.warnings.append((t, f"joint {self.joint_names[j]} at {q[j]:.2f} rad, past its trained range "
                                     f"[{self.warn_low[j]:.2f}, {self.warn_high[j]:.2f}] (margin included)"))
        self.warned |= new

    def cap(self, tau: np.ndarray, t: float) -> np.ndarray:
        """The torque the motors get during the soft start: the bound scaled by t / soft_start_s (t: since the
        policy started)."""
        ramp = min(t / self.cfg.soft_start_s, 1.0) if self.cfg.soft_start_s > 0 else 1.0
        return np.clip(tau, -ramp * self.bound, ramp * self.bound)


class LoopTiming:
    """Tick periods and compute times of a real-time loop, summarized on exit."""

    def __init__(self, period_s: float):
        self.period_s = period_s
        self.starts: list[float] = []
        self.compute: list[float] = []

    def record(self, start: float, end: float) -> None:
        self.starts.append(start)
        self.compute.append(end - start)

    def summary(self) -> str:
        if len(self.starts) < 2:
            return "loop timing: fewer than 2 ticks"
        periods = np.diff(self.starts) * 1e3
        compute = np.asarray(self.compute) * 1e3
        late = int(np.sum(periods > 1.5 * self.period_s * 1e3))
        return (f"loop timing: {len(self.starts)} ticks at {1 / self.period_s:.0f} Hz target; period mean "
                f"{periods.mean():.2f} ms, p99 {np.percentile(periods, 99):.2f} ms, max {periods.max():.2f} ms; "
                f"{late} ticks over 1.5x the period; compute mean {compute.mean():.2f} ms, max {compute.max():.2f} ms")
