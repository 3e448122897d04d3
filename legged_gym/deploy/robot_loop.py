"""deploy_go2's control loop: the exported policy on a Go2, one tick per physics substep (sim_dt), through the
safety layer.

Each tick reads a `lowstate`, lets the safety layer check it, runs the
policy every `substeps` ticks and the actuator every tick, and sends the capped
torques. A policy trained from a standing start (go2_position) first stands the
robot up from whatever pose it finds over `STAND_UP_S`, with a PD law stiffer than
its own (Kp 20 lifts the lying robot only to 0.20 m; Kp 60 to 0.30 m).

The ticks are paced (`Pacer`) in real time, as on the robot: every sim_dt by the
wall clock, on the newest lowstate. Or in lockstep, against go2_dds_sim.py
--lockstep only: each tick answers the next lowstate as soon as it arrives and the
stand-in steps its physics once per lowcmd, so that the same messages, safety
layer and controller run deterministically on a CPU too loaded to keep 200 Hz
(late ticks there add latency that trips the policy). The rehearsal's tests use it.
"""

import threading
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from legged_gym.deploy.actuators import MotorCommand
from legged_gym.deploy.controller import Controller
from legged_gym.deploy.safety import LoopTiming, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, Reading, state_from_lowstate

STAND_UP_S = 2.0
STAND_KP, STAND_KD = 60.0, 5.0  # [N m/rad], [N m s/rad]
# the DDS callback thread waits for the GIL at most this long (Python's default, 5 ms, is a whole tick)
REALTIME_SWITCH_S = 0.0005
DAMPING_BEFORE_EXIT_S = 1.0  # at the end of a run, damping mode for this long before the program stops sending
# a lockstep tick waits this long for the stand-in's next lowstate; then that lowstate is stale (the stand-in
# republishes one whose lowcmd is late every 50 ms)
LOCKSTEP_WAIT_S = 0.5


@dataclass
class LoopResult:
    timing: LoopTiming
    reason: Optional[str] = None  # what latched damping mode; None: it never engaged
    at: Optional[float] = None  # [s] since the start
    velocity_estimates: list = field(default_factory=list)  # the estimator's base velocity each policy step
    lockstep: bool = False

    def report(self) -> str:
        pacing = "; lockstep: each tick waited for the next lowstate" if self.lockstep else ""
        lines = [self.timing.summary() + pacing]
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


class Pacer:
    """When each tick starts, its time t since the start, its lowstate and that reading's age.

    Real time: every dt by the wall clock, the newest reading, aged since it arrived. Lockstep: as soon as a reading
    of a new tick arrives, aged 0, t = ticks x dt. A lockstep wait over LOCKSTEP_WAIT_S hands that tick the old
    reading (aged so: stale) and the rest of the run to the wall clock, so that the damping mode that ends every run
    does not wait out each of its ticks."""

    def __init__(self, link: Go2Link, dt: float, lockstep: bool):
        self.link, self.dt, self.lockstep = link, dt, lockstep
        self.ticks, self.t0 = 0, time.monotonic()

    def next_tick(self) -> tuple[float, float, Reading, float]:
        """(the tick's start by time.monotonic(), t [s], the reading, its age [s])"""
        k, self.ticks = self.ticks, self.ticks + 1
        if self.lockstep:
            reading = self.link.wait_for_new(LOCKSTEP_WAIT_S)
            if reading is not None:
                return time.monotonic(), k * self.dt, reading, 0.0
            self.lockstep, self.t0 = False, time.monotonic() - k * self.dt
        time.sleep(max(0.0, self.t0 + k * self.dt - time.monotonic()))
        now, reading = time.monotonic(), self.link.latest()
        return now, now - self.t0, reading, now - reading.received


def run(controller: Controller, link: Go2Link, safety: SafetyLayer, command, seconds: float,
        stop: threading.Event, lockstep: bool = False) -> LoopResult:
    """Torque mode for `seconds` unless the safety layer latches damping mode; the run ends (time up, or
    Ctrl-C via `stop`) with DAMPING_BEFORE_EXIT_S of damping mode, so that the motors never keep a last torque.
    `lockstep`: paced by the stand-in's lowstate instead of the wall clock (`Pacer`)."""
    dt = controller.sim_dt
    result = LoopResult(LoopTiming(dt), lockstep=lockstep)
    reading = link.wait_for_state(2.0)
    q_start = state_from_lowstate(reading.msg, link.motors).q
    stands_up = controller.spec["start"]["pose"] == "standing" and controller.spec["actuator"]["type"] == "pd"
    policy_from = STAND_UP_S if stands_up else 0.0
    zeros, q_default = np.zeros(len(q_start)), np.asarray(controller.spec["default_joint_pos"])
    pacer, policy_ticks, ending = Pacer(link, dt, lockstep), 0, None
    while True:
        now, t, reading, age = pacer.next_tick()
        if stop.is_set() and ending is None:
            safety.trip("Ctrl-C", t)
        if ending is None and (stop.is_set() or t >= seconds):
            ending = t
        if ending is not None and t - ending > DAMPING_BEFORE_EXIT_S:
            break
        state = state_from_lowstate(reading.msg, link.motors)
        if ending is not None or safety.check(state, age, t):
            link.send(zeros, kd=safety.cfg.damping)
        else:
            if t < policy_from:
                motors = MotorCommand(stand_up_torques(q_default, q_start, state, t), zeros)
            else:
                if policy_ticks % controller.substeps == 0:
                    controller.act(state, command)
                    result.velocity_estimates.append(controller.velocity_estimate.copy())
                policy_ticks += 1
                motors = controller.motor_command(state.q, state.qdot)
            motors = motors.capped(safety.cap(motors.tau, t))
            link.send(motors.tau, motors.kd)
        result.timing.record(now, time.monotonic())
    result.reason, result.at = safety.tripped, safety.tripped_at
    return result
