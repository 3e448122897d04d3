"""go2_position: legged_gym's rewards against hand-computed values, its observation, PD control, contacts."""

import math

import pytest
import torch

from legged_gym.envs import task_registry


def make(*overrides, num_envs=2):
    base = [f"env.num_envs={num_envs}", "terrain.mesh_type=plane", "sim.threads=1"]
    return task_registry.make_env("go2_position", overrides=[*base, *overrides])


@pytest.fixture(scope="module")
def env():
    return make()


def test_tracking_terms_are_gaussian_in_the_velocity_error(env):
    env.commands = torch.tensor([[1.0, 0.2, -0.5]] * 2)
    env.base_lin_vel = torch.tensor([[0.6, 0.0, 0.1], [1.0, 0.2, 0.0]])
    env.base_ang_vel = torch.tensor([[0.0, 0.0, 0.0], [0.3, 0.1, -0.5]])
    lin = math.exp(-(0.4**2 + 0.2**2) / 0.25)
    assert env._reward_tracking_lin_vel() == pytest.approx(torch.tensor([lin, 1.0]))
    assert env._reward_tracking_ang_vel() == pytest.approx(torch.tensor([math.exp(-0.25 / 0.25), 1.0]))
    assert env._reward_lin_vel_z() == pytest.approx(torch.tensor([0.01, 0.0]))
    assert env._reward_ang_vel_xy() == pytest.approx(torch.tensor([0.0, 0.1]))


def test_torque_acceleration_and_action_rate_penalties(env):
    env.actuator.tau = torch.tensor([[1.0] * 12, [0.0] * 12])
    assert env._reward_torques() == pytest.approx(torch.tensor([12.0, 0.0]))
    env.last_dof_vel, env.dof_vel = torch.zeros(2, 12), torch.full((2, 12), 0.2)
    env.step_dt = 0.02
    assert env._reward_dof_acc() == pytest.approx(torch.full((2,), 12 * 10.0**2))
    env.last_actions, env.actions = torch.zeros(2, 12), torch.tensor([[0.5] * 12, [0.0] * 12])
    assert env._reward_action_rate() == pytest.approx(torch.tensor([3.0, 0.0]))


def test_dof_pos_limits_counts_the_distance_beyond_the_soft_limits(env):
    lo, hi = env.soft_dof_limits[:, 0], env.soft_dof_limits[:, 1]
    env.dof_pos = torch.stack([(lo + hi) / 2, (lo + hi) / 2])
    env.dof_pos[1, 0], env.dof_pos[1, 2] = hi[0] + 0.1, lo[2] - 0.2
    assert env._reward_dof_pos_limits() == pytest.approx(torch.tensor([0.0, 0.3]))
    full = env.dof_limits[:, 1] - env.dof_limits[:, 0]
    assert torch.allclose(hi - lo, 0.9 * full)
    assert env.dof_limits[1].tolist() == pytest.approx([-1.5708, 3.4907])  # the MJCF's, not SATA's


def test_feet_air_time_pays_steps_longer_than_half_a_second_when_moving(env):
    env.last_contacts[:] = False
    env.feet_air_time = torch.tensor([[0.7, 0.3, 0.0, 0.0], [0.7, 0.0, 0.0, 0.0]])
    env.contact_forces = torch.zeros(2, env.sim.model.nbody, 3)
    env.contact_forces[:, env.feet[0], 2] = 50.0  # foot 0 lands; foot 1 of robot 0 lands too
    env.contact_forces[0, env.feet[1], 2] = 50.0
    env.step_dt = 0.02
    env.commands = torch.tensor([[1.0, 0.0, 0.0], [0.05, 0.0, 0.0]])  # robot 1 is told to stand
    env._track_feet()
    assert env._reward_feet_air_time() == pytest.approx(torch.tensor([(0.72 - 0.5) + (0.32 - 0.5), 0.0]))
    assert env.feet_air_time[0, :2].tolist() == [0.0, 0.0] and env.feet_air_time[0, 2] == pytest.approx(0.02)


def test_collision_counts_thigh_and_calf_contacts(env):
    names = [env.sim.model.body(i).name for i in env.penalized_bodies]
    assert sorted(names) == sorted(f"{leg}_{part}" for leg in ("FL", "FR", "RL", "RR") for part in ("thigh", "calf"))
    env.contact_forces = torch.zeros(2, env.sim.model.nbody, 3)
    env.contact_forces[0, env.penalized_bodies[:3], 0] = 1.0
    env.contact_forces[1, env.penalized_bodies[0], 0] = 0.05  # below legged_gym's 0.1 N
    assert env._reward_collision() == pytest.approx(torch.tensor([3.0, 0.0]))


def test_observation_is_legged_gyms_48_values_and_the_sum_is_clipped_at_zero():
    env = make("noise.add_noise=false")
    obs = env.get_observations()
    assert obs["policy"].shape == (2, 48) and obs["estimator_history"].shape == (2, 363)
    env.step(torch.full((2, 12), 0.3))
    policy = env.get_observations()["policy"]
    assert torch.allclose(policy[:, 36:], torch.full((2, 12), 0.3))  # the last action
    assert torch.allclose(policy[:, 9:12], env.commands * torch.tensor([2.0, 2.0, 0.25]))
    assert torch.allclose(policy[:, 12:24], env.dof_pos - env.default_dof_pos)
    assert (env.rew_buf >= 0).all()


def test_episodes_start_standing_and_each_policy_step_is_four_pd_substeps():
    env = make("domain_rand.push_robots=false")
    assert env.base_height.min() > 0.28
    assert torch.allclose(env.dof_pos, env.default_dof_pos, atol=0.05 * 1.5)  # joints = default x U(0.95, 1.05)
    calls = []
    compute = env.actuator.compute

    def recorded(action, q, qdot):
        tau = compute(action, q, qdot)
        calls.append((q.clone(), qdot.clone(), tau.clone()))
        return tau

    env.actuator.compute = recorded
    env.step(torch.full((2, 12), 0.2))
    assert len(calls) == 4 and env.step_dt == pytest.approx(0.02)
    target = env.default_dof_pos + 0.25 * 0.2
    bound = env.actuator.torque_bound
    for q, qdot, tau in calls:
        assert torch.allclose(tau, (20.0 * (target - q) - 0.5 * qdot).clamp(-bound, bound), atol=1e-5)


def test_base_contact_ends_the_episode():
    env = make()
    env.contact_forces = torch.zeros(2, env.sim.model.nbody, 3)
    env.contact_forces[1, env.termination_bodies[0], 2] = 20.0
    env.check_termination()
    assert env.termination_flags["base_contact"].tolist() == [False, True] and env.reset_buf[1]


def test_a_force_applied_to_the_base_is_not_a_contact():
    """A robustness push goes through xfrc_applied, which MuJoCo adds to cfrc_ext: it must not end the episode."""
    env = make()
    base = env.sim.model.body(env.cfg.asset.base_body).id
    env.sim.qpos[:, 2] += 1.0  # in the air: no contact at all
    env.sim.xfrc_applied[:, base, 1] = 300.0
    env.sim.step()
    env._refresh_state()
    assert abs(env.sim.cfrc_ext[0, base, 4] - 300.0) < 1e-6  # MuJoCo counts it as external
    assert env.contact_forces[:, base].abs().max() < 1e-4
    env.check_termination()
    assert not env.termination_flags["base_contact"].any()
