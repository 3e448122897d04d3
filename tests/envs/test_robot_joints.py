"""go2_sata_robot's joints: the Go2's mechanical stops with SATA's ranges as the trained range, the joint model
randomized per robot through per-world model fields and ramped in from its stage, the termination margin that
grows with G and the termination's own stage (go2_sata_robot has no joint-limit termination; the option stays,
and the tests keep it working)."""

import numpy as np
import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError

FLAT = ["terrain.mesh_type=plane", "sim.threads=1"]
FRONT_THIGH = 1  # FL_thigh_joint in motor order


# go2_sata_robot's last stage: its joints randomized and the Go2's stops from the first step
LAST_STAGE = ["domain_rand.joint_dynamics.ramp_start_steps=0", "domain_rand.joint_dynamics.ramp_steps=0",
              "asset.mechanical_stops_from_steps=0"]
# a joint-limit termination as the option sets it: 0.15 rad / G^2 past the range
TERMINATION = ["asset.termination_margin=0.15", "asset.termination_margin_grows=true"]


def robot_env(*overrides, num_envs=8):
    return task_registry.make_env("go2_sata_robot", overrides=[f"env.num_envs={num_envs}", *FLAT, *overrides])


def damping_spread(env, env_ids) -> float:
    """The largest drawn joint damping above the MJCF's after resetting robots `env_ids`."""
    env.reset_idx(env_ids)
    return (env.joint_dynamics[env_ids, 0] - float(env.sim.nominal_joint_dynamics()[0])).max().item()


def stops(env) -> np.ndarray:
    """(num_envs, 2) where each robot's front thigh stops now."""
    return env.sim.batch.expand("jnt_range")[:, 1 + FRONT_THIGH]


def test_the_robot_task_stops_joints_where_the_go2_does_and_trains_sata_ranges():
    env = robot_env(*LAST_STAGE)
    assert env.sim.model.jnt_range[1 + FRONT_THIGH].tolist() == pytest.approx([-1.5708, 3.4907])  # the MJCF's
    assert np.allclose(stops(env), [-1.5708, 3.4907], atol=1e-4)
    assert env.dof_limits[FRONT_THIGH].tolist() == pytest.approx([0.0, 1.5])  # SATA's, the penalty's and the end's
    paper = task_registry.make_env("go2_sata", overrides=["env.num_envs=2", *FLAT])
    assert paper.sim.model.jnt_range[1 + FRONT_THIGH].tolist() == pytest.approx([0.0, 1.5])  # a hard stop there
    assert torch.equal(paper.dof_limits, env.dof_limits) and torch.equal(paper.mechanical_limits, env.mechanical_limits)


def test_satas_stops_hold_until_their_stage_and_the_go2s_from_it_on_resume_too():
    env = robot_env("asset.mechanical_stops_from_steps=2", "domain_rand.joint_dynamics.randomize=false")
    assert np.allclose(stops(env), [0.0, 1.5])
    push_back = torch.zeros(env.num_envs, env.num_actions)
    push_back[:, FRONT_THIGH] = 10.0  # full activation towards the rear: the thigh to its upper stop
    env.step(push_back)
    assert np.allclose(stops(env), [0.0, 1.5])
    env.step(push_back)
    assert np.allclose(stops(env), [-1.5708, 3.4907], atol=1e-4)
    for _ in range(60):
        env.step(push_back)
    assert (env.dof_pos[:, FRONT_THIGH] > 1.5 + 0.2).all()  # past SATA's range, where the Go2 lets it go
    resumed = robot_env("asset.mechanical_stops_from_steps=2", "domain_rand.joint_dynamics.randomize=false")
    resumed.load_state_dict(env.state_dict())
    assert np.allclose(stops(resumed), [-1.5708, 3.4907], atol=1e-4)
    before = robot_env("asset.mechanical_stops_from_steps=1000", "domain_rand.joint_dynamics.randomize=false")
    for _ in range(62):
        before.step(push_back)
    assert (before.dof_pos[:, FRONT_THIGH] < 1.5 + 0.05).all()  # SATA's stop holds it


