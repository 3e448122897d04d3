"""The excitation a Go2 hung on a stand gets: per joint, a multisine in torque around a soft position hold.

Why this signal: viscous damping shows in the torque that grows with speed, friction loss in the torque at
each reversal, armature in the torque that accelerates the rotor (it grows with frequency), motor strength in
the response to the requested torque against gravity (which it does not scale), the latency in the phase of
the response at the higher frequencies. A multisine spans 0.25-8 Hz at once; its slow amplitude modulation
sweeps the speed, so that speed-proportional and constant torques separate; each joint has its own
frequencies, so that no joint's response is mistaken for another's. The soft hold (PD in software, on the
lowstate) keeps each joint near the standing pose against gravity.

Bounds: the torque is clipped to `torque_max` (below the motors' bound); a joint outside its trained range
less `range_margin`, or faster than `max_speed`, is a trigger: damping mode for the rest of the run.
"""

from dataclasses import asdict, dataclass, field
from typing import Optional

import numpy as np

from legged_gym.robots import go2

MAX_SECONDS = 60.0


@dataclass
class ExcitationCfg:
    seconds: float = MAX_SECONDS
    # the soft hold per joint type, [N m/rad] and [N m s/rad]: the calf's light link with 20 ms of latency
    # oscillates under more than 0.5 N m s/rad of delayed damping
    kp: dict = field(default_factory=lambda: {"hip": 12.0, "thigh": 12.0, "calf": 8.0})
    kd: dict = field(default_factory=lambda: {"hip": 0.8, "thigh": 0.8, "calf": 0.3})
    amplitude: dict = field(default_factory=lambda: {"hip": 5.0, "thigh": 6.0, "calf": 2.5})  # [N m] peak
    f_low: float = 0.25  # [Hz]
    f_high: float = 8.0  # [Hz]
    sines_per_joint: int = 8
    modulation_s: float = 15.0  # [s] the period of the slow amplitude modulation
    ramp_s: float = 2.0  # [s] fade in and out
    torque_max: float = 10.0  # [N m] the excitation's clip, every joint
    range_margin: float = 0.15  # [rad] inside the trained range
    max_speed: float = 15.0  # [rad/s]
    max_foot_force: float = 20.0  # the lowstate's foot_force (its own units) a hanging foot stays under
    seed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)


class Excitation:
    """The excitation torque at time t on the lowstate (q, dq); and the triggers that end it."""

    def __init__(self, cfg: ExcitationCfg, spec: dict):
        self.cfg = cfg
        self.names = spec["joint_names"]
        n = len(self.names)
        self.hold = np.array(go2.pose(self.names, go2.STANDING))
        limits = np.asarray(spec["joint_limits"], dtype=np.float64)
        self.low, self.high = limits[:, 0] + cfg.range_margin, limits[:, 1] - cfg.range_margin
        rng = np.random.default_rng(cfg.seed)
        grid = np.geomspace(cfg.f_low, cfg.f_high, n * cfg.sines_per_joint)
        self.freqs = grid.reshape(cfg.sines_per_joint, n).T  # (joints, sines): interleaved, each joint its own
        self.phases = rng.uniform(0.0, 2 * np.pi, self.freqs.shape)
        self.mod_phase = rng.uniform(0.0, 2 * np.pi, n)
        self.amplitude, self.kp, self.kd = (per_joint(self.names, v) for v in (cfg.amplitude, cfg.kp, cfg.kd))
        t = np.arange(0.0, min(cfg.seconds, 1.0 / cfg.f_low * 4), 1e-3)
        self.peak = np.abs(self._sines(t)).max(axis=0)  # unit peak per joint, over four slowest periods

    def _sines(self, t: np.ndarray) -> np.ndarray:
        """(len(t), joints) each joint's sum of unit sines."""
        arg = 2 * np.pi * self.freqs[None] * np.asarray(t)[:, None, None] + self.phases[None]
        return np.sin(arg).sum(axis=-1)

    def envelope(self, t: float) -> np.ndarray:
        c = self.cfg
        ramp = np.clip(min(t, c.seconds - t) / c.ramp_s, 0.0, 1.0)
        modulation = 0.65 + 0.35 * np.sin(2 * np.pi * t / c.modulation_s + self.mod_phase)
        return np.sin(0.5 * np.pi * ramp) ** 2 * modulation

    def feedforward(self, t: float) -> np.ndarray:
        return self.amplitude * self.envelope(t) * self._sines(np.array([t]))[0] / self.peak

    def torque(self, t: float, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        tau = self.kp * (self.hold - q) - self.kd * dq + self.feedforward(t)
        return np.clip(tau, -self.cfg.torque_max, self.cfg.torque_max)

    def trigger(self, q: np.ndarray, dq: np.ndarray) -> Optional[str]:
        """Why the excitation must stop (damping mode), or None."""
        outside = np.flatnonzero((q < self.low) | (q > self.high))
        if outside.size:
            j = outside[0]
            return (f"joint {self.names[j]} at {q[j]:.2f} rad, outside the excitation's range "
                    f"[{self.low[j]:.2f}, {self.high[j]:.2f}] (trained range less {self.cfg.range_margin} rad)")
        fast = np.flatnonzero(np.abs(dq) > self.cfg.max_speed)
        if fast.size:
            j = fast[0]
            return f"joint {self.names[j]} at {dq[j]:.1f} rad/s, over the excitation's {self.cfg.max_speed} rad/s"
        return None


def per_joint(names, by_type: dict) -> np.ndarray:
    return np.array([by_type[name.split("_")[1]] for name in names], dtype=np.float64)


def carries_weight(foot_force, cfg: ExcitationCfg) -> Optional[str]:
    """Why the robot is not hung (a foot reads a force), or None."""
    force = np.asarray(foot_force, dtype=np.float64)
    if (force > cfg.max_foot_force).any():
        return (f"the feet carry weight (foot_force {np.round(force).astype(int).tolist()}, limit "
                f"{cfg.max_foot_force:g}): hang the robot on its stand with the feet free, then start again")
    return None
