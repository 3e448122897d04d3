"""A stand-in Go2 for rehearsing deploy_go2.py: the Go2 in MuJoCo behind `rt/lowstate` and `rt/lowcmd`, on the
loopback interface only, the way Unitree's MuJoCo bridge stands in for the robot.

Its world (`sim2sim.load_world`) is by default the robot as it is built: the mechanical joint ranges, Unitree's
joint damping and friction loss, Unitree's feet, and the motors' torque-speed envelope (Unitree's URDF:
`go2.MOTOR_TORQUE` at standstill, falling linearly to 0 at `go2.MOTOR_SPEED` for a torque that drives the joint,
the full torque for one that brakes it); "hung" is that robot on a stand, its base welded in the air and its
legs in the standing pose, for an identification run (excite_go2.py); "training" is the export's own scene, the
world the policy was trained in (deploy_mujoco's; the lockstep rehearsal's tests compare the two runs step for
step there).

Physics runs at the scene's timestep, from the robot lying flat
(hips +-0.1, thighs 1.45, calves -2.5 rad: SATA's start, and how README asks an
owner to lay the robot down), or from the scene's `start` keyframe. The robot is
held in that pose until the first `lowcmd`, as a training episode starts from
it, so that every rehearsal starts alike however long deploy_go2 takes to come
up (limp, the pose sinks 0.07 m and its joints move up to 0.7 rad over about
4 s); `settle_s` first lets it lie limp for that long, as a robot laid down and left.
`rt/lowstate` carries the IMU orientation, gyroscope and accelerometer, per
motor q, dq and the torque applied, each foot's contact force [N] (`foot_force`,
FR, FL, RR, RL) and the wireless remote's 40 bytes: a scripted remote
(`remote_script`, remote.py's format, on the clock that `fault_at` uses) or the
keyboard (`keyboard`, a `remote.Keyboard`); a physics step applies a `lowcmd` per motor,
tau + kp (q_cmd - q) + kd (dq_cmd - dq), clipped to the motor's range; a
`lowcmd` with a wrong CRC is dropped, as the robot drops it. `latency_ms`: each
lowcmd is applied that long after it arrived (in lockstep, that many physics
steps, rounded up), its kp and kd terms on q and dq of the moment it is applied,
as a motor driver computes them. `profile` (a robot profile, `profile.py`): the robot
world's joints are that robot's fitted damping, friction loss and armature, and its
motors apply their fitted strength times what they are asked. `encoder_noise`
(`encoders.EncoderNoise`): lowstate's q and dq as a Go2's encoders read them.

Real time, as the robot: a thread publishes lowstate at 500 Hz, and every 5 ms
of the wall clock a physics step applies the newest lowcmd. Lockstep (`lockstep`,
with deploy_go2.py --lockstep): publish the state of step k, wait for the lowcmd
that answers it, apply it, step, publish step k + 1; the clock is simulated time
(steps x dt). A loaded CPU cannot keep 200 Hz, and each late tick of deploy_go2
is latency the policy was not trained with; lockstep checks the same messages,
wiring and safety layer deterministically, whatever the CPU.

Faults, to exercise deploy_go2's safety layer, `fault_at` seconds after the first lowcmd
(simulated seconds in lockstep): `stale` stops publishing, `tilt` rolls the base
75 degrees, `joint` holds the FL calf 0.6 rad past its lower limit for 0.1 s.
"""

import threading
import time
from collections import deque
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

from legged_gym.deploy.spec import load_spec
from legged_gym.deploy.observation import body_frame, projected_gravity
from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.profile import joint_values
from legged_gym.deploy.remote import Keyboard, parse_script, scripted_bytes
from legged_gym.deploy.sim2sim import foot_forces, load_world, read_sensors
from legged_gym.deploy.unitree import SDK_LEGS, lowcmd_crc, sdk_motor_index
from legged_gym.deploy.export import start_qpos
from legged_gym.metrics.falls import FallDetector
from legged_gym.metrics.summary import Summary
from legged_gym.robots import go2

LOWSTATE_HZ = 500.0
FAULTS = ("stale", "tilt", "joint")
COMMANDED_S = 0.02
# lockstep: a state whose lowcmd has not come is published again this often (deploy_go2 may not have subscribed yet,
# or a message was lost); deploy_go2 answers each step's state once however often it comes
REPUBLISH_S = 0.05


SETTLED_S = (4.0, 9.0)  # [s] after the first lowcmd: the stand-up from lying and the run-up are over
# simulated times are sums of steps: a lowcmd due at exactly this step must not wait one more for rounding
DUE_TOLERANCE_S = 1e-9


def is_damping(cmd) -> bool:
    """Damping mode on every motor: kd > 0, tau = 0."""
    return all(m.kd > 0 and m.tau == 0 for m in cmd.motor_cmd[:12])