def test_joint_models_are_drawn_per_robot_at_reset_into_the_model_fields():
    env = robot_env("growth.fixed_G=1.0", *LAST_STAGE)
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
    early = robot_env(*LAST_STAGE, num_envs=64)  # G = 0.13 at the first step
    spread = early.joint_dynamics - torch.from_numpy(early.sim.nominal_joint_dynamics()).float()
    assert 0 < spread[:, 0].max() <= 0.13 * (2.5 - 0.01) + 1e-3


def test_joint_models_stay_the_mjcfs_until_their_stage_and_open_over_its_ramp():
    env = robot_env("growth.fixed_G=1.0", "domain_rand.joint_dynamics.ramp_start_steps=4",
                    "domain_rand.joint_dynamics.ramp_steps=8", num_envs=64)
    robots = torch.arange(64)
    env.policy_step = 3
    assert damping_spread(env, robots) == pytest.approx(0.0, abs=1e-6)
    env.policy_step = 8  # halfway through the ramp
    assert 0.6 < damping_spread(env, robots) <= 0.5 * (2.5 - 0.01) + 1e-3
    env.policy_step = 20
    assert damping_spread(env, robots) > 0.5 * (2.5 - 0.01)


def test_go2_sata_robot_gets_the_go2s_stops_from_iteration_600_random_joints_from_900_and_no_joint_limit_end():
    cfg = task_registry.get_env_cfg("go2_sata_robot")
    joints, asset = cfg.domain_rand.joint_dynamics, cfg.asset
    assert asset.mechanical_stops_from_steps == 600 * 24
    assert joints.ramp_start_steps == cfg.latency.ramp_start_steps + cfg.latency.ramp_steps == 900 * 24
    assert joints.ramp_start_steps + joints.ramp_steps == 1200 * 24
    assert asset.termination_margin is None


def test_a_joint_far_past_the_trained_range_ends_no_episode_of_go2_sata_robot():
    env = robot_env("growth.fixed_G=1.0", "domain_rand.joint_dynamics.randomize=false", *LAST_STAGE, num_envs=2)
    thigh_held_past_the_trained_range(env, 1.0)
    env.check_termination()
    assert not env.termination_flags["joint_limit"].any()


def test_nominal_evaluation_keeps_the_mjcfs_joints():
    from legged_gym.evaluation.conditions import NOMINAL
    env = robot_env(*NOMINAL)
    assert np.allclose(env.sim.batch.expand("dof_damping")[:, env.sim.dof_adr], 0.01)


def test_a_nominal_share_of_the_resets_keeps_the_mjcfs_joints_the_rest_are_drawn():
    env = robot_env("growth.fixed_G=1.0", *LAST_STAGE, "domain_rand.joint_dynamics.nominal_share=0.3", num_envs=2000)
    nominal = torch.from_numpy(env.sim.nominal_joint_dynamics()).float()
    kept = (env.joint_dynamics == nominal).all(1)
    assert kept.float().mean().item() == pytest.approx(0.3, abs=0.04)
    assert (env.joint_dynamics[~kept, 1] != nominal[1]).all()  # the others' friction loss is drawn
    assert np.allclose(env.sim.batch.expand("dof_damping")[kept.numpy()][:, env.sim.dof_adr], 0.01)


def test_bad_joint_model_ranges_are_a_config_error():
    with pytest.raises(ConfigError, match="domain_rand.joint_dynamics"):
        robot_env("domain_rand.joint_dynamics.damping_range=[1.0,0.5]")
    with pytest.raises(ConfigError, match="log_damping"):
        robot_env("domain_rand.joint_dynamics.damping_range=[0,2]", *LAST_STAGE)
    with pytest.raises(ConfigError, match="nominal_share"):
        robot_env("domain_rand.joint_dynamics.nominal_share=1.5", *LAST_STAGE)


def test_go2_sata_robot_draws_the_damping_log_uniformly_and_the_rest_uniformly():
    env = robot_env(*LAST_STAGE)
    jd = env.cfg.domain_rand.joint_dynamics
    damping, friction = env._joint_draw(jd, 20000)[:, :2].T
    assert damping.min() >= 0.01 and damping.max() <= 2.5
    assert damping.median().item() == pytest.approx((0.01 * 2.5) ** 0.5, rel=0.05)  # the geometric mean
    assert (damping < 0.1).float().mean().item() == pytest.approx(np.log(10) / np.log(250), abs=0.02)
    assert friction.median().item() == pytest.approx(0.15, abs=0.01)
    jd.log_damping = False
    assert env._joint_draw(jd, 20000)[:, 0].median().item() == pytest.approx((0.01 + 2.5) / 2, rel=0.05)


