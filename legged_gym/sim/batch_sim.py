"""The robot on its terrain, as `num_envs` simulations of one `mujoco.batch.Batch`.

State is read and written through the batch's live `(num_envs, ...)` views;
per-simulation dynamics (masses, inertias, friction) through `expand`. The
robot's collision geoms (names ending in `_collision`) touch only the ground,
through explicit contact pairs, so no broadphase runs.
"""

from typing import Optional

import mujoco
import numpy as np
from mujoco import batch as mj_batch

from legged_gym.sim.terrain import FLOOR, Terrain
from legged_gym.utils.errors import ConfigError


def build_spec(asset_file: str, terrain: Terrain, dt: float, solver_iterations: Optional[int] = None,
               ls_iterations: Optional[int] = None) -> mujoco.MjSpec:
    """The robot MJCF with the ground (and a ceiling) and a contact pair per collision geom."""
    try:
        spec = mujoco.MjSpec.from_file(str(asset_file))
    except Exception as err:  # mujoco raises bare ValueError/Exception on parse errors
        raise ConfigError(f"Cannot load robot MJCF '{asset_file}': {err}. Fix the file or set asset.file.") from None
    spec.option.timestep = dt
    if solver_iterations is not None:
        spec.option.iterations = solver_iterations
    if ls_iterations is not None:
        spec.option.ls_iterations = ls_iterations
    cfg = terrain.cfg
    robot = [geom.name for geom in spec.geoms if geom.name.endswith("_collision")]
    floor = terrain.add_to_spec(spec)
    obstacles = [(floor, cfg.friction)]
    if cfg.ceiling_height is not None:
        obstacles.append((add_ceiling(spec, cfg.ceiling_height, cfg.ceiling_x), cfg.ceiling_friction))
    for obstacle, mu in obstacles:
        for name in robot:
            spec.add_pair(geomname1=obstacle, geomname2=name, condim=3, friction=[mu, mu, 0.005, 1e-4, 1e-4],
                          solref=list(cfg.contact_solref))
    return spec


def add_ceiling(spec: mujoco.MjSpec, height: float, x_range: tuple[float, float]) -> str:
    """A 0.5 m thick slab whose underside is `height` above the ground over `x_range`, 2 m wide (thick, so
    that a robot pressing up into it cannot come out on top); its name."""
    (x0, x1), name = x_range, CEILING
    spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=[(x1 - x0) / 2, 1.0, 0.25],
                            pos=[(x0 + x1) / 2, 0.0, height + 0.25], contype=0, conaffinity=0,
                            rgba=[0.8, 0.5, 0.3, 0.5])
    return name


CEILING = "ceiling"


def drop_visual_meshes(spec: mujoco.MjSpec) -> None:
    """Replace the robot's visual meshes by its collision primitives, drawn: a scene that loads without the
    mesh files. Neither touches the physics (visual geoms have no contact and no mass, and a geom's group
    and colour only matter to the renderer)."""
    for geom in [g for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH and g.contype == 0 == g.conaffinity]:
        spec.delete(geom)
    for mesh in list(spec.meshes):
        spec.delete(mesh)
    spec.meshdir = ""
    for geom in spec.geoms:
        if geom.name.endswith("_collision"):
            geom.group, geom.rgba = 2, [0.7, 0.72, 0.78, 1.0]


def motor_joints(spec: mujoco.MjSpec) -> list[str]:
    """Names of the joints the motors drive, in motor order."""
    return [actuator.target for actuator in spec.actuators]


def set_joint_ranges(spec: mujoco.MjSpec, joint_ranges: dict[str, tuple[float, float]]) -> None:
    for name, limits in joint_ranges.items():
        spec.joint(name).range = list(limits)


def joint_ranges_of(spec: mujoco.MjSpec, joint_names: list[str]) -> dict[str, tuple[float, float]]:
    """The spec's own joint ranges (the MJCF's: the robot's mechanical stops), by joint name."""
    return {name: tuple(float(x) for x in spec.joint(name).range) for name in joint_names}