class DelayLine:
    """The lowcmds in flight: each is due `latency_s` after it arrived (on the stand-in's clock), and the motors
    apply the newest one due, as a driver keeps applying its newest command; None before the first is due."""

    def __init__(self, latency_s: float):
        self.latency_s, self.queue, self.current = latency_s, deque(), None

    def push(self, t: float, cmd) -> None:
        self.queue.append((t, cmd))

    def due(self, t: float):
        while self.queue and self.queue[0][0] <= t - self.latency_s + DUE_TOLERANCE_S:
            self.current = self.queue.popleft()[1]
        return self.current


def envelope_torque(tau: np.ndarray, qdot: np.ndarray, tau_max: np.ndarray, qdot_max: np.ndarray) -> np.ndarray:
    """`tau` within a motor's linear torque-speed envelope: the torque that drives the joint along qdot falls from
    tau_max at standstill to 0 at qdot_max; a braking torque keeps tau_max."""
    drive = tau_max * np.clip(1.0 - np.abs(qdot) / qdot_max, 0.0, 1.0)
    along = np.sign(tau) == np.sign(qdot)
    return np.where(along, np.clip(tau, -drive, drive), np.clip(tau, -tau_max, tau_max))


def await_answer(publish, arrived: threading.Condition, received, stop: threading.Event) -> bool:
    """Lockstep: `publish()` a state and wait until `received()` (the lowcmds counted so far) grows, publishing it
    again every REPUBLISH_S; False once `stop` is set."""
    with arrived:
        before = received()
    while not stop.is_set():
        publish()
        with arrived:
            if arrived.wait_for(lambda: received() > before, REPUBLISH_S):
                return True
    return False


class Track:
    """What the robot did in torque mode, each physics step: its body velocity (vx, vy, yaw rate) at the time since
    the first lowcmd, and when it first fell (FallDetector's rule)."""

    def __init__(self, dt: float):
        self.dt, self.t, self.vel, self.falls, self.fell_at = dt, [], [], FallDetector(1), None

    def add(self, t: float, data: mujoco.MjData) -> None:
        v = body_frame(data.qpos[3:7], data.qvel[0:3])
        self.t.append(t)
        self.vel.append([v[0], v[1], data.qvel[5]])
        self.falls.update(np.array([data.qpos[2]]), np.array([projected_gravity(data.qpos[3:7])[2] > 0]), self.dt)
        if self.falls.count and self.fell_at is None:
            self.fell_at = t

    def settled(self) -> np.ndarray:
        """The mean velocity over SETTLED_S (up to a fall); NaN without a step in it."""
        t, vel = np.asarray(self.t), np.asarray(self.vel).reshape(-1, 3)
        end = SETTLED_S[1] if self.fell_at is None else min(SETTLED_S[1], self.fell_at)
        inside = (t >= SETTLED_S[0]) & (t < end)
        return vel[inside].mean(axis=0) if inside.any() else np.full(3, np.nan)

    def lines(self) -> str:
        """The stand-ins' last lines: the settled velocity, the first fall."""
        v = self.settled()
        fall = "no fall" if self.fell_at is None else f"at {self.fell_at:.2f} s"
        return (f"settled velocity, {SETTLED_S[0]:g}-{SETTLED_S[1]:g} s: vx {v[0]:.3f} vy {v[1]:.3f} yaw {v[2]:.3f}\n"
                f"first fall: {fall}")