def thigh_held_past_the_trained_range(env, by: float) -> None:
    env.sim.qpos[:, 7 + FRONT_THIGH] = 1.5 + by
    env._refresh_state()
    env.step_dt = env.cfg.sim.dt * env.hold_substeps


def test_the_termination_margin_past_the_trained_range_shrinks_to_its_value_as_g_grows():
    env = robot_env("growth.fixed_G=0.5", "domain_rand.joint_dynamics.randomize=false", *LAST_STAGE, *TERMINATION,
                    num_envs=2)
    thigh_held_past_the_trained_range(env, 0.3)  # inside the G = 0.5 margin (0.6 rad)
    env.check_termination()
    assert not env.termination_flags["joint_limit"].any()
    env.cfg.growth.fixed_G = 1.0  # margin 0.15 rad
    env.check_termination()
    assert env.termination_flags["joint_limit"].all()


def test_a_joint_past_the_trained_range_ends_no_episode_before_the_terminations_stage():
    env = robot_env("growth.fixed_G=1.0", "domain_rand.joint_dynamics.randomize=false", *TERMINATION,
                    "asset.termination_from_steps=5", num_envs=2)
    thigh_held_past_the_trained_range(env, 0.5)  # past the full-capacity margin (0.15 rad)
    env.policy_step = 4
    env.check_termination()
    assert not env.termination_flags["joint_limit"].any()
    env.policy_step = 5
    env.check_termination()
    assert env.termination_flags["joint_limit"].all()


def test_a_negative_stage_step_is_a_config_error():
    with pytest.raises(ConfigError, match="asset.termination_from_steps count policy steps"):
        robot_env("asset.termination_from_steps=-1")


def test_a_robot_profile_gives_every_robot_its_fitted_joints_by_joint_type(known_robot_file):
    env = robot_env("domain_rand.joint_dynamics.randomize=false",
                    f"domain_rand.joint_dynamics.profile={known_robot_file}", num_envs=3)
    dof, batch = env.sim.dof_adr, env.sim.batch
    by_type = {"hip": 0, "thigh": 1, "calf": 2}
    expected = np.array([by_type[name.split("_")[1]] + 1 for name in env.joint_names], dtype=float)  # 1, 2, 3
    env.reset_idx(torch.arange(3))  # resets keep them
    np.testing.assert_allclose(batch.expand("dof_damping")[:, dof], np.tile(0.1 * expected, (3, 1)))
    np.testing.assert_allclose(batch.expand("dof_frictionloss")[:, dof], np.tile(0.05 * expected, (3, 1)))
    np.testing.assert_allclose(batch.expand("dof_armature")[:, dof], np.tile(0.01 * expected, (3, 1)))
    np.testing.assert_allclose(batch.expand("actuator_gear")[:, :, 0], np.tile(0.7 + 0.1 * expected, (3, 1)))


def test_a_robot_profile_centres_the_joint_draw_on_its_values(known_robot_file):
    env = robot_env(f"domain_rand.joint_dynamics.profile={known_robot_file}", *LAST_STAGE,
                    "growth.fixed_G=1.0", num_envs=64)
    env.reset_idx(torch.arange(64))
    damping = env.sim.batch.expand("dof_damping")[:, env.sim.dof_adr]
    by_type = np.array([{"hip": 0.1, "thigh": 0.2, "calf": 0.3}[name.split("_")[1]] for name in env.joint_names])
    factors = damping / by_type  # one factor per robot, alike on its joints
    np.testing.assert_allclose(factors, np.repeat(factors[:, :1], 12, axis=1), rtol=1e-5)
    assert 0.8 <= factors.min() < 0.9 and 1.1 < factors.max() <= 1.2
    privileged = env.get_observations()["critic"][:, -4:]  # the factors across the spread, 0 to 1
    assert 0 <= privileged.min() < 0.25 and 0.75 < privileged.max() <= 1
    with pytest.raises(ConfigError, match="profile_spread"):
        robot_env(f"domain_rand.joint_dynamics.profile={known_robot_file}", "domain_rand.joint_dynamics.profile_spread=1")
