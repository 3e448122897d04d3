"""The Go2 hung on a stand, as MuJoCo sees it: the export's scene.xml with the base welded to the world (its free
joint removed), contacts off, and the joint model a fit varies.

The joint model, per joint type (hip, thigh, calf): viscous damping, friction loss, rotor armature and motor
strength (the actuator's gear: the torque at the joint per N m requested, as training's domain randomization
applies it). Per type, not per joint: the four legs' joints of one type share their motor and gearing, so one
value pools four joints' data (a quarter of the parameters, each interval about half as wide), and the
training's joint model is per type too. One latency for the robot: every motor shares the loop.
"""

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from legged_gym.deploy.sim2sim import drop_missing_meshes, free_base
from legged_gym.robots.go2 import HANG_HEIGHT

QUANTITIES = ("damping", "friction_loss", "armature", "motor_strength")
UNITS = {"damping": "N m s/rad", "friction_loss": "N m", "armature": "kg m^2", "motor_strength": "1",
         "latency": "ms"}
JOINT_TYPES = ("hip", "thigh", "calf")
FIT_DT = 0.001  # [s] the fit's physics step: 5 per 5 ms tick, so that a latency moves the torque by 1/5 tick
# the soft friction-loss constraint solved to convergence each step, so that a fit's finite differences see
# the parameters, not the solver's early stop
SOLVER_ITERATIONS, SOLVER_TOLERANCE = 50, 1e-12


@dataclass
class JointModel:
    """One robot's joints: per joint type, the four quantities; and its loop's latency."""
    values: dict  # {joint type: {quantity: value}}
    latency_s: float

    @classmethod
    def uniform(cls, damping, friction_loss, armature, motor_strength, latency_s) -> "JointModel":
        one = dict(zip(QUANTITIES, (damping, friction_loss, armature, motor_strength)))
        return cls({t: dict(one) for t in JOINT_TYPES}, latency_s)

    @classmethod
    def nominal(cls, spec: dict, latency_s: float) -> "JointModel":
        """The export's joint model (deploy.json's joint_dynamics), at `latency_s`."""
        n = spec["joint_dynamics"]["nominal"]
        return cls.uniform(n["damping"], n["friction_loss"], n["armature"], n["motor_strength"], latency_s)


def joint_type(name: str) -> str:
    return name.split("_")[1]


def groups(joint_names) -> dict:
    """{joint type: the joint names of that type}, in deploy.json's order."""
    return {t: [n for n in joint_names if joint_type(n) == t] for t in JOINT_TYPES}


def hung_spec(scene_file: Path, timestep: float = FIT_DT) -> mujoco.MjSpec:
    """The Go2 of `scene_file` (an export's scene.xml, or another MJCF of the robot with the same joint names)
    hung: base fixed at HANG_HEIGHT, no contacts, no keyframe or sensor (a fit reads the state)."""
    scene = mujoco.MjSpec.from_file(str(scene_file))
    drop_missing_meshes(scene, scene_file)
    base = free_base(scene)
    scene.delete(base.first_joint())
    base.pos = [0.0, 0.0, HANG_HEIGHT]
    for element in [*scene.keys, *scene.sensors]:
        scene.delete(element)
    scene.option.timestep = timestep
    scene.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    scene.option.iterations, scene.option.ls_iterations = SOLVER_ITERATIONS, SOLVER_ITERATIONS
    scene.option.tolerance = SOLVER_TOLERANCE
    return scene


def export_scene(export_dir: Path, spec: dict) -> Path:
    return Path(export_dir) / spec["scene"]


def set_joint_values(scene: mujoco.MjSpec, joint_names, kind: str, quantity: str, value: float) -> None:
    """One quantity of one joint type into the spec (the modifier a fit's parameter applies)."""
    for name in groups(joint_names)[kind]:
        joint = scene.joint(name)
        if quantity == "damping":
            joint.damping = [value, 0.0, 0.0]  # viscous only (MuJoCo's damping polynomial)
        elif quantity == "friction_loss":
            joint.frictionloss = value
        elif quantity == "armature":
            joint.armature = value
        else:
            actuator_of(scene, name).gear[0] = value


def actuator_of(scene: mujoco.MjSpec, joint_name: str):
    return next(a for a in scene.actuators if a.target == joint_name)


def apply(scene: mujoco.MjSpec, joint_names, joints: JointModel) -> mujoco.MjSpec:
    for kind, values in joints.values.items():
        for quantity, value in values.items():
            set_joint_values(scene, joint_names, kind, quantity, value)
    return scene


@dataclass
class Layout:
    """Where the policy-ordered joints sit in a compiled hung model: qpos, qvel and actuator indices."""
    qadr: np.ndarray
    dadr: np.ndarray
    actuators: np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel, joint_names) -> "Layout":
        actuator_of_joint = {int(model.actuator_trnid[a, 0]): a for a in range(model.nu)}
        return cls(np.array([model.joint(n).qposadr[0] for n in joint_names]),
                   np.array([model.joint(n).dofadr[0] for n in joint_names]),
                   np.array([actuator_of_joint[model.joint(n).id] for n in joint_names]))
