"""A rollout's records and the summary table that play.py and deploy_mujoco.py both print."""

from dataclasses import dataclass, field

import numpy as np

@dataclass
class Summary:
    """Per-step records of a rollout of n robots, and the table both play and deploy print."""
    cmd: list = field(default_factory=list)  # (n, 3) commanded vx, vy, yaw rate
    vel: list = field(default_factory=list)  # (n, 3) achieved body vx, vy, yaw rate
    tau: list = field(default_factory=list)  # (n, 12) motor torques
    zeta: list = field(default_factory=list)  # (n, 12) fatigue
    est_err: list = field(default_factory=list)  # (n,) |v_estimate - v| [m/s]
    falls: int = 0
    robots: int = 1
    seconds: float = 0.0

    def add(self, cmd, vel, tau, zeta, est_err):
        for name, value in zip(("cmd", "vel", "tau", "zeta", "est_err"), (cmd, vel, tau, zeta, est_err)):
            getattr(self, name).append(np.asarray(value, dtype=np.float64))

    def figures(self, skip_s: float = 2.0) -> dict:
        """Means over robots and time, after the first `skip_s` seconds (standing up)."""
        steps = len(self.cmd)
        start = min(int(steps * skip_s / max(self.seconds, 1e-9)), steps - 1)
        cmd, vel = np.stack(self.cmd[start:]), np.stack(self.vel[start:])
        tau = np.abs(np.stack(self.tau))
        return {"cmd": cmd.mean((0, 1)), "vel": vel.mean((0, 1)), "err": np.abs(vel - cmd).mean((0, 1)),
                "falls": self.falls, "tau_mean": tau.mean(), "tau_peak": tau.max(),
                "zeta": np.stack(self.zeta).mean(), "est_err": np.stack(self.est_err).mean()}

    def table(self, internals: bool = True) -> str:
        """The summary; without `internals` (fatigue, estimator error), what an observer of the robot sees."""
        f = self.figures()
        rows = [f"{'':18}{'vx [m/s]':>10}{'vy [m/s]':>10}{'yaw [rad/s]':>12}",
                f"{'commanded':18}" + "".join(f"{v:>10.3f}" for v in f["cmd"][:2]) + f"{f['cmd'][2]:>12.3f}",
                f"{'achieved':18}" + "".join(f"{v:>10.3f}" for v in f["vel"][:2]) + f"{f['vel'][2]:>12.3f}",
                f"{'tracking error':18}" + "".join(f"{v:>10.3f}" for v in f["err"][:2]) + f"{f['err'][2]:>12.3f}",
                f"falls: {f['falls']} of {self.robots} robots in {self.seconds:.1f} s",
                f"torque |tau|: mean {f['tau_mean']:.2f} N m, peak {f['tau_peak']:.2f} N m"]
        if internals:
            rows += [f"fatigue zeta: mean {f['zeta']:.3f}", f"estimator error: {f['est_err']:.3f} m/s"]
        return "\n".join(rows)
