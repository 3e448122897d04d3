"""The exported policy in plain MuJoCo, in lockstep with the physics: deploy_mujoco.py's rollout; and the two
worlds a robot-side run can meet.

"training": the export's scene.xml, the world the policy was trained in (its joint stops, this project's joint
model and contacts). "robot": the Go2 as it is built, the DDS stand-in's default: the mechanical joint ranges
(deploy.json's `mechanical_joint_limits`), Unitree's joint model (damping 0.1 N m s/rad, friction loss 0.2 N m,
armature 0.01 kg m^2), Unitree's foot contact (friction 0.4, torsional and rolling, elliptic cones) and its
motors' torque at standstill as the actuators' range (`go2.MOTOR_TORQUE`: the calf's 45.43 N m, not the MJCF's
35.55), with the solver converged rather than fast. "hung": the robot world on a stand, its base held by a weld
at `go2.HANG_HEIGHT` (its free joint stays, so that the IMU reads the base), the feet free: what a robot's
identification run meets. The robot starts from the scene's `start` keyframe (hung: the standing pose); the
sensors are the scene's IMU (orientation, gyroscope, accelerometer) and joint encoders.
"""

import time
from collections import deque
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

from legged_gym.deploy.actuators import MotorCommand
from legged_gym.deploy.controller import Controller
from legged_gym.deploy.observation import RobotState, body_frame, projected_gravity
from legged_gym.deploy.profile import joint_values
from legged_gym.deploy.remote import Keyboard, StickCommand, decode
from legged_gym.metrics.falls import FallDetector
from legged_gym.metrics.summary import Summary
from legged_gym.robots import go2
from legged_gym.utils.errors import ConfigError


WORLDS = ("robot", "training", "hung")


def load_world(export_dir: Path, spec: dict, world: str = "training", profile: Optional[dict] = None) -> mujoco.MjModel:
    """The export's scene as `world` (module docstring); in the robot world or hung, with a robot profile's
    joints."""
    scene = mujoco.MjSpec.from_file(str(Path(export_dir) / spec["scene"]))
    if world in ("robot", "hung"):
        as_built(scene, spec, profile)
        if world == "hung":
            hang(scene)
    elif world != "training":
        raise ConfigError(f"world must be one of {WORLDS}, got '{world}'.")
    elif profile is not None:
        raise ConfigError("a robot profile describes a Go2 as built: use the robot world, not the training one.")
    return scene.compile()


def hang(scene: mujoco.MjSpec, base: str = "base") -> None:
    """The robot on a stand, in place: its `base` body welded to the world at HANG_HEIGHT, no keyframe. The weld
    as stiff as the step allows (MuJoCo's default one let a hung Go2 sag 7 cm and roll 4 degrees; this, 1 mm)."""
    scene.body(base).pos = [0.0, 0.0, go2.HANG_HEIGHT]
    for key in list(scene.keys):
        scene.delete(key)
    weld = scene.add_equality(type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY, name1=base)
    weld.solref = [2 * scene.option.timestep, 1.0]
    weld.solimp = [0.998, 0.9999, 0.001, 0.5, 2.0]


def free_base(scene: mujoco.MjSpec):
    """The body on the scene's free joint: the robot's base, whatever the MJCF names it."""
    bodies = [j.parent for j in scene.joints if j.type == mujoco.mjtJoint.mjJNT_FREE]
    if len(bodies) != 1:
        raise ConfigError(f"the scene has {len(bodies)} free joints, not one: give the MJCF of one floating-base Go2.")
    return bodies[0]


def drop_missing_meshes(scene: mujoco.MjSpec, scene_file: Path) -> int:
    """Every mesh geom and mesh out of the scene, in place, when any mesh file is missing (a snapshot of a
    checkout may lack its large meshes); the number missing. For MJCFs whose collisions are primitives and
    whose masses are stated, the physics is the same."""
    folder = Path(scene_file).parent / scene.meshdir
    missing = [m for m in scene.meshes if not (folder / m.file).is_file()]
    if missing:
        for geom in [g for g in scene.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH]:
            scene.delete(geom)
        for mesh in list(scene.meshes):
            scene.delete(mesh)
    return len(missing)


def set_joints(scene: mujoco.MjSpec, names, joints: dict) -> None:
    """Joints `names` of the scene get `joints`' "damping", "friction_loss" and "armature" (one value per name),
    in place."""
    for i, name in enumerate(names):
        joint = scene.joint(name)
        joint.damping = [joints["damping"][i], 0.0, 0.0]  # viscous only (MuJoCo's damping polynomial)
        joint.frictionloss, joint.armature = joints["friction_loss"][i], joints["armature"][i]


def as_built(scene: mujoco.MjSpec, spec: dict, profile: Optional[dict] = None) -> None:
    """The Go2 as it is built, in place: mechanical stops, Unitree's joints (or a profile's: one robot's fitted
    damping, friction loss and armature), feet and motors, a converged solver."""
    if "mechanical_joint_limits" not in spec:
        raise ConfigError("deploy.json has no mechanical_joint_limits (an export from before them): export the "
                          "policy again with play.py, or use the training world.")
    names = spec["joint_names"]
    unitree = {key: [go2.UNITREE_JOINT[field]] * len(names)
               for key, field in (("damping", "damping"), ("friction_loss", "frictionloss"), ("armature", "armature"))}
    joints = unitree if profile is None else {key: joint_values(profile, names, key) for key in unitree}
    set_joints(scene, names, joints)
    for name, limits in zip(names, spec["mechanical_joint_limits"]):
        scene.joint(name).range = list(limits)
    for actuator in scene.actuators:
        bound = go2.per_joint([actuator.target], go2.MOTOR_TORQUE)[0]
        actuator.ctrlrange = [-bound, bound]
    for pair in scene.pairs:
        if pair.geomname2.endswith("_foot_collision"):
            pair.condim, pair.friction = 6, list(go2.UNITREE_FOOT_FRICTION)
    scene.option.cone, scene.option.impratio = mujoco.mjtCone.mjCONE_ELLIPTIC, 100.0
    scene.option.iterations, scene.option.ls_iterations = 100, 50


