"""SATA's growth schedule (paper Sec. IV): capacity grows along a Gompertz curve.

    G(t)     = exp(-exp(-k (t - t0)))            t: physics substeps so far (release)
    tau_lim  = tau_start + (tau_end - tau_start) G
    f_policy = f_start + (f_end - f_start) G

The policy runs at f_policy through a substep accumulator: substeps run until a
full policy period has elapsed and the remainder carries over, so one policy
step holds its action for 1 or 2 physics substeps and the average rate is
f_policy. G also scales pushes, command ranges and the initial fatigue (the
environment reads `G`). `fixed_G = 1` gives full capacity for deployment and
for the no-growth ablation. The counter is environment state that checkpoints
save and restore (`state_dict`).
"""

import math
from dataclasses import dataclass
from typing import Optional

from legged_gym.robots.go2 import TAU_END
from legged_gym.utils.errors import ConfigError


@dataclass
class GrowthCfg:
    k: float = 3e-5  # Gompertz growth rate
    t0: float = 24000.0  # inflection step: G(t0) = 1/e
    tau_start: float = 7.05  # [N m] 0.3 x tau_end
    tau_end: float = TAU_END  # [N m] full-capacity torque limit, all joints
    f_start: float = 100.0  # [Hz] policy frequency at G = 0
    f_end: float = 200.0  # [Hz] at G = 1
    fixed_G: Optional[float] = None  # None: grow with t; 1.0: full capacity


class Growth:
    def __init__(self, cfg: GrowthCfg, sim_dt: float):
        if cfg.fixed_G is not None and not 0.0 <= cfg.fixed_G <= 1.0:
            raise ConfigError(f"growth.fixed_G must lie in [0, 1], got {cfg.fixed_G}.")
        if cfg.f_end * sim_dt > 1.0 or cfg.f_start * sim_dt > 1.0:
            raise ConfigError(f"Policy frequency above the physics rate {1 / sim_dt:.0f} Hz; lower growth.f_end.")
        self.cfg = cfg
        self.sim_dt = sim_dt
        self.step_count = 0  # physics substeps since training started
        self._phase = 0.0  # elapsed fraction of the current policy period

    @property
    def G(self) -> float:
        if self.cfg.fixed_G is not None:
            return self.cfg.fixed_G
        return math.exp(-math.exp(-self.cfg.k * (self.step_count - self.cfg.t0)))

    @property
    def tau_limit(self) -> float:
        return self.cfg.tau_start + (self.cfg.tau_end - self.cfg.tau_start) * self.G

    @property
    def f_policy(self) -> float:
        return self.cfg.f_start + (self.cfg.f_end - self.cfg.f_start) * self.G

    def substeps(self) -> int:
        """Physics substeps of the next policy step; advances the counter."""
        step = self.sim_dt * self.f_policy
        n = 0
        while True:
            n += 1
            self._phase += step
            if self._phase >= 1.0 - 1e-9:
                self._phase = max(self._phase - 1.0, 0.0)
                break
        self.step_count += n
        return n

    def state_dict(self) -> dict:
        return {"step_count": self.step_count, "phase": self._phase}

    def load_state_dict(self, state: dict) -> None:
        self.step_count = int(state["step_count"])
        self._phase = float(state["phase"])
