import math

import torch

from legged_gym.actuators import BiomechanicalActuator, BiomechanicalActuatorCfg

BOUND = torch.tensor([23.7, 23.7, 35.55] * 4)
Q = torch.zeros(2, 12)  # joint positions: the biomechanical model does not read them


def make(**switches):
    return BiomechanicalActuator(BiomechanicalActuatorCfg(**switches), 2, BOUND, dt=0.005, default_dof_pos=Q[0])


def compute(act, a, qdot, tau_limit, lost=(False, False)):
    """One substep at the growth schedule's `tau_limit`, with the actions of `lost` robots lost."""
    act.set_torque_limit(tau_limit)
    act.lose_actions(torch.tensor(lost))
    return act.compute(a, Q, qdot)


def test_activation_is_tanh_of_scaled_action_then_smoothed():
    act = make(hill=False)
    a = torch.full((2, 12), 1.5)
    tau = compute(act, a, torch.zeros(2, 12), 10.0)
    alpha = 0.6 * math.tanh(1.5 * 5.0 / 10.0)  # gamma * alpha_cur + (1 - gamma) * 0
    assert torch.allclose(act.alpha, torch.full((2, 12), alpha))
    assert torch.allclose(tau, torch.full((2, 12), 10.0 * alpha))
    compute(act, a, torch.zeros(2, 12), 10.0)
    second = 0.6 * math.tanh(0.75) + 0.4 * alpha
    assert torch.allclose(act.alpha, torch.full((2, 12), second))


def test_hill_force_velocity_scales_with_joint_velocity_against_activation():
    act = make(smoothing=False)
    a = torch.full((2, 12), 1.0)
    qdot = torch.tensor([[10.0] * 12, [-10.0] * 12])
    tau = compute(act, a, qdot, 20.0)
    alpha = math.tanh(5.0 / 20.0)
    qlim = torch.tensor([30.1, 30.1, 20.07] * 4)
    expected = 20.0 * alpha * (1 - torch.sign(torch.tensor(alpha)) * qdot / qlim)
    assert torch.allclose(tau, expected)
    assert (tau[1] > 20.0 * alpha).all()  # moving against the activation: factor above 1


def test_motor_bound_clips_torque():
    act = make(activation=False, smoothing=False)
    tau = compute(act, torch.full((2, 12), 100.0), torch.full((2, 12), -15.0), 23.5)
    assert torch.allclose(tau, BOUND.expand(2, 12))


def test_fatigue_accumulates_abs_torque_and_decays():
    act = make(smoothing=False, hill=False)
    a = torch.full((2, 12), -2.0)
    tau = compute(act, a, torch.zeros(2, 12), 23.5)
    zeta1 = (0.0 + tau.abs() * 0.005) * 0.9
    assert torch.allclose(act.zeta, zeta1)
    tau = compute(act, a, torch.zeros(2, 12), 23.5)
    assert torch.allclose(act.zeta, (zeta1 + tau.abs() * 0.005) * 0.9)


def test_ablation_switches_give_linear_torque_and_no_fatigue():
    act = make(activation=False, smoothing=False, hill=False, fatigue=False)
    a = torch.full((2, 12), 0.5)
    tau = compute(act, a, torch.full((2, 12), 5.0), 10.0)
    assert torch.allclose(act.alpha, torch.full((2, 12), 0.5 * 5.0 / 10.0))
    assert torch.allclose(tau, torch.full((2, 12), 2.5))  # tau = a * kappa
    assert (act.zeta == 0).all()


def test_lost_action_keeps_previous_activation():
    act = make()
    compute(act, torch.ones(2, 12), torch.zeros(2, 12), 10.0)
    before = act.alpha.clone()
    compute(act, -torch.ones(2, 12), torch.zeros(2, 12), 10.0, lost=(True, False))
    assert torch.equal(act.alpha[0], before[0])
    assert (act.alpha[1] < before[1]).all()


def test_reset_clears_selected_envs_and_sets_initial_fatigue():
    act = make()
    compute(act, torch.ones(2, 12), torch.zeros(2, 12), 10.0)
    act.reset(torch.tensor([1]), torch.full((1, 12), 0.1))
    assert (act.alpha[1] == 0).all() and (act.alpha[0] != 0).all()
    assert torch.allclose(act.zeta[1], torch.full((12,), 0.1))


def late(hill_on_motor: bool, delay: int):
    act = BiomechanicalActuator(BiomechanicalActuatorCfg(hill_on_motor=hill_on_motor), 2, BOUND, dt=0.005,
                                default_dof_pos=Q[0], max_delay=2)
    act.delay.reset(torch.arange(2), torch.tensor([delay, delay]))
    return act


def test_on_the_motor_a_late_torque_request_meets_the_joint_velocity_of_the_moment_it_arrives():
    act, qlim = late(True, 2), torch.tensor([30.1, 30.1, 20.07] * 4)
    gen = torch.Generator().manual_seed(0)
    requests, out = [], []
    for _ in range(5):
        qdot = torch.randn(2, 12, generator=gen) * 10
        tau = compute(act, torch.randn(2, 12, generator=gen) * 3, qdot, 20.0)
        requests.append(20.0 * act.alpha)
        out.append((tau, qdot))
    for t, (tau, qdot) in enumerate(out):
        r = requests[t - 2] if t >= 2 else torch.zeros(2, 12)
        assert torch.allclose(tau, torch.clamp(r * (1 - torch.sign(r) * qdot / qlim), -BOUND, BOUND))
    # the observed torque is the controller's own, with the velocity it read
    assert torch.allclose(act.tau, torch.clamp(requests[-1] * (1 - torch.sign(requests[-1]) * out[-1][1] / qlim),
                                               -BOUND, BOUND))


def test_without_latency_the_hill_stage_on_the_motor_gives_the_same_torque_bit_for_bit():
    on, off = late(True, 0), late(False, 0)
    gen = torch.Generator().manual_seed(1)
    for _ in range(4):
        a, qdot = torch.randn(2, 12, generator=gen) * 3, torch.randn(2, 12, generator=gen) * 10
        assert torch.equal(compute(on, a, qdot, 20.0), compute(off, a, qdot, 20.0))
        assert torch.equal(on.zeta, off.zeta)