def read_sensors(model: mujoco.MjModel, data: mujoco.MjData, qadr, dadr) -> RobotState:
    """What the real robot's IMU and encoders report. Orientation and gyroscope are read off the free joint, as
    the training env reads them (the IMU site is aligned with the base); MuJoCo's sensors would lag one substep."""
    adr = model.sensor("imu_acc").adr[0]
    return RobotState(quat=data.qpos[3:7].copy(), gyro=data.qvel[3:6].copy(), acc=data.sensordata[adr:adr + 3].copy(),
                      q=data.qpos[qadr].copy(), qdot=data.qvel[dadr].copy())


def foot_forces(model: mujoco.MjModel, data: mujoco.MjData, feet) -> np.ndarray:
    """Each foot body's contact force [N] along the contact normals (the Go2's foot sensors), in `feet`'s order."""
    forces, wrench = np.zeros(len(feet)), np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        bodies = (model.geom_bodyid[contact.geom1], model.geom_bodyid[contact.geom2])
        for k, foot in enumerate(feet):
            if foot in bodies:
                mujoco.mj_contactForce(model, data, i, wrench)
                forces[k] += abs(wrench[0])
    return forces


class KeyboardViewer:
    """MuJoCo's passive viewer on a rollout, in real time; its keys are the Go2's remote (`remote.Keyboard`, the
    stand-in's keys): the sticks steer within the trained ranges, x (L2 + select) ends the rollout."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, spec: dict, policy_dt: float):
        import mujoco.viewer
        self.keyboard, self.sticks = Keyboard(), StickCommand.from_spec(spec, policy_dt)
        self.handle = mujoco.viewer.launch_passive(model, data, key_callback=self.on_key)
        self.policy_dt, self.t0, self.steps = policy_dt, time.monotonic(), 0

    def on_key(self, key: int) -> None:  # GLFW key codes: letters upper case, as ASCII
        if 32 <= key < 127:
            self.keyboard.press(chr(key), time.monotonic())

    def command(self) -> Optional[np.ndarray]:
        """This policy step's command; None once the end combination came or the window closed."""
        reading = decode(self.keyboard.remote_bytes(time.monotonic()))
        if reading.pressed("end") or not self.handle.is_running():
            return None
        return self.sticks.update(reading)

    def sync(self) -> None:
        self.handle.sync()
        self.steps += 1
        time.sleep(max(0.0, self.t0 + self.steps * self.policy_dt - time.monotonic()))


def rollout(export_dir: Path, command, seconds: float, latency_substeps: int = 0, world: str = "training",
            viewer: bool = False) -> Summary:
    """`latency_substeps`: each motor command reaches the motors this many physics substeps after the state it
    was computed from (0: at once, as in training); the motors apply it with their qdot of that moment.
    `viewer`: MuJoCo's viewer, the keyboard steering instead of `command` (`KeyboardViewer`)."""
    controller = Controller(export_dir)
    spec = controller.spec
    model = load_world(export_dir, spec, world)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(spec["start"]["keyframe"]).id)
    mujoco.mj_forward(model, data)
    qadr = [model.joint(n).qposadr[0] for n in spec["joint_names"]]
    dadr = [model.joint(n).dofadr[0] for n in spec["joint_names"]]
    cmd = np.asarray(command, dtype=np.float64)
    f = spec["control"]["policy_frequency"]
    summary = Summary(robots=1, seconds=seconds)
    falls, policy_dt = FallDetector(1), controller.sim_dt * controller.substeps
    nothing = MotorCommand(np.zeros(len(qadr)), np.zeros(len(qadr)))
    in_flight, bound = deque([nothing] * latency_substeps), np.asarray(spec["actuator"]["torque_bound"])
    keys = KeyboardViewer(model, data, spec, policy_dt) if viewer else None
    for _ in range(int(round(seconds * f))):
        v = body_frame(data.qpos[3:7], data.qvel[0:3])
        if keys is not None and (cmd := keys.command()) is None:
            break
        controller.act(read_sensors(model, data, qadr, dadr), cmd)
        for _ in range(controller.substeps):
            in_flight.append(controller.motor_command(data.qpos[qadr], data.qvel[dadr]))
            data.ctrl[:] = in_flight.popleft().torque(data.qvel[dadr], bound)
            mujoco.mj_step(model, data)
        falls.update(np.array([data.qpos[2]]), np.array([projected_gravity(data.qpos[3:7])[2] > 0]), policy_dt)
        summary.falls = falls.count
        vel = np.array([v[0], v[1], data.qvel[5]])
        tau, zeta = controller.actuator.tau, controller.actuator.zeta
        summary.add(cmd[None], vel[None], tau[None], zeta[None], [np.linalg.norm(controller.velocity_estimate - v)])
        if keys is not None:
            keys.sync()
    if keys is not None:
        keys.handle.close()
        summary.seconds = len(summary.cmd) * policy_dt
    return summary
