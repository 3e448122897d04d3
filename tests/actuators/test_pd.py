"""The PD actuator: joint-position targets about the default pose, damping, the motor bound."""

import pytest
import torch

from legged_gym.actuators import PDActuator, PDActuatorCfg, make_actuator
from legged_gym.utils.errors import ConfigError

BOUND = torch.tensor([23.7, 23.7, 35.55] * 4)
DEFAULT = torch.tensor([0.1, 0.8, -1.5] * 4)


def make():
    return PDActuator(PDActuatorCfg(), 2, BOUND, dt=0.005, default_dof_pos=DEFAULT)


def test_torque_is_kp_times_target_error_minus_kd_times_velocity():
    act = make()
    a = torch.full((2, 12), 0.4)  # target: default + 0.25 x 0.4 = default + 0.1 rad
    q = DEFAULT.expand(2, 12) + torch.tensor([[0.0], [0.05]])
    qdot = torch.tensor([[0.0] * 12, [1.0] * 12])
    tau = act.compute(a, q, qdot)
    assert torch.allclose(tau[0], torch.full((12,), 20.0 * 0.1), atol=1e-5)
    assert torch.allclose(tau[1], torch.full((12,), 20.0 * 0.05 - 0.5 * 1.0), atol=1e-5)
    assert torch.equal(act.tau, tau)


def test_zero_action_holds_the_default_pose():
    act = make()
    tau = act.compute(torch.zeros(2, 12), DEFAULT.expand(2, 12), torch.zeros(2, 12))
    assert torch.equal(tau, torch.zeros(2, 12))


def test_torque_is_clipped_to_the_motor_bound_and_ignores_the_growth_limit():
    act = make()
    act.set_torque_limit(7.0)
    act.lose_actions(torch.ones(2, dtype=torch.bool))
    tau = act.compute(torch.full((2, 12), 100.0), DEFAULT.expand(2, 12), torch.zeros(2, 12))
    assert torch.equal(tau, BOUND.expand(2, 12))  # 20 x 25 rad far above every bound


def test_no_fatigue_state_and_reset_clears_the_torque():
    act = make()
    act.compute(torch.ones(2, 12), DEFAULT.expand(2, 12), torch.zeros(2, 12))
    act.reset(torch.tensor([1]), torch.ones(1, 12))
    assert torch.equal(act.zeta, torch.zeros(2, 12))
    assert torch.equal(act.tau[1], torch.zeros(12)) and act.tau[0].abs().sum() > 0


def test_the_configs_class_name_picks_the_actuator():
    from legged_gym.actuators import BiomechanicalActuator, BiomechanicalActuatorCfg
    assert isinstance(make_actuator(PDActuatorCfg(), 2, BOUND, 0.005, DEFAULT), PDActuator)
    assert isinstance(make_actuator(BiomechanicalActuatorCfg(), 2, BOUND, 0.005, DEFAULT), BiomechanicalActuator)
    with pytest.raises(ConfigError, match="'Muscle' is not one of BiomechanicalActuator, PDActuator"):
        make_actuator(PDActuatorCfg(class_name="Muscle"), 2, BOUND, 0.005, DEFAULT)
