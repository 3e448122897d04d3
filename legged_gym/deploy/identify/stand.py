"""The excitation on a hung Go2 over unitree_sdk2: the same link, pacing, safety layer and run log as deploy_go2
(`robot_loop.Pacer`, `unitree.Go2Link`, `safety.SafetyLayer`, `run_log.RunLogWriter`), the excitation in place
of the policy.

Before the first lowcmd: the lowstate's foot forces must say the feet hang free (`excitation.carries_weight`),
or nothing is sent. Then every tick: the safety layer's checks (stale lowstate, a joint past its mechanical
range, the base tilted), the excitation's own (a joint outside its trained range less the margin, a joint too
fast), a foot that starts to carry weight, the remote's damping combination or Ctrl-C: any of them latches
damping mode. The torque is the excitation's, capped by the safety layer's soft start. The run ends with
DAMPING_BEFORE_EXIT_S of damping mode, as deploy_go2's does.
"""

import threading
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from tqdm import tqdm

from legged_gym.deploy.identify.excitation import Excitation, carries_weight
from legged_gym.deploy.identify.synthetic import EXCITE_MODE
from legged_gym.deploy.remote import KEY_MAP, decode
from legged_gym.deploy.robot_loop import DAMPING_BEFORE_EXIT_S, Pacer
from legged_gym.deploy.run_log import RunLogWriter
from legged_gym.deploy.safety import LoopTiming, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, state_from_lowstate
from legged_gym.utils.errors import ConfigError


@dataclass
class StandResult:
    timing: LoopTiming
    excited_s: float = 0.0
    reason: Optional[str] = None  # what latched damping mode
    at: Optional[float] = None
    warnings: list = field(default_factory=list)

    def report(self) -> str:
        lines = [self.timing.summary(), f"excitation: {self.excited_s:.1f} s"]
        lines.append(f"safety: damping mode at {self.at:.2f} s: {self.reason}" if self.reason
                     else "safety: no trigger")
        return "\n".join(lines + [f"warning at {t:.2f} s: {text}" for t, text in self.warnings])


def refuse_unless_hung(link: Go2Link, excitation: Excitation) -> None:
    reason = carries_weight(link.wait_for_state(2.0).msg.foot_force, excitation.cfg)
    if reason:
        raise ConfigError(reason)


def triggers(safety: SafetyLayer, excitation: Excitation, reading, state, age: float, t: float) -> None:
    """Every reason for damping mode this tick, into the safety layer's latch."""
    safety.check(state, age, t)
    for reason in (excitation.trigger(state.q, state.qdot), carries_weight(reading.msg.foot_force, excitation.cfg)):
        if reason:
            safety.trip(reason, t)
    if decode(reading.msg.wireless_remote).pressed("damping"):
        safety.trip(f"remote: damping ({'+'.join(KEY_MAP['damping'])})", t)


def record(log: RunLogWriter, t: float, reading, state, motors_idx, mode: str, tau, kd, age: float, start: float,
           first: float) -> None:
    msg = reading.msg
    log.tick(t, {"tick": int(msg.tick), "mode": mode, "q": state.q, "dq": state.qdot,
                 "tau_est": np.array([msg.motor_state[i].tau_est for i in motors_idx]), "quat": state.quat,
                 "gyro": state.gyro, "acc": state.acc, "foot_force": np.array(msg.foot_force, dtype=np.float64),
                 "tau": tau, "kd": kd, "age_ms": age * 1e3, "wall_s": start - first,
                 "compute_ms": (time.monotonic() - start) * 1e3})


def excite(link: Go2Link, safety: SafetyLayer, excitation: Excitation, log: RunLogWriter, stop: threading.Event,
           dt: float, lockstep: bool = False, progress: bool = True) -> StandResult:
    """The excitation for its `seconds`, unless a trigger latches damping mode first; then damping mode for
    DAMPING_BEFORE_EXIT_S. Raises ConfigError, having sent nothing, when the feet carry weight."""
    refuse_unless_hung(link, excitation)
    seconds, n = excitation.cfg.seconds, len(link.motors)
    result, pacer = StandResult(LoopTiming(dt)), Pacer(link, dt, lockstep)
    first, damping = time.monotonic(), np.full(n, safety.cfg.damping)
    bar = tqdm(total=round(seconds), desc="excitation", unit="s", disable=not progress)
    while True:
        now, t, reading, age = pacer.next_tick()
        if t > min(seconds, safety.tripped_at or seconds) + DAMPING_BEFORE_EXIT_S:
            break
        state = state_from_lowstate(reading.msg, link.motors)
        if stop.is_set():
            safety.trip("Ctrl-C", t)
        triggers(safety, excitation, reading, state, age, t)
        exciting = safety.tripped is None and t < seconds
        tau = safety.cap(excitation.torque(t, state.q, state.qdot), t) if exciting else np.zeros(n)
        kd = np.zeros(n) if exciting else damping
        link.send(tau, kd)
        record(log, t, reading, state, link.motors, EXCITE_MODE if exciting else "damping", tau, kd, age, now, first)
        result.timing.record(now, time.monotonic())
        result.excited_s = t if exciting else result.excited_s
        bar.update(min(int(t), bar.total) - bar.n)
    bar.close()
    result.reason, result.at = safety.tripped, safety.tripped_at
    result.warnings = list(safety.warnings)
    return result
