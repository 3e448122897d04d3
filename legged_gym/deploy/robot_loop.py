"""deploy_go2's control loop: the exported policy on a Go2, one tick per physics substep (sim_dt), through the
safety layer.

Each tick reads a `lowstate` (with the remote's bytes), lets the safety layer check it, runs the
policy every `substeps` ticks and the actuator every tick, sends the capped
torques and writes the tick to the run log. The motors stay in damping mode until
the policy starts: at once with a fixed `--command`, on the remote's start
combination otherwise (`remote.py`: the key map, sticks to command). A policy
trained from a standing start (go2_position) first stands the robot up from
whatever pose it finds over `STAND_UP_S`, with a PD law stiffer than its own (Kp 20
lifts the lying robot only to 0.20 m; Kp 60 to 0.30 m).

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
from pathlib import Path
from typing import Optional

import numpy as np

from legged_gym.deploy.actuators import MotorCommand
from legged_gym.deploy.controller import Controller
from legged_gym.deploy.remote import KEY_MAP, RemoteReading, StickCommand, decode
from legged_gym.deploy.run_log import RunLogWriter
from legged_gym.deploy.safety import LoopTiming, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, Reading, state_from_lowstate
from legged_gym.utils.runs import LOG_ROOT

STAND_UP_S = 2.0
STAND_KP, STAND_KD = 60.0, 5.0  # [N m/rad], [N m s/rad]
# the DDS callback thread waits for the GIL at most this long (Python's default, 5 ms, is a whole tick)
REALTIME_SWITCH_S = 0.0005
DAMPING_BEFORE_EXIT_S = 1.0  # at the end of a run, damping mode for this long before the program stops sending
# a lockstep tick waits this long for the stand-in's next lowstate; then that lowstate is stale (the stand-in
# republishes one whose lowcmd is late every 50 ms)
LOCKSTEP_WAIT_S = 0.5
SCRIPTED_SECONDS = 60.0  # a scripted run's length when --seconds is not given
RUN_LOG_DIR = LOG_ROOT / "runs"


@dataclass
class LoopResult:
    timing: LoopTiming
    reason: Optional[str] = None  # what latched damping mode; None: it never engaged
    at: Optional[float] = None  # [s] since the start
    velocity_estimates: list = field(default_factory=list)  # the estimator's base velocity each policy step
    lockstep: bool = False
    warnings: list = field(default_factory=list)  # (t, text): the trained range, the remote
    policy_from: Optional[float] = None  # [s] when the policy started (None: it never did)

    def report(self) -> str:
        pacing = "; lockstep: each tick waited for the next lowstate" if self.lockstep else ""
        lines = [self.timing.summary() + pacing]
        if self.policy_from is None:
            lines.append("policy: never started (the remote's start combination, "
                         f"{'+'.join(KEY_MAP['start'])}, did not come)")
        if self.reason:
            lines.append(f"safety: damping mode at {self.at:.2f} s: {self.reason}")
        else:
            lines.append(f"safety: no trigger; torque mode until the {DAMPING_BEFORE_EXIT_S:.0f} s of damping that ends "
                         "every run")
        lines += [f"warning at {t:.2f} s: {text}" for t, text in self.warnings]
        if self.velocity_estimates:
            v = np.mean(self.velocity_estimates[len(self.velocity_estimates) // 2:], axis=0)
            lines.append(f"estimated base velocity, second half: vx {v[0]:.3f} vy {v[1]:.3f} m/s")
        return "\n".join(lines)


def stand_up_torques(q_default: np.ndarray, q_start: np.ndarray, state, t: float) -> np.ndarray:
    """PD torques toward a target that moves from q_start to the default pose over STAND_UP_S."""
    target = q_start + (q_default - q_start) * min(t / STAND_UP_S, 1.0)
    return STAND_KP * (target - state.q) - STAND_KD * state.qdot


class CommandSource:
    """Where the command comes from: the remote's sticks (`fixed` None: the policy waits for the start combination)
    or a fixed `--command` (scripted: the policy starts at once). The remote's damping and end combinations work
    in both."""

    def __init__(self, spec: dict, dt: float, fixed=None):
        self.fixed = None if fixed is None else np.asarray(fixed, dtype=np.float64)
        self.sticks = None if fixed is not None else StickCommand.from_spec(spec, dt)

    def command(self, remote: RemoteReading) -> np.ndarray:
        return self.fixed.copy() if self.fixed is not None else self.sticks.update(remote).copy()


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


class Loop:
    """One run's state: the mode (waiting, policy, damping, ending), the policy's start, what was logged."""

    def __init__(self, controller: Controller, link: Optional[Go2Link], safety: SafetyLayer,
                 log: Optional[RunLogWriter], lockstep: bool):
        self.controller, self.link, self.safety, self.log = controller, link, safety, log
        self.result = LoopResult(LoopTiming(controller.sim_dt), lockstep=lockstep)
        spec = controller.spec
        self.stands_up = spec["start"]["pose"] == "standing" and spec["actuator"]["type"] == "pd"
        self.q_default = np.asarray(spec["default_joint_pos"])
        self.mode, self.ending, self.policy_ticks, self.q_start = "waiting", None, 0, None
        self.remote_warnings: set = set()  # the kinds of remote warning already given
        self.safety_warnings_seen = 0
        self.first_tick = time.monotonic()  # the wall clock's start of the run's ticks (the log's `wall_s`)

    def note(self, t: float, kind: str, text: str) -> None:
        if self.log is not None:
            self.log.event(t, kind, text)

    def take_safety_warnings(self) -> None:
        """The safety layer's new warnings (a joint past its trained range) into the result and the log."""
        for warned_at, text in self.safety.warnings[self.safety_warnings_seen:]:
            self.result.warnings.append((warned_at, text))
            self.note(warned_at, "warning", text)
        self.safety_warnings_seen = len(self.safety.warnings)

    def start_policy(self, state, t: float) -> None:
        self.controller.reset()
        self.mode, self.result.policy_from, self.q_start, self.policy_ticks = "policy", t, state.q.copy(), 0
        self.note(t, "mode", "policy started")

    def read_remote(self, reading, t: float) -> RemoteReading:
        remote = decode(reading.msg.wireless_remote)
        if remote.warning and remote.warning.split(";")[0] not in self.remote_warnings:
            self.remote_warnings.add(remote.warning.split(";")[0])
            self.result.warnings.append((t, remote.warning))
            self.note(t, "warning", remote.warning)
        if remote.pressed("damping"):
            self.safety.trip(f"remote: damping ({'+'.join(KEY_MAP['damping'])})", t)
        return remote

    def motor_command(self, state, t: float, command: np.ndarray) -> tuple[MotorCommand, bool]:
        """The policy's (or the stand-up's) motor command at t, soft-start capped; and whether the policy acted."""
        since = t - self.result.policy_from
        acted = False
        if self.stands_up and since < STAND_UP_S:
            motors = MotorCommand(stand_up_torques(self.q_default, self.q_start, state, since), np.zeros(len(state.q)))
        else:
            if self.policy_ticks % self.controller.substeps == 0:
                self.controller.act(state, command)
                self.result.velocity_estimates.append(self.controller.velocity_estimate.copy())
                acted = True
            self.policy_ticks += 1
            motors = self.controller.motor_command(state.q, state.qdot)
        return motors.capped(self.safety.cap(motors.tau, since)), acted

    def record(self, t: float, reading, state, remote, command, motors: MotorCommand, acted: bool, age: float,
               start: float) -> None:
        msg = reading.msg
        motors_idx = self.link.motors
        self.log.tick(t, {
            "tick": int(msg.tick), "mode": self.mode, "q": state.q, "dq": state.qdot,
            "tau_est": np.array([msg.motor_state[i].tau_est for i in motors_idx]),
            "quat": state.quat, "gyro": state.gyro, "acc": state.acc,
            "foot_force": np.array(msg.foot_force, dtype=np.float64),
            "remote": {"buttons": sorted(remote.buttons), **remote.sticks}, "command": command,
            "obs": self.controller.last_obs if acted else None,
            "action": self.controller.action if acted else None,
            "velocity_estimate": self.controller.velocity_estimate if acted else None,
            "tau": motors.tau, "kd": motors.kd, "age_ms": age * 1e3,
            "wall_s": start - self.first_tick, "compute_ms": (time.monotonic() - start) * 1e3})


