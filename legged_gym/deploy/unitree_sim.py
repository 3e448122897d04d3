"""Unitree's own MuJoCo simulator and DDS bridge (unitreerobotics/unitree_mujoco), headless, as a stand-in for
the robot: the rehearsal against a world that is not ours.

The user's checkout gives the Go2 MJCF (`unitree_robots/go2/scene.xml`, Unitree's masses, joints, feet and
contacts) and the bridge (`simulate_python/unitree_sdk2py_bridge.py`: rt/lowstate from the MJCF's sensors, each
rt/lowcmd applied to the motors as it arrives, tau + kp (q_cmd - q) + kd (dq_cmd - dq) on the sensors of that
moment). Nothing of it is copied here; this module only loads them and steps the physics at 5 ms, without Unitree's
viewer, from the robot lying in the export's default pose. MuJoCo computes the sensors before it integrates a
step, so the bridge's lowstate is the state one step (5 ms) before the physics' own: Unitree's simulator as it is.

In real time by default, as Unitree runs it. Lockstep (`lockstep`, with deploy_go2.py --lockstep, as go2_dds_sim's):
the bridge's lowstate thread is stopped and each step publishes its lowstate once (the bridge's own
PublishLowState, with the step as its tick), waits for the lowcmd that answers it and steps the physics: the same
run whatever the CPU. `latency_ms` (or lockstep): the bridge's lowcmd subscription is closed and each step hands the
lowcmd due (`dds_sim.DelayLine`, `latency_ms` after it arrived) to the bridge's own handler, which computes its
kp and kd terms on the sensors of that step, as a motor driver does. `encoder_noise` (lockstep only): each
published lowstate's q and dq as a Go2's encoders are assumed to read them (`encoders.EncoderNoise`), the
sensors put back before the physics or the bridge's handler read them again.

Changes to the scene, all stated on the first line: the obstacle course in front of the robot is removed (bars
1.2 m ahead), and the visual meshes are dropped when the checkout lacks them (a snapshot may; collisions are
primitives, so the physics is the same). With a robot profile (`profile.py`) its joints replace the MJCF's
(damping, friction loss, armature) and its motor strength scales the motors' gear. Hung (`hung`), the base is
welded in the air at `go2.HANG_HEIGHT` and the legs start in the standing pose: Unitree's Go2 on a stand, for an
identification run.
"""

import sys
import threading
import time
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

from legged_gym.deploy.dds_sim import DelayLine, Track, await_answer, is_damping
from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.export import start_qpos
from legged_gym.deploy.profile import joint_values
from legged_gym.deploy.sim2sim import drop_missing_meshes, free_base, hang, set_joints
from legged_gym.deploy.observation import body_frame
from legged_gym.deploy.spec import load_spec
from legged_gym.metrics.summary import Summary
from legged_gym.robots import go2
from legged_gym.utils.errors import ConfigError

SCENE = Path("unitree_robots") / "go2" / "scene.xml"
BRIDGE = Path("simulate_python") / "unitree_sdk2py_bridge.py"
DT = 0.005  # [s] unitree_mujoco's config.SIMULATE_DT


def unitree_scene(checkout: Path, profile: Optional[dict] = None,
                  hung: bool = False) -> tuple[mujoco.MjModel, list[str]]:
    """Unitree's Go2 scene, flat (with a profile: that robot's joints and motors; hung: on a stand), and what was
    changed in it."""
    path = Path(checkout) / SCENE
    if not path.is_file() or not (Path(checkout) / BRIDGE).is_file():
        raise ConfigError(f"{checkout} is not a unitree_mujoco checkout (no {SCENE} or {BRIDGE}): "
                          "git clone https://github.com/unitreerobotics/unitree_mujoco and give its folder.")
    spec = mujoco.MjSpec.from_file(str(path))
    changes = []
    obstacles = [g for g in spec.worldbody.geoms if g.name != "floor"]
    for geom in obstacles:
        spec.delete(geom)
    changes.append(f"removed the {len(obstacles)} obstacles in front of the robot")
    missing = drop_missing_meshes(spec, path)
    if missing:
        changes.append(f"dropped the visual meshes ({missing} mesh files missing)")
    spec.option.timestep = DT
    if profile is not None:
        with_profile(spec, profile)
        changes.append("the profile's joints and motor strength")
    if hung:
        hang(spec, free_base(spec).name)
        changes.append(f"the base welded {go2.HANG_HEIGHT:g} m up")
    return spec.compile(), changes


def with_profile(spec: mujoco.MjSpec, profile: dict) -> None:
    """A robot profile's joints on the scene's motor joints, in place: damping, friction loss, armature, and its
    motor strength as each motor's gear."""
    names = [actuator.target for actuator in spec.actuators]
    values = {key: joint_values(profile, names, key) for key in ("damping", "friction_loss", "armature",
                                                                  "motor_strength")}
    set_joints(spec, names, values)
    for strength, actuator in zip(values["motor_strength"], spec.actuators):
        actuator.gear = [strength, 0.0, 0.0, 0.0, 0.0, 0.0]


