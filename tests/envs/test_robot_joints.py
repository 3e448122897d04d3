"""go2_sata_robot's joints: the Go2's mechanical stops with SATA's ranges as the trained range, the joint model
randomized per robot through per-world model fields, the termination margin that grows with G."""

import numpy as np
import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError

FLAT = ["terrain.mesh_type=plane", "sim.threads=1"]
FRONT_THIGH = 1  # FL_thigh_joint in motor order


def robot_env(*overrides, num_envs=8):
    return task_registry.make_env("go2_sata_robot", overrides=[f"env.num_envs={num_envs}", *FLAT, *overrides])


def test_the_robot_task_stops_joints_where_the_go2_does_and_trains_sata_ranges():
    env = robot_env()
    assert env.sim.model.jnt_range[1 + FRONT_THIGH].tolist() == pytest.approx([-1.5708, 3.4907])  # the MJCF's
    assert env.dof_limits[FRONT_THIGH].tolist() == pytest.approx([0.0, 1.5])  # SATA's, the penalty's and the end's
    paper = task_registry.make_env("go2_sata", overrides=["env.num_envs=2", *FLAT])
    assert paper.sim.model.jnt_range[1 + FRONT_THIGH].tolist() == pytest.approx([0.0, 1.5])  # a hard stop there
    assert torch.equal(paper.dof_limits, env.dof_limits) and torch.equal(paper.mechanical_limits, env.mechanical_limits)


def test_joint_models_are_drawn_per_robot_at_reset_into_the_model_fields():
    env = robot_env("growth.fixed_G=1.0")
    sim, dof = env.sim, env.sim.dof_adr
    damping = sim.batch.expand("dof_damping")[:, dof]
    assert np.ptp(damping[:, 0]) > 0 and (damping == damping[:, :1]).all()  # robots differ; a robot's joints alike
    assert np.allclose(damping[:, 0], env.joint_dynamics[:, 0].numpy(), atol=1e-6)
    assert np.allclose(sim.batch.expand("actuator_gear")[:, :, 0], env.joint_dynamics[:, 3:4].numpy(), atol=1e-6)
    lo, hi = (0.01, 2.5)
    assert ((damping >= lo - 1e-9) & (damping <= hi + 1e-9)).all()
    before = damping[3].copy()
    env.reset_idx(torch.tensor([5]))
    after = sim.batch.expand("dof_damping")[:, dof]
    assert np.array_equal(after[3], before) and not np.array_equal(after[5], damping[5])  # only the reset robot
    critic = env.get_observations()["critic"]
    assert critic.shape[1] == 63 + 4 and (critic[:, -4:] >= 0).all() and (critic[:, -4:] <= 1).all()


def test_joint_models_grow_from_the_mjcfs_with_g():
    early = robot_env(num_envs=64)  # G = 0.13 at the first step
    spread = early.joint_dynamics - torch.from_numpy(early.sim.nominal_joint_dynamics()).float()
    assert spread[:, 0].max() <= 0.13 * (2.5 - 0.01) + 1e-3


def test_nominal_evaluation_keeps_the_mjcfs_joints():
    from legged_gym.evaluation.conditions import NOMINAL
    env = robot_env(*NOMINAL)
    assert np.allclose(env.sim.batch.expand("dof_damping")[:, env.sim.dof_adr], 0.01)


def test_bad_joint_model_ranges_are_a_config_error():
    with pytest.raises(ConfigError, match="domain_rand.joint_dynamics"):
        robot_env("domain_rand.joint_dynamics.damping_range=[1.0,0.5]")


def test_the_termination_margin_past_the_trained_range_shrinks_to_its_value_as_g_grows():
    env = robot_env("growth.fixed_G=0.5", "domain_rand.joint_dynamics.randomize=false", num_envs=2)
    env.sim.qpos[:, 7 + FRONT_THIGH] = 1.5 + 0.3  # past the trained range, inside the G = 0.5 margin (0.6 rad)
    env._refresh_state()
    env.step_dt = env.cfg.sim.dt * env.hold_substeps
    env.check_termination()
    assert not env.termination_flags["joint_limit"].any()
    env.cfg.growth.fixed_G = 1.0  # margin 0.15 rad
    env.check_termination()
    assert env.termination_flags["joint_limit"].all()
