"""Every reward term of go2_sata against hand-computed values, at G = 0, 1/e and 1, in both forms."""

import math

import pytest
import torch

E = 1 / math.e


def phi(x):
    return math.exp(-4 * abs(x))


@pytest.fixture(params=[0.0, E, 1.0], ids=["G0", "G1e", "G1"])
def env_at(request, make_env):
    G = request.param
    return G, lambda form="paper": make_env(f"growth.fixed_G={G}", f"rewards.form={form}", num_envs=2)


def set_velocity(env, v, w):
    env.base_lin_vel = torch.tensor([v, v])
    env.base_ang_vel = torch.tensor([w, w])
    env.commands = torch.tensor([[1.0, 0.2, -0.5]] * 2)


def test_tracking_terms_paper_form(env_at):
    G, make = env_at
    env = make()
    set_velocity(env, [0.3, -0.1, 0.05], [0.0, 0.0, 0.5])
    expected_x = phi(0.3 - 0.5) * (1 - G) + phi(0.3 - 1.0) * (1 + G)
    assert env._reward_tracking_x() == pytest.approx(torch.full((2,), expected_x))
    assert env._reward_tracking_y() == pytest.approx(torch.full((2,), phi(-0.1 - 0.2) * G))
    assert env._reward_tracking_yaw() == pytest.approx(torch.full((2,), phi(0.5 + 0.5) * G))


def test_tracking_x_release_form(env_at):
    G, make = env_at
    env = make("release")
    set_velocity(env, [0.3, 0.0, 0.0], [0.0, 0.0, 0.0])
    expected = phi(0.3 - 0.5 * max(1 - 2 * G, 0) - 1.0 * min(2 * G, 1))
    assert env._reward_tracking_x() == pytest.approx(torch.full((2,), expected))


@pytest.mark.parametrize("form", ["paper", "release"])
def test_base_height_term(env_at, form):
    G, make = env_at
    env = make(form)
    env.base_height = torch.tensor([0.2, 0.4])
    gx = torch.tensor([-0.3, 0.1])
    env.projected_gravity = torch.stack([gx, torch.zeros(2), -torch.ones(2)], 1)
    c = 0.2 * (1.5 - 2 * G)
    floor = -min(0.0, c) if form == "paper" else min(0.0, -c)
    expected = [min(h, 0.3) * (1 + G) - max(g, floor) for h, g in ((0.2, -0.3), (0.4, 0.1))]
    assert env._reward_base_height() == pytest.approx(torch.tensor(expected))


def test_penalty_terms(env_at):
    G, make = env_at
    env = make()
    env.projected_gravity = torch.tensor([[0.0, -0.3, -0.95]] * 2)
    env.base_lin_vel = torch.tensor([[0.0, 0.0, 0.4]] * 2)
    assert env._reward_roll() == pytest.approx(torch.full((2,), 0.3))
    assert env._reward_vertical_vel() == pytest.approx(torch.full((2,), 0.16))
    lo, hi = env.soft_dof_limits.unbind(1)
    q = (lo + hi) / 2
    q[0], q[1] = lo[0] - 0.1, hi[1] + 0.2
    env.dof_pos = q.expand(2, 12).clone()
    assert env._reward_joint_limits() == pytest.approx(torch.full((2,), 0.3), abs=1e-5)
    env.actuator.zeta = torch.full((2, 12), 0.5)
    env.actions = torch.full((2, 12), -0.4)
    assert env._reward_fatigue() == pytest.approx(torch.full((2,), 12 * 0.5 * 0.4 * 5.0))
    env.last_dof_vel = torch.zeros(2, 12)
    env.dof_vel = torch.full((2, 12), 0.1)
    env.step_dt = 0.01
    assert env._reward_joint_acc() == pytest.approx(torch.full((2,), 12 * 10.0**2))


def test_soft_limits_are_90_percent_of_the_range(make_env):
    env = make_env(num_envs=1)
    lo, hi = env.dof_limits.unbind(1)
    slo, shi = env.soft_dof_limits.unbind(1)
    assert (shi - slo) == pytest.approx(0.9 * (hi - lo))
    assert env.dof_limits[1].tolist() == pytest.approx([0.0, 1.5])  # FL thigh, SATA's restricted range
    assert env.dof_limits[7].tolist() == pytest.approx([0.0, 2.0])  # RL thigh


def test_weights_are_scaled_by_dt_and_summed(make_env):
    env = make_env(num_envs=2)
    assert env.reward_scales["tracking_x"] == pytest.approx(10 * 0.005)
    assert env.reward_scales["joint_acc"] == pytest.approx(-1e-6 * 0.005)
    terms = {name: fn(env) for name, fn in env.reward_functions.items()}
    env.compute_reward()
    total = sum(terms[n] * env.reward_scales[n] for n in terms)
    assert env.rew_buf == pytest.approx(total)
    for name in terms:  # each weighted term of the step is kept, for a breakdown of the total
        assert env.reward_terms[name] == pytest.approx(terms[name] * env.reward_scales[name])


def test_zero_weight_disables_a_term(make_env):
    env = make_env("rewards.scales.roll=0", num_envs=1)
    assert "roll" not in env.reward_functions and len(env.reward_functions) == 8
