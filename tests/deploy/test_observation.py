"""The observation and history that deploy.json describes, built from the JSON alone, equal the env's."""

import json

import numpy as np
import pytest
import torch

from legged_gym.deploy.observation import ActuatorState, ObservationBuilder, RobotState
from legged_gym.deploy.spec import check_format
from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError
from legged_gym.deploy.export import write_deployment


def recorded_state(env, i: int) -> tuple[RobotState, ActuatorState]:
    """Env i's state as a robot's sensors and its own actuator would give it."""
    n = lambda t: t[i].double().numpy()  # noqa: E731
    return (RobotState(quat=n(env.base_quat), gyro=n(env.base_ang_vel), acc=n(env.imu_acc), q=n(env.dof_pos),
                       qdot=n(env.dof_vel)),
            ActuatorState(tau=n(env.actuator.tau), zeta=n(env.actuator.zeta), action=n(env.actions),
                          sent=n(env.actuator.sent(frames).flatten(1)) if (frames := env._sent_frames()) else None))


@pytest.mark.parametrize("task", ["go2_sata", "go2_position", "go2_sata_robot", "go2_sata_robot_sent"])
def test_observation_and_history_from_deploy_json_match_the_env(task, tmp_path):
    env = task_registry.make_env(task, overrides=["env.num_envs=2", "terrain.mesh_type=plane", "sim.threads=1",
                                                  "noise.add_noise=false", "domain_rand.obs_loss_prob=0.0"])
    write_deployment(env, tmp_path)
    builder = ObservationBuilder(json.loads((tmp_path / "deploy.json").read_text()))
    gen = torch.Generator().manual_seed(0)
    obs = env.get_observations()
    for step in range(6):
        state, own = recorded_state(env, 0)
        built, history = builder(state, own, env.commands[0].double().numpy())
        np.testing.assert_allclose(built, obs["policy"][0, 3:].numpy(), atol=1e-5, err_msg=f"step {step}")
        np.testing.assert_allclose(history, obs["estimator_history"][0].numpy(), atol=1e-5, err_msg=f"step {step}")
        obs = env.step(torch.randn(2, env.num_actions, generator=gen) * 3)[0]
    assert not env.fresh[0]


def test_history_keeps_the_newest_frame_last_and_starts_filled_with_the_first(tmp_path):
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=1", "terrain.mesh_type=plane"])
    write_deployment(env, tmp_path)
    spec = json.loads((tmp_path / "deploy.json").read_text())
    builder = ObservationBuilder(spec)
    zeros, ones = np.zeros(12), np.ones(12)
    own = ActuatorState(zeros, zeros, zeros, None)
    level = np.array([1.0, 0, 0, 0])
    _, first = builder(RobotState(level, np.zeros(3), np.zeros(3), zeros, zeros), own, np.zeros(3))
    _, second = builder(RobotState(level, np.zeros(3), np.zeros(3), zeros, ones), own, np.zeros(3))
    frames = second.reshape(spec["history"]["length"], -1)
    assert np.all(first.reshape(frames.shape) == first[:frames.shape[1]])  # every frame a copy of the first
    assert frames[-1, 12:24] == pytest.approx(ones * spec["history"]["frame"][1]["scale"])
    assert np.all(frames[:-1, 12:24] == 0.0)


def test_an_old_deploy_json_names_the_fix():
    with pytest.raises(ConfigError, match="Export the policy again with play.py"):
        check_format({"task": "go2_sata"}, "deploy.json")