def compile_spec(spec: mujoco.MjSpec, joint_ranges: dict[str, tuple[float, float]]) -> mujoco.MjModel:
    """Apply the task's joint ranges (none: the MJCF's) and compile."""
    set_joint_ranges(spec, joint_ranges)
    try:
        return spec.compile()
    except Exception as err:
        raise ConfigError(f"Robot MJCF does not compile: {err}.") from None


def inertia_with_point_mass(mass, com, inertia, iquat, dm, offset):
    """Body inertials after adding point masses `dm` at body-frame `offset`, all (n, ...).

    Returns new (mass, com, principal inertia, iquat): the inertia tensor about
    the new centre of mass (parallel-axis theorem) and its principal axes.
    """
    total = mass + dm
    new_com = (mass[:, None] * com + dm[:, None] * offset) / total[:, None]
    rot = _quats_to_mats(iquat)
    tensor = rot @ (inertia[:, :, None] * np.swapaxes(rot, 1, 2))

    def shift(m, d):
        return m[:, None, None] * ((d * d).sum(1)[:, None, None] * np.eye(3) - d[:, :, None] * d[:, None, :])

    tensor = tensor + shift(mass, com - new_com) + shift(dm, offset - new_com)
    principal, axes = np.linalg.eigh(tensor)
    axes[:, :, 2] *= np.sign(np.linalg.det(axes))[:, None]  # a proper rotation
    return total, new_com, np.maximum(principal, 1e-6), _mats_to_quats(axes)


def _quats_to_mats(q):
    """Unit quaternions (n, 4), w first, to rotation matrices (n, 3, 3)."""
    w, x, y, z = q.T
    return np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ], 1).reshape(-1, 3, 3)


def _mats_to_quats(mats):
    """Rotation matrices (n, 3, 3) to unit quaternions (n, 4), w first, vectorized."""
    m = mats
    w = np.sqrt(np.maximum(0.0, 1 + m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2])) / 2
    x = np.sqrt(np.maximum(0.0, 1 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2])) / 2
    y = np.sqrt(np.maximum(0.0, 1 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2])) / 2
    z = np.sqrt(np.maximum(0.0, 1 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2])) / 2
    x = np.copysign(x, m[:, 2, 1] - m[:, 1, 2])
    y = np.copysign(y, m[:, 0, 2] - m[:, 2, 0])
    z = np.copysign(z, m[:, 1, 0] - m[:, 0, 1])
    q = np.stack([w, x, y, z], 1)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


