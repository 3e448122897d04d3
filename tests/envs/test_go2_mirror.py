"""The Go2 tasks' left-right mirror: its maps, twice the identity, and the simulator's own symmetry."""

import numpy as np
import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.envs.go2.observations import MIRRORS, TERMS
from legged_gym.robots import go2

FLAT = ["terrain.mesh_type=plane", "sim.threads=1"]
# a world with nothing drawn per robot, so that a robot and its mirror differ by their state alone
SYMMETRIC_WORLD = [*FLAT, "noise.add_noise=false", "domain_rand.added_mass_range=[0,0]",
                   "domain_rand.com_offset_x=[0,0]", "domain_rand.com_offset_y=[0,0]",
                   "domain_rand.com_offset_z=[0,0]", "domain_rand.link_mass_range=[0,0]",
                   "domain_rand.friction_range=[1,1]", "domain_rand.push_robots=false",
                   "domain_rand.action_loss_prob=0", "domain_rand.obs_loss_prob=0", "growth.fixed_G=1.0"]
# the largest |difference| between a mirrored robot's observation and the mirror of the robot's over 25 policy
# steps measured 2e-4 (go2_sata) and 6e-4 (go2_position) in the critic's scaled units: MuJoCo's own arithmetic
MIRROR_TOLERANCE = 2e-3


def test_every_observation_term_states_a_known_mirror():
    assert {t.mirror for t in TERMS.values()} <= set(MIRRORS)


def test_the_joint_mirror_swaps_the_legs_and_negates_the_hips():
    names = ["FL_hip_joint", "FL_thigh_joint", "FR_hip_joint", "FR_thigh_joint"]
    assert go2.mirror_joints(names) == ([2, 3, 0, 1], [-1.0, 1.0, -1.0, 1.0])


@pytest.mark.parametrize("task", ["go2_sata", "go2_sata_robot", "go2_sata_robot_sent", "go2_position"])
def test_mirroring_every_group_twice_is_the_identity(task):
    env = task_registry.make_env(task, overrides=["env.num_envs=4", *FLAT])
    obs = env.get_observations().apply(torch.randn_like)  # every entry distinct, so that a dropped one shows
    for group in obs.keys():
        assert not torch.equal(env.mirror(group, obs[group]), obs[group])
        assert torch.equal(env.mirror(group, env.mirror(group, obs[group])), obs[group])
    actions = torch.randn(4, env.num_actions)
    assert torch.equal(env.mirror("actions", env.mirror("actions", actions)), actions)


def test_the_command_mirrors_to_the_same_speed_the_other_way():
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=1", *FLAT])
    policy = torch.zeros(1, env.num_obs)
    policy[0, env.obs_slices["cmd"]] = torch.tensor([1.0, 2.0, 3.0])
    mirrored = env.mirror("policy", policy)[0, env.obs_slices["cmd"]]
    assert mirrored.tolist() == [1.0, -2.0, -3.0]


def _mirror_state(qpos, qvel, index, sign):
    """The free joint's state (world position, quaternion w x y z; world linear, body angular velocity) and the
    joints' mirrored in the world's x-z plane."""
    qm, vm = qpos.copy(), qvel.copy()
    qm[1] = -qpos[1]
    qm[3:7] = qpos[3], -qpos[4], qpos[5], -qpos[6]
    vm[0:3] = qvel[0], -qvel[1], qvel[2]
    vm[3:6] = -qvel[3], qvel[4], -qvel[5]
    qm[7:], vm[6:] = sign * qpos[7:][index], sign * qvel[6:][index]
    return qm, vm


@pytest.mark.parametrize("task", ["go2_sata", "go2_position"])
def test_a_mirrored_robot_stepped_with_the_mirrored_actions_stays_the_mirror(task):
    env = task_registry.make_env(task, overrides=["env.num_envs=2", *SYMMETRIC_WORLD])
    index, sign = map(np.array, go2.mirror_joints(env.joint_names))
    rng = np.random.default_rng(0)
    qpos, qvel = env.sim.qpos[0].copy(), rng.normal(0.0, 0.3, env.sim.qvel.shape[1])
    qpos[2], qpos[7:] = 0.35, env.stand_dof_pos.numpy()  # dropped from above, so that the feet strike the ground
    env.sim.reset(np.array([0, 1]), np.stack([qpos, _mirror_state(qpos, qvel, index, sign)[0]]),
                  np.stack([qvel, _mirror_state(qpos, qvel, index, sign)[1]]))
    env.actuator.zeta[1] = env.actuator.zeta[0][index]
    env.commands[1] = env.commands[0] * torch.tensor(MIRRORS["command"])
    gen = torch.Generator().manual_seed(0)
    for _ in range(25):
        a = 0.5 * torch.randn(1, env.num_actions, generator=gen)
        critic = env.step(torch.cat([a, env.mirror("actions", a)]))[0]["critic"]
        assert not env.reset_buf.any()
        assert (critic[1] - env.mirror("critic", critic[0])).abs().max() < MIRROR_TOLERANCE
    assert (critic[0] - critic[1]).abs().max() > 0.1  # the two robots are not simply alike
