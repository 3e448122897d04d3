"""Per-simulation randomization through expand, and the point-mass inertia update."""

import numpy as np
import pytest

from legged_gym.sim.batch_sim import inertia_with_point_mass


def test_point_mass_moves_com_and_gains_parallel_axis_inertia():
    mass, com = np.array([2.0]), np.zeros((1, 3))
    inertia, iquat = np.array([[0.1, 0.2, 0.3]]), np.array([[1.0, 0, 0, 0]])
    total, new_com, principal, quat = inertia_with_point_mass(mass, com, inertia, iquat, np.array([1.0]),
                                                              np.array([[0.3, 0.0, 0.0]]))
    assert total == pytest.approx([3.0])
    assert new_com[0] == pytest.approx([0.1, 0.0, 0.0])
    # about the new CoM: the body is 0.1 m and the point 0.2 m away along x
    shift = 2.0 * 0.1**2 + 1.0 * 0.2**2
    assert sorted(principal[0]) == pytest.approx(sorted([0.1, 0.2 + shift, 0.3 + shift]))
    assert np.linalg.norm(quat[0]) == pytest.approx(1.0)


def test_removing_mass_keeps_inertia_positive():
    total, _, principal, _ = inertia_with_point_mass(
        np.array([6.921]), np.zeros((1, 3)), np.array([[0.025, 0.098, 0.107]]), np.array([[1.0, 0, 0, 0]]),
        np.array([-1.0]), np.array([[0.2, 0.1, 0.1]]))
    assert total == pytest.approx([5.921]) and (principal > 0).all()


def test_env_randomizes_masses_and_friction_per_simulation(make_env):
    env = make_env(num_envs=64)
    mass = env.sim.batch.expanded("body_mass")
    base = env.sim.model.body("base").id
    added = mass[:, base] - env.sim.model.body_mass[base]
    assert added.min() >= -1.0 - 1e-9 and added.max() <= 5.0 + 1e-9 and added.std() > 1.0
    assert np.allclose(added, env.added_mass)
    calf = env.sim.model.body("FL_calf").id
    link = mass[:, calf] - env.sim.model.body_mass[calf]
    assert link.min() >= -1 / 16 - 1e-9 and link.max() <= 5 / 16 + 1e-9
    friction = env.sim.batch.expanded("pair_friction")[:, :, 0]
    assert np.allclose(friction, env.friction[:, None]) and 0.5 <= friction.min() and friction.max() <= 1.25
    com = env.sim.batch.expanded("body_ipos")[:, base]
    assert com.std(0).min() > 0.001  # CoM moved differently in each simulation