class BatchSim:
    def __init__(self, model: mujoco.MjModel, num_envs: int, threads: int, joint_names: list[str]):
        self.model = model
        self.num_envs = num_envs
        self.batch = mj_batch.Batch(model, num_envs, threads)
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self.sensordata = self.batch.bind("sensordata")
        # (num_envs, nbody, 6) external wrench per body, [torque, force] in the world frame: contacts plus
        # xfrc_applied (see contact_forces); MuJoCo computes it for the IMU's accelerometer anyway
        self.cfrc_ext = self.batch.bind("cfrc_ext")
        self.xpos = self.batch.bind("xpos")  # (num_envs, nbody, 3) body frames' positions, world
        self.xfrc_applied = self.batch.bind("xfrc_applied")  # (num_envs, nbody, 6) [force, torque], world frame
        self.qpos_adr = np.array([model.joint(n).qposadr[0] for n in joint_names])
        self.dof_adr = np.array([model.joint(n).dofadr[0] for n in joint_names])
        self.jnt_ids = np.array([model.joint(n).id for n in joint_names])
        # the state is read as qpos[7:] / qvel[6:] in motor order: the free joint first, then the motors' joints
        if not np.array_equal(self.qpos_adr, np.arange(7, 7 + len(joint_names))):
            raise ConfigError("The MJCF must have a free joint first and its motors in kinematic-tree joint order.")
        self.torque_bound = model.actuator_ctrlrange[:, 1].copy()
        acc = model.sensor("imu_acc")
        self.acc_slice = slice(acc.adr[0], acc.adr[0] + 3)
        self._warnings = self.batch.warning[:, :, 1]

    def contact_forces(self) -> np.ndarray:
        """(num_envs, nbody, 3) contact force on each body [N], world frame: cfrc_ext's force without the
        forces applied through xfrc_applied (a disturbance is not a contact)."""
        return self.cfrc_ext[:, :, 3:] - self.xfrc_applied[:, :, :3]

    @property
    def threads(self) -> int:
        return self.batch.nthread

    def randomize(self, base_body: str, added_mass, com_offset, link_bodies: list[str], link_dm, friction) -> None:
        """Per-simulation dynamics: base payload (mass at a CoM offset), link masses, ground friction."""
        m = self.model
        base = m.body(base_body).id
        mass, ipos = self.batch.expand("body_mass"), self.batch.expand("body_ipos")
        inertia, iquat = self.batch.expand("body_inertia"), self.batch.expand("body_iquat")
        n = self.num_envs
        total, com, principal, quat = inertia_with_point_mass(
            np.full(n, m.body_mass[base]), np.tile(m.body_ipos[base], (n, 1)),
            np.tile(m.body_inertia[base], (n, 1)), np.tile(m.body_iquat[base], (n, 1)), added_mass, com_offset)
        mass[:, base], ipos[:, base], inertia[:, base], iquat[:, base] = total, com, principal, quat
        links = [m.body(b).id for b in link_bodies]
        scale = (m.body_mass[links] + link_dm) / m.body_mass[links]
        mass[:, links] = m.body_mass[links] * scale
        inertia[:, links] = m.body_inertia[links] * scale[:, :, None]
        pair_friction = self.batch.expand("pair_friction")
        ground = m.pair_geom1 == m.geom(FLOOR).id  # a ceiling keeps its own friction
        pair_friction[:, ground, 0:2] = friction[:, None, None]
        self.batch.set_const()

    def set_stops(self, ranges: np.ndarray) -> None:
        """Every simulation's motor joints stop at (njoints, 2) `ranges` [rad] (the model's own: its MJCF's)."""
        self.batch.expand("jnt_range")[:, self.jnt_ids] = ranges

    def nominal_joint_dynamics(self) -> np.ndarray:
        """(4,) the model's damping, friction loss, armature and motor strength (gear) of the first motor joint."""
        m, dof = self.model, self.dof_adr[0]
        return np.array([m.dof_damping[dof], m.dof_frictionloss[dof], m.dof_armature[dof], m.actuator_gear[0, 0]])

    def set_joint_dynamics(self, ids: np.ndarray, dynamics: np.ndarray) -> None:
        """Simulations `ids` get [damping, friction loss, armature, motor strength]: (len(ids), 4) alike on every
        motor joint, or (len(ids), njoints, 4) per joint. Armature and gear feed mj_setConst, which then runs for
        those simulations (their state stays)."""
        if not len(ids):
            return
        rows = np.asarray(ids)[:, None]
        per_joint = np.broadcast_to(dynamics[:, None, :] if dynamics.ndim == 2 else dynamics,
                                    (len(ids), len(self.dof_adr), 4))
        for column, name in enumerate(("dof_damping", "dof_frictionloss", "dof_armature")):
            self.batch.expand(name)[rows, self.dof_adr] = per_joint[:, :, column]
        self.batch.expand("actuator_gear")[rows, np.arange(len(self.dof_adr)), 0] = per_joint[:, :, 3]
        self.batch.set_const(ids)

    def reset(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Reset simulations `ids` to the given state (and clear their warnings)."""
        self.batch.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        self.xfrc_applied[ids] = 0.0
        self.qpos[ids] = qpos
        self.qvel[ids] = qvel
        self.batch.forward(ids)

    def step(self) -> np.ndarray:
        """One physics substep of every simulation; returns a mask of those that diverged.

        A simulation diverged if MuJoCo raised in it or warned (it then resets
        itself to the model's defaults, which the caller must replace).
        """
        failed = np.zeros(self.num_envs, dtype=bool)
        try:
            self.batch.step()
        except mj_batch.SimulationError as err:
            failed[err.ids] = True
        return failed | (self._warnings > 0).any(axis=1)
