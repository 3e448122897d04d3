"""deploy_go2's real-time loop: the exported policy on a Go2, one tick per physics substep (sim_dt), through the
safety layer.

Each tick reads the newest `lowstate`, lets the safety layer check it, runs the
policy every `substeps` ticks and the actuator every tick, and sends the capped
torques. A policy trained from a standing start (go2_position) first stands the
robot up from whatever pose it finds over `STAND_UP_S`, with a PD law stiffer than
its own (Kp 20 lifts the lying robot only to 0.20 m; Kp 60 to 0.30 m).
"""

import threading
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from legged_gym.deploy.controller import Controller
from legged_gym.deploy.safety import LoopTiming, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, state_from_lowstate

STAND_UP_S = 2.0
STAND_KP, STAND_KD = 60.0, 5.0  # [N m/rad], [N m s/rad]
# the DDS callback thread waits for the GIL at most this long (Python's default, 5 ms, is a whole tick)
REALTIME_SWITCH_S = 0.0005
DAMPING_BEFORE_EXIT_S = 1.0  # at the end of a run, damping mode for this long before the program stops sending


@dataclass
class LoopResult:
    timing: LoopTiming
    reason: Optional[str] = None  # what latched damping mode; None: it never engaged
    at: Optional[float] = None  # [s] since the start
    velocity_estimates: list = field(default_factory=list)  # the estimator's base velocity each policy step

    def report(self) -> str:
        lines = [self.timing.summary()]
        if self.reason:
            lines.append(f"safety: damping mode at {self.at:.2f} s: {self.reason}")
        else:
            lines.append(f"safety: no trigger; torque mode until the {DAMPING_BEFORE_EXIT_S:.0f} s of damping that ends "
                         "every run")
        if self.velocity_estimates:
            v = np.mean(self.velocity_estimates[len(self.velocity_estimates) // 2:], axis=0)
            lines.append(f"estimated base velocity, second half: vx {v[0]:.3f} vy {v[1]:.3f} m/s")
        return "\n".join(lines)


def stand_up_torques(q_default: np.ndarray, q_start: np.ndarray, state, t: float) -> np.ndarray:
    """PD torques toward a target that moves from q_start to the default pose over STAND_UP_S."""
    target = q_start + (q_default - q_start) * min(t / STAND_UP_S, 1.0)
    return STAND_KP * (target - state.q) - STAND_KD * state.qdot


def run(controller: Controller, link: Go2Link, safety: SafetyLayer, command, seconds: float,
        stop: threading.Event) -> LoopResult:
    """Torque mode for `seconds` unless the safety layer latches damping mode; the run ends (time up, or
    Ctrl-C via `stop`) with DAMPING_BEFORE_EXIT_S of damping mode, so that the motors never keep a last torque."""
    dt = controller.sim_dt
    result = LoopResult(LoopTiming(dt))
    reading = link.wait_for_state(2.0)
    q_start = state_from_lowstate(reading.msg, link.motors).q
    stands_up = controller.spec["start"]["pose"] == "standing" and controller.spec["actuator"]["type"] == "pd"
    policy_from = STAND_UP_S if stands_up else 0.0
    zeros, q_default = np.zeros(len(q_start)), np.asarray(controller.spec["default_joint_pos"])
    t0, policy_ticks, ending = time.monotonic(), 0, None
    while True:
        now = time.monotonic()
        t = now - t0
        if stop.is_set() and ending is None:
            safety.trip("Ctrl-C", t)
        if ending is None and (stop.is_set() or t >= seconds):
            ending = t
        if ending is not None and t - ending > DAMPING_BEFORE_EXIT_S:
            break
        reading = link.latest()
        state = state_from_lowstate(reading.msg, link.motors)
        if ending is not None or safety.check(state, now - reading.received, t):
            link.send(zeros, kd=safety.cfg.damping)
        else:
            if t < policy_from:
                tau = stand_up_torques(q_default, q_start, state, t)
            else:
                if policy_ticks % controller.substeps == 0:
                    controller.act(state, command)
                    result.velocity_estimates.append(controller.velocity_estimate.copy())
                policy_ticks += 1
                tau = controller.torques(state.q, state.qdot)
            link.send(safety.cap(tau, t))
        result.timing.record(now, time.monotonic())
        time.sleep(max(0.0, t0 + len(result.timing.starts) * dt - time.monotonic()))
    result.reason, result.at = safety.tripped, safety.tripped_at
    return result
