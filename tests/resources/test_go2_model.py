"""The Go2 MJCF against the facts sheet, and basic physical plausibility."""

import mujoco
import numpy as np
import pytest

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.sim.batch_sim import build_spec, compile_spec, drop_visual_meshes
from legged_gym.sim.terrain import Terrain, TerrainCfg

MJCF = f"{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"
LEGS = ["FL", "FR", "RL", "RR"]


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_path(MJCF)


def test_link_masses_match_unitree(model):
    assert model.body("base").mass[0] == pytest.approx(6.921)
    for leg in LEGS:
        assert model.body(f"{leg}_hip").mass[0] == pytest.approx(0.678)
        assert model.body(f"{leg}_thigh").mass[0] == pytest.approx(1.152)
        assert model.body(f"{leg}_calf").mass[0] == pytest.approx(0.154)
        assert model.body(f"{leg}_foot").mass[0] == pytest.approx(0.04)
    assert model.body_subtreemass[1] == pytest.approx(15.0, abs=0.05)


def test_physical_joint_ranges_and_motor_bounds(model):
    for leg in LEGS:
        assert model.joint(f"{leg}_hip_joint").range == pytest.approx([-1.0472, 1.0472])
        thigh = [-1.5708, 3.4907] if leg[0] == "F" else [-0.5236, 4.5379]
        assert model.joint(f"{leg}_thigh_joint").range == pytest.approx(thigh)
        assert model.joint(f"{leg}_calf_joint").range == pytest.approx([-2.7227, -0.83776])
        assert model.actuator(f"{leg}_calf").ctrlrange == pytest.approx([-35.55, 35.55])
        assert model.actuator(f"{leg}_hip").ctrlrange == pytest.approx([-23.7, 23.7])
    assert model.nu == 12 and model.nq == 19


def test_kinematics_hip_and_foot_offsets(model):
    data = mujoco.MjData(model)
    data.qpos[2] = 0.0
    data.qpos[7:] = 0.0
    mujoco.mj_kinematics(model, data)
    assert data.body("FL_hip").xpos == pytest.approx([0.1934, 0.0465, 0.0])
    assert data.body("RR_thigh").xpos == pytest.approx([-0.1934, -0.0465 - 0.0955, 0.0])
    assert data.body("FL_foot").xpos == pytest.approx([0.1934, 0.142, -0.426])


def _plane_sim(model_pose, torque_fn, seconds):
    model = compile_spec(build_spec(MJCF, Terrain(TerrainCfg(mesh_type="plane"), np.random.default_rng(0)), 0.005), {})
    data = mujoco.MjData(model)
    data.qpos[2], data.qpos[7:] = model_pose
    for _ in range(int(seconds / 0.005)):
        data.ctrl[:] = np.clip(torque_fn(data), -model.actuator_ctrlrange[:, 1], model.actuator_ctrlrange[:, 1])
        mujoco.mj_step(model, data)
    return data


STAND = np.array([0.0, 0.8, -1.5] * 4)


def test_pd_held_standing_pose_stays_up_for_5s():
    data = _plane_sim((0.33, STAND), lambda d: 40.0 * (STAND - d.qpos[7:]) - 1.0 * d.qvel[6:], 5.0)
    assert data.qpos[2] > 0.25
    assert data.qpos[3] > 0.99  # still level


def test_limp_robot_falls():
    data = _plane_sim((0.33, STAND), lambda d: np.zeros(12), 2.0)
    assert data.qpos[2] < 0.15


def _visual_meshes(model):
    return [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH]


def test_visual_meshes_are_weightless_and_touch_nothing(model):
    meshes = _visual_meshes(model)
    assert len(meshes) == 5 + 4 * 7  # the base's five, and hip, thigh, calf (two each) and foot per leg
    assert all(model.geom_contype[g] == 0 == model.geom_conaffinity[g] for g in meshes)
    assert all(model.geom_group[g] == 2 for g in meshes)


def test_each_collision_primitive_sits_inside_the_meshes_drawn_for_it(model):
    """A mirrored or misplaced mesh moves away from the primitive it draws (the hip's cylinder is the
    thigh motor, drawn with the thigh, so a body's meshes count with its children's)."""
    data = mujoco.MjData(model)
    for pose in (STAND, np.array([0.5, 0.2, -2.5, -0.5, 1.4, -1.0, 0.3, 2.0, -0.9, -0.2, 0.0, -2.6])):
        data.qpos[:] = 0.0
        data.qpos[2], data.qpos[3], data.qpos[7:] = 0.4, 1.0, pose
        mujoco.mj_kinematics(model, data)
        for geom in range(model.ngeom):
            if model.geom_group[geom] != 3:
                continue
            body = model.geom_bodyid[geom]
            bodies = (body, *np.flatnonzero(model.body_parentid == body))
            points = np.vstack([_mesh_points(model, data, g) for g in _visual_meshes(model)
                                if model.geom_bodyid[g] in bodies])
            centre = data.geom_xpos[geom]
            assert np.all(centre > points.min(0)) and np.all(centre < points.max(0)), model.geom(geom).name


def _mesh_points(model, data, geom):
    mesh = model.geom_dataid[geom]
    verts = model.mesh_vert[model.mesh_vertadr[mesh]:model.mesh_vertadr[mesh] + model.mesh_vertnum[mesh]]
    return verts @ data.geom_xmat[geom].reshape(3, 3).T + data.geom_xpos[geom]


def test_visual_meshes_change_no_physics_bit():
    """The same robot, pushed by the same torques over rough ground, with and without its meshes."""
    terrain = Terrain(TerrainCfg(), np.random.default_rng(0))
    with_meshes = compile_spec(build_spec(MJCF, terrain, 0.005), {})
    spec = build_spec(MJCF, terrain, 0.005)
    drop_visual_meshes(spec)
    without = compile_spec(spec, {})
    assert without.nmesh == 0 and with_meshes.nmesh == 16
    rng = np.random.default_rng(1)
    torques = rng.uniform(-1, 1, (600, 12)) * with_meshes.actuator_ctrlrange[:, 1]
    runs = []
    for model in (with_meshes, without):
        data = mujoco.MjData(model)
        data.qpos[2], data.qpos[7:] = 0.33, STAND
        qpos = []
        for tau in torques:
            data.ctrl[:] = tau
            mujoco.mj_step(model, data)
            qpos.append(data.qpos.copy())
        runs.append(np.array(qpos))
    assert np.array_equal(runs[0], runs[1])
    assert np.abs(runs[0][-1] - runs[0][0]).max() > 0.1  # it did move