class DDSStandIn:
    def __init__(self, sdk, export_dir: Path, command, domain: int = 0, fault=None, fault_at: float = 2.0,
                 lying: bool = True, settle_s: float = 0.0, lockstep: bool = False, world: str = "robot",
                 remote_script: str = "", keyboard: Optional[Keyboard] = None, latency_ms: float = 0.0,
                 profile: Optional[dict] = None, encoder_noise: Optional[EncoderNoise] = None):
        self.sdk, self.fault, self.fault_at, self.lockstep = sdk, fault, fault_at, lockstep
        self.remote_script, self.keyboard = parse_script(remote_script), keyboard
        spec = load_spec(export_dir)
        names = spec["joint_names"]
        self.model = load_world(export_dir, spec, world, profile)
        self.data = mujoco.MjData(self.model)
        self.dt, self.steps = self.model.opt.timestep, 0  # physics steps since the first lowcmd
        self._place_robot(spec, lying, settle_s, world)
        self.motors = sdk_motor_index(names)
        self.qadr = np.array([self.model.joint(n).qposadr[0] for n in names])
        self.dadr = np.array([self.model.joint(n).dofadr[0] for n in names])
        actuator_of = {int(self.model.actuator_trnid[a, 0]): a for a in range(self.model.nu)}
        self.actuators = np.array([actuator_of[self.model.joint(n).id] for n in names])
        self.ctrl_range = self.model.actuator_ctrlrange[self.actuators]
        self.envelope = None  # (torque at standstill, speed of no driving torque) per joint, in the robot world
        if world in ("robot", "hung"):
            self.envelope = (np.array(go2.per_joint(names, go2.MOTOR_TORQUE)),
                             np.array(go2.per_joint(names, go2.MOTOR_SPEED)))
        # a profile's robot: its motors' strength, a gain on all they apply (its joints are in the model)
        self.strength = np.ones(len(names)) if profile is None else np.array(joint_values(profile, names,
                                                                                            "motor_strength"))
        self.delay = DelayLine(latency_ms / 1e3)
        self.encoder_noise, self.rng = encoder_noise, np.random.default_rng(0)
        self.track = Track(self.dt)
        self.feet = [self.model.body(f"{leg}_foot").id for leg in SDK_LEGS]
        self.tilted = False
        self.torque_mode_height = float("nan")  # [m] the base's, at the last step in torque mode
        self.command = np.asarray(command, dtype=np.float64)
        self.tau = np.zeros(len(names))
        self.lock = threading.Lock()
        self.arrived = threading.Condition(self.lock)  # notified on each lowcmd
        self.cmd, self.cmd_time, self.received, self.dropped, self.published = None, -1.0, 0, 0, 0
        self.damping, self.cmd_damping = 0, False  # lowcmd in damping mode (kd > 0, tau = 0 on every motor)
        self.max_gap_s, self.last_published = 0.0, 0.0
        self.first_cmd_time = None
        self.stop = threading.Event()
        self._open_channels(domain)

    def _place_robot(self, spec: dict, lying: bool, settle_s: float, world: str) -> None:
        names = spec["joint_names"]
        if world == "hung":  # on the stand, in the standing pose (the excitation's hold)
            self.data.qpos[[self.model.joint(n).qposadr[0] for n in names]] = go2.pose(names, go2.STANDING)
        elif lying:
            self.data.qpos[:] = start_qpos(self.model, names, np.array(go2.pose(names, go2.LYING)))
        else:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key(spec["start"]["keyframe"]).id)
        for _ in range(int(round(settle_s / self.model.opt.timestep))):
            mujoco.mj_step(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)

    def _open_channels(self, domain: int) -> None:
        """rt/lowstate out and rt/lowcmd in, on the loopback interface only."""
        self.sdk.channel.ChannelFactoryInitialize(domain, "lo")
        self.pub = self.sdk.channel.ChannelPublisher("rt/lowstate", self.sdk.LowState_)
        self.pub.Init()
        self.sub = self.sdk.channel.ChannelSubscriber("rt/lowcmd", self.sdk.LowCmd_)
        self.sub.Init(self._on_lowcmd, 10)
        self.state_msg = self.sdk.new_lowstate()

    def _on_lowcmd(self, msg) -> None:
        if lowcmd_crc(msg) != msg.crc:
            self.dropped += 1
            return
        with self.lock:
            self.cmd, self.cmd_time = msg, time.monotonic()
            self.first_cmd_time = self.cmd_time if self.first_cmd_time is None else self.first_cmd_time
            self.delay.push(self._since_first_cmd(), msg)
            self.received += 1
            self.cmd_damping = is_damping(msg)
            self.damping += self.cmd_damping
            self.arrived.notify_all()

    def _motor_torques(self, cmd) -> np.ndarray:
        if cmd is None:
            return np.zeros(len(self.motors))
        m = [cmd.motor_cmd[i] for i in self.motors]
        q, dq = self.data.qpos[self.qadr], self.data.qvel[self.dadr]
        tau = self.strength * np.array([c.tau + c.kp * (c.q - qi) + c.kd * (c.dq - dqi) for c, qi, dqi in zip(m, q, dq)])
        if self.envelope is not None:
            return envelope_torque(tau, dq, *self.envelope)
        return np.clip(tau, self.ctrl_range[:, 0], self.ctrl_range[:, 1])

    def _publish(self, tick: int) -> None:
        """The current state as lowstate `tick`, unless the stale fault is due."""
        if self.fault == "stale" and self._fault_due():
            return
        with self.lock:
            self._fill_lowstate(self.state_msg, tick)
        self.pub.Write(self.state_msg)
        now = time.monotonic()
        if self.published:
            self.max_gap_s = max(self.max_gap_s, now - self.last_published)
        self.published, self.last_published = self.published + 1, now

    def _publish_loop(self) -> None:
        period, t0, k = 1.0 / LOWSTATE_HZ, time.monotonic(), 0
        while not self.stop.is_set():
            self._publish(k)
            k += 1
            time.sleep(max(0.0, t0 + k * period - time.monotonic()))

    def _fill_lowstate(self, msg, tick: int) -> None:
        """The reading deploy_mujoco gives its controller (`sim2sim.read_sensors`), in the SDK's motor order."""
        state = read_sensors(self.model, self.data, self.qadr, self.dadr)
        if self.encoder_noise is not None:
            state.q, state.qdot = self.encoder_noise.read(state.q, state.qdot, self.rng)
        msg.tick = tick
        msg.imu_state.quaternion = state.quat.tolist()
        msg.imu_state.gyroscope = state.gyro.tolist()
        msg.imu_state.accelerometer = state.acc.tolist()
        for j, i in enumerate(self.motors):
            s = msg.motor_state[i]
            s.q, s.dq, s.tau_est = float(state.q[j]), float(state.qdot[j]), float(self.tau[j])
        msg.foot_force = [int(round(f)) for f in foot_forces(self.model, self.data, self.feet)]
        msg.wireless_remote = list(self._remote_bytes())

    def _remote_bytes(self) -> bytes:
        if self.keyboard is not None:
            return self.keyboard.remote_bytes(time.monotonic())
        return scripted_bytes(self.remote_script, self._since_first_cmd() or 0.0)

    def _since_first_cmd(self) -> Optional[float]:
        """[s] since the first lowcmd, simulated in lockstep, on the wall clock in real time; None before it."""
        if self.first_cmd_time is None:
            return None
        return self.steps * self.dt if self.lockstep else time.monotonic() - self.first_cmd_time

    def _fault_due(self, within_s: float = float("inf")) -> bool:
        """Whether the fault's time has come (and not passed by within_s)."""
        elapsed = self._since_first_cmd()
        return elapsed is not None and 0.0 <= elapsed - self.fault_at < within_s

    def _inject(self) -> None:
        if self.fault == "tilt" and self._fault_due() and not self.tilted:
            self.tilted = True
            roll = np.radians(75.0)
            self.data.qpos[3:7] = [np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0]
            self.data.qpos[2] += 0.1
        if self.fault == "joint" and self._fault_due(within_s=0.1):
            calf = self.model.joint("FL_calf_joint")
            self.data.qpos[calf.qposadr[0]] = calf.range[0] - 0.6

    def run(self, seconds: float) -> Summary:
        """Physics once the first lowcmd has come, until `seconds` after the start (simulated seconds in lockstep)
        or `stop`; the summary of what the robot did in torque mode (not damping; in real time, its newest lowcmd
        younger than COMMANDED_S)."""
        summary = Summary(robots=1)
        (self._run_lockstep if self.lockstep else self._run_real_time)(seconds, summary)
        summary.falls, summary.seconds = self.track.falls.count, len(summary.cmd) * self.dt
        return summary

    def _run_real_time(self, seconds: float, summary: Summary) -> None:
        publisher = threading.Thread(target=self._publish_loop, daemon=True)
        publisher.start()
        t0, k = time.monotonic(), 0
        while not self.stop.is_set() and time.monotonic() - t0 < seconds:
            with self.lock:
                applied = self.delay.due(self._since_first_cmd() or 0.0)
                tau = self._motor_torques(applied)
                if self.first_cmd_time is not None:
                    self._step(tau)
            if time.monotonic() - self.cmd_time < COMMANDED_S and applied is not None and not is_damping(applied):
                self._record(summary, tau)
            k += 1
            time.sleep(max(0.0, t0 + k * self.dt - time.monotonic()))
        self.stop.set()
        publisher.join(timeout=1.0)

    def _run_lockstep(self, seconds: float, summary: Summary) -> None:
        """Each step: the state out, the lowcmd that answers it in (`await_answer`), the lowcmd due applied."""
        while self.steps * self.dt < seconds and await_answer(lambda: self._publish(self.steps), self.arrived,
                                                              lambda: self.received, self.stop):
            with self.lock:
                applied = self.delay.due(self.steps * self.dt)
                tau = self._motor_torques(applied)
                self._step(tau)
            if applied is not None and not is_damping(applied):
                self._record(summary, tau)

    def _step(self, tau: np.ndarray) -> None:
        """One physics step with the motors' torques `tau` (and the fault, when due); the caller holds `lock`."""
        self._inject()
        self.tau = tau
        self.data.ctrl[self.actuators] = tau
        mujoco.mj_step(self.model, self.data)
        self.steps += 1

    def _record(self, summary: Summary, tau: np.ndarray) -> None:
        d = self.data
        self.torque_mode_height = float(d.qpos[2])
        v = body_frame(d.qpos[3:7], d.qvel[0:3])
        self.track.add(self._since_first_cmd(), d)
        summary.add(self.command[None], np.array([[v[0], v[1], d.qvel[5]]]), tau[None], np.zeros((1, 12)), [0.0])

