"""The Go2 MJCF against the facts sheet, and basic physical plausibility."""

import mujoco
import numpy as np
import pytest

from legged_gym import LEGGED_GYM_ROOT_DIR
from legged_gym.sim.batch_sim import build_spec, compile_spec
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
