"""The safety layer between the policy and a real robot's motors.

Every control tick it caps the torque (ramped from 0 to the full bound over
the soft start) and checks the triggers; the first trigger latches damping
mode (kp = 0, kd = `damping`, tau = 0) until the program ends:
- a stale `lowstate`: the newest reading is older than `stale_s`;
- a joint beyond SATA's limits (deploy.json's `joint_limits`) by more than `joint_margin`;
- a base tilt over `max_tilt_deg` from upright;
- Ctrl-C (or SIGTERM).
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from legged_gym.deploy.observation import RobotState, projected_gravity


@dataclass
class SafetyCfg:
    soft_start_s: float = 1.0  # torque cap ramped from 0 to the motor bound
    stale_s: float = 0.020
    joint_margin: float = 0.2  # [rad] beyond the policy's joint limits
    max_tilt_deg: float = 60.0
    damping: float = 4.0  # kd [N m s/rad] in damping mode


class SafetyLayer:
    def __init__(self, cfg: SafetyCfg, spec: dict):
        self.cfg = cfg
        self.joint_names = spec["joint_names"]
        limits = np.asarray(spec["joint_limits"], dtype=np.float64)
        self.low, self.high = limits[:, 0] - cfg.joint_margin, limits[:, 1] + cfg.joint_margin
        self.bound = np.asarray(spec["actuator"]["torque_bound"], dtype=np.float64)
        self.tripped: Optional[str] = None
        self.tripped_at: Optional[float] = None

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
            self.trip(f"joint {self.joint_names[j]} at {state.q[j]:.2f} rad, beyond its limits "
                      f"[{self.low[j]:.2f}, {self.high[j]:.2f}] (margin included)", t)
        tilt = np.degrees(np.arccos(np.clip(-projected_gravity(state.quat)[2], -1.0, 1.0)))
        if tilt > self.cfg.max_tilt_deg:
            self.trip(f"base tilted {tilt:.0f} deg (limit {self.cfg.max_tilt_deg:.0f})", t)
        return self.tripped

    def cap(self, tau: np.ndarray, t: float) -> np.ndarray:
        """The torque the motors get during the soft start: the bound scaled by t / soft_start_s."""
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