def run(controller: Controller, link: Go2Link, safety: SafetyLayer, source: CommandSource, seconds: float,
        stop: threading.Event, lockstep: bool = False, log: Optional[RunLogWriter] = None,
        end_on_trip: bool = False) -> LoopResult:
    """Torque mode for `seconds` unless the safety layer latches damping mode; the run ends (time up, Ctrl-C via
    `stop`, or the remote's end combination) with DAMPING_BEFORE_EXIT_S of damping mode, so that the motors never
    keep a last torque. Before the policy starts (the remote's start combination; at once with a fixed command)
    the motors are in damping mode. `lockstep`: paced by the stand-in's lowstate instead of the wall clock
    (`Pacer`). `log`: every tick and event written to it. `end_on_trip`: a trigger ends the run too (the readiness
    matrix: a tripped cell has nothing more to show)."""
    loop = Loop(controller, link, safety, log, lockstep)
    link.wait_for_state(2.0)
    pacer, zeros = Pacer(link, controller.sim_dt, lockstep), np.zeros(len(link.motors))
    while True:
        now, t, reading, age = pacer.next_tick()
        state = state_from_lowstate(reading.msg, link.motors)
        remote = loop.read_remote(reading, t)
        if stop.is_set() and loop.ending is None:
            safety.trip("Ctrl-C", t)
        if loop.ending is None and (stop.is_set() or t >= seconds or remote.pressed("end")
                                    or (end_on_trip and safety.tripped)):
            loop.ending, loop.mode = t, "ending"
            loop.note(t, "mode", "run ending" + (" (remote)" if remote.pressed("end") else ""))
        if loop.ending is not None and t - loop.ending > DAMPING_BEFORE_EXIT_S:
            break
        tripped = safety.check(state, age, t) if loop.ending is None else safety.tripped  # ending: already damped
        if tripped and loop.mode in ("waiting", "policy"):
            loop.mode = "damping"
            loop.note(t, "safety", tripped)
        loop.take_safety_warnings()
        command = source.command(remote)
        if loop.mode == "waiting" and (source.fixed is not None or remote.pressed("start")):
            loop.start_policy(state, t)
        acted = False
        if loop.mode == "policy":
            motors, acted = loop.motor_command(state, t, command)
        else:
            motors = MotorCommand(zeros, np.full(len(zeros), safety.cfg.damping))
        link.send(motors.tau, motors.kd)
        if log is not None:
            loop.record(t, reading, state, remote, command, motors, acted, age, now)
        loop.result.timing.record(now, time.monotonic())
    loop.result.reason, loop.result.at = safety.tripped, safety.tripped_at
    return loop.result