def load_bridge(checkout: Path):
    """Unitree's UnitreeSdk2Bridge class from the checkout (its imports: unitree_sdk2py, pygame, its config)."""
    sys.path.insert(0, str(Path(checkout) / "simulate_python"))
    try:
        from unitree_sdk2py_bridge import UnitreeSdk2Bridge
    except ImportError as err:
        raise ConfigError(f"Unitree's bridge does not import ({err}): it needs unitree_sdk2py (README, Deploy on a "
                          "Go2) and pygame (pip install pygame).") from None
    return UnitreeSdk2Bridge


class UnitreeStandIn:
    """The scene and Unitree's bridge on `domain`, the robot lying in the export's default pose."""

    def __init__(self, sdk, checkout: Path, export_dir: Path, domain: int, lockstep: bool = False,
                 latency_ms: float = 0.0, profile: Optional[dict] = None, hung: bool = False,
                 encoder_noise: Optional[EncoderNoise] = None):
        if encoder_noise is not None and not lockstep:
            raise ConfigError("encoder noise needs --lockstep: in real time the bridge's own thread publishes the "
                              "sensors as they are.")
        spec = load_spec(export_dir)
        self.model, self.changes = unitree_scene(checkout, profile, hung)
        self.data = mujoco.MjData(self.model)
        names = spec["joint_names"]
        self.qadr = [self.model.joint(n).qposadr[0] for n in names]
        if hung:
            self.data.qpos[2] = go2.HANG_HEIGHT
            self.data.qpos[self.qadr] = go2.pose(names, go2.STANDING)
        else:
            self.data.qpos[:] = start_qpos(self.model, names, np.asarray(spec["default_joint_pos"]))
        mujoco.mj_forward(self.model, self.data)
        sdk.channel.ChannelFactoryInitialize(domain, "lo")
        self.bridge = load_bridge(checkout)(self.model, self.data)
        self.lockstep, self.delayed, self.steps = lockstep, lockstep or latency_ms > 0, 0
        if self.delayed:
            self.bridge.low_cmd_suber.Close()
        if lockstep:
            self.bridge.lowStateThread.Wait(1.0)
        self.delay, self.track = DelayLine(latency_ms / 1e3), Track(DT)
        self.encoder_noise, self.rng = encoder_noise, np.random.default_rng(0)
        self.torque_mode = False  # the lowcmd applied is in torque mode (not damping): what the summary records
        self.arrived, self.received = threading.Condition(), 0
        self._sub = sdk.channel.ChannelSubscriber("rt/lowcmd", sdk.LowCmd_)  # beside the bridge's own
        self._sub.Init(self._on_lowcmd, 10)
        self.stop = threading.Event()
        self.highest = float("nan")  # [m] the base's highest in torque mode

    def _on_lowcmd(self, msg) -> None:
        if not self.delayed:  # the bridge applies it as it arrives
            self.torque_mode = not is_damping(msg)
            return
        with self.arrived:
            self.delay.push(self.steps * DT, msg)
            self.received += 1
            self.arrived.notify_all()

    def _publish(self) -> None:
        """The bridge's lowstate, its tick the step's; 1-based, as the bridge's own thread may have sent tick 0."""
        self.bridge.low_state.tick = self.steps + 1
        if self.encoder_noise is None:
            self.bridge.PublishLowState()
            return
        n, sensors = self.bridge.num_motor, self.data.sensordata  # the bridge's layout: q, then dq, per motor
        true = sensors[:2 * n].copy()
        sensors[:n], sensors[n:2 * n] = self.encoder_noise.read(true[:n], true[n:], self.rng)
        try:
            self.bridge.PublishLowState()
        finally:
            sensors[:2 * n] = true

    def _apply_due(self) -> None:
        """The lowcmd due at this step, through the bridge's handler (its kp, kd terms on the sensors of now)."""
        with self.arrived:
            cmd = self.delay.due(self.steps * DT)
        if cmd is not None:
            self.bridge.LowCmdHandler(cmd)
            self.torque_mode = not is_damping(cmd)

    def run(self, seconds: float, command) -> Summary:
        """The physics for `seconds` (simulated: in lockstep, from the first lowcmd); the summary of the robot while
        the lowcmd applied is in torque mode."""
        summary, t0 = Summary(robots=1), time.monotonic()
        self.highest = 0.0
        cmd = np.asarray(command, dtype=np.float64)[None]
        while not self.stop.is_set() and self.steps * DT < seconds:
            if self.lockstep and not await_answer(self._publish, self.arrived, lambda: self.received, self.stop):
                break
            if self.delayed:
                self._apply_due()
            mujoco.mj_step(self.model, self.data)
            self.steps += 1
            if self.torque_mode:
                self._record(summary, cmd)
            if not self.lockstep:
                time.sleep(max(0.0, t0 + self.steps * DT - time.monotonic()))
        summary.falls, summary.seconds = self.track.falls.count, len(summary.cmd) * DT
        return summary

    def _record(self, summary: Summary, cmd: np.ndarray) -> None:
        d = self.data
        v = body_frame(d.qpos[3:7], d.qvel[0:3])
        self.track.add(self.steps * DT, d)
        summary.add(cmd, np.array([[v[0], v[1], d.qvel[5]]]), d.actuator_force[None].copy(), np.zeros((1, 12)), [0.0])
        self.highest = max(self.highest, float(d.qpos[2]))
