"""The robot side's actuators, built from deploy.json alone, command what the env's motors apply."""

from collections import deque

import numpy as np
import pytest
import torch

from legged_gym.actuators import BiomechanicalActuator, BiomechanicalActuatorCfg
from legged_gym.deploy.actuators import MotorCommand, make_actuator

BOUND = torch.tensor([23.7, 23.7, 35.55] * 4)


@pytest.mark.parametrize("hill_on_motor", [False, True])
def test_the_motor_commands_of_a_deploy_actuator_give_the_envs_torques_under_latency(hill_on_motor):
    delay = 3
    env_side = BiomechanicalActuator(BiomechanicalActuatorCfg(hill_on_motor=hill_on_motor), 1, BOUND, dt=0.005,
                                     default_dof_pos=torch.zeros(12), max_delay=delay)
    env_side.delay.reset(torch.arange(1), torch.tensor([delay]))
    env_side.set_torque_limit(20.0)
    spec = {"actuator": env_side.deploy_spec(20.0), "control": {"sim_dt": 0.005}}
    assert spec["actuator"]["hill_on_motor"] is hill_on_motor
    robot_side, bound = make_actuator(spec), BOUND.double().numpy()
    in_flight = deque([MotorCommand(np.zeros(12), np.zeros(12))] * delay)
    rng = np.random.default_rng(0)
    for _ in range(8):
        action, qdot = rng.normal(size=12) * 3, rng.normal(size=12) * 10
        applied = env_side.compute(torch.tensor(action[None], dtype=torch.float32), torch.zeros(1, 12),
                                   torch.tensor(qdot[None], dtype=torch.float32))[0].double().numpy()
        in_flight.append(robot_side.step(action, np.zeros(12), qdot))
        np.testing.assert_allclose(in_flight.popleft().torque(qdot, bound), applied, atol=1e-4)
        np.testing.assert_allclose(robot_side.tau, env_side.tau[0].double().numpy(), atol=1e-4)


def test_a_capped_command_scales_the_hill_damping_with_its_torque():
    command = MotorCommand(np.array([10.0, -4.0, 0.0]), np.array([0.5, 0.2, 0.0]))
    capped = command.capped(np.array([5.0, -4.0, 0.0]))
    np.testing.assert_allclose(capped.kd, [0.25, 0.2, 0.0])
    assert not command.capped(np.zeros(3)).kd.any()  # a soft start at 0: no torque and no damping