def exit_status(result: LoopResult) -> int:
    """deploy_go2's: 3 when a trigger other than Ctrl-C or the remote engaged damping mode, else 0."""
    return 3 if result.reason not in (None, "Ctrl-C") and not result.reason.startswith("remote") else 0


def closing_report(result: LoopResult, link: Go2Link, log: RunLogWriter) -> str:
    """What deploy_go2 prints at the end: the loop's report, the lowstate's delivery, the run log."""
    return "\n".join([result.report(), f"lowstate: {link.received} received, longest gap {link.max_gap_s * 1e3:.1f} ms",
                      f"run log: {log.path} ({log.ticks} ticks)"])


def describe(controller: Controller, command, dry_run: bool) -> str:
    """The run's first line after the policy's name: the command's source, the latency it was trained for."""
    lo, hi = controller.trained_latency_ms
    hill = "; Hill stage on the motors (kd)" if controller.spec["actuator"].get("hill_on_motor") else ""
    keys = ", ".join(f"{'+'.join(combo)} {action}" for action, combo in KEY_MAP.items())
    steer = f"command {command}" if command is not None else f"steered by the remote ({keys})"
    return f"{steer}{', dry run' if dry_run else ''}; trained for {lo:g}-{hi:g} ms of actuation latency{hill}"


def default_log_path(task: str) -> Path:
    return RUN_LOG_DIR / f"{time.strftime('%Y-%m-%d_%H-%M-%S')}_{task}.mcap"
