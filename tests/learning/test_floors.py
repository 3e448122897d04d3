"""The collection's physics floor replays the rollout's own physics, and leaves the env as it was."""

import numpy as np
import torch

from legged_gym.envs import task_registry
from legged_gym.learning.floors import RolloutPhysics


def rollout(env, steps=6):
    actions = torch.full((env.num_envs, env.num_actions), 0.5)
    for _ in range(steps):
        env.step(actions)


def test_the_replay_ends_where_the_rollout_did_unless_a_robot_was_reset():
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=4", "sim.threads=1", "terrain.mesh_type=plane"])
    physics = RolloutPhysics(env.sim)
    rollout(env)
    physics.end_rollout()
    before = env.sim.batch.state.copy()
    seconds, same = physics.replay()
    assert seconds > 0 and same == 1.0 and len(physics.last[1]) >= 6
    np.testing.assert_array_equal(env.sim.batch.state, before)  # the env goes on from where it was

    physics = RolloutPhysics(env.sim)
    rollout(env, 3)
    env.reset_idx(torch.tensor([0]))
    rollout(env, 3)
    physics.end_rollout()
    assert physics.replay()[1] == 0.75  # robot 0's replay went on without its reset
