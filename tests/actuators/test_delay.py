"""Actuation latency: each robot's command reaches the motors exactly its own number of substeps late."""

import pytest
import torch

from legged_gym.actuators import Delay, ramped_upper


def test_each_robot_gets_its_value_its_own_delay_late_and_zeros_before():
    delay = Delay(num_envs=3, width=2, max_delay=3)
    delay.reset(torch.arange(3), torch.tensor([0, 1, 3]))
    out = [delay(torch.full((3, 2), float(t + 1))) for t in range(6)]
    for robot, d in enumerate([0, 1, 3]):
        got = [o[robot, 0].item() for o in out]
        assert got == [0.0] * d + [float(t + 1) for t in range(6 - d)], (robot, got)


def test_a_reset_robot_starts_with_nothing_in_flight_and_the_others_keep_theirs():
    delay = Delay(num_envs=2, width=1, max_delay=2)
    delay.reset(torch.arange(2), torch.tensor([2, 2]))
    for t in range(3):
        delay(torch.full((2, 1), float(t + 1)))
    delay.reset(torch.tensor([0]), torch.tensor([1]))
    out = delay(torch.full((2, 1), 9.0))
    assert out[:, 0].tolist() == [0.0, 2.0]
    assert delay(torch.full((2, 1), 10.0))[:, 0].tolist() == [9.0, 3.0]


def test_no_latency_passes_the_value_through_as_is():
    value = torch.randn(4, 12)
    assert Delay(4, 12, max_delay=0)(value) is value


def test_a_delay_beyond_the_buffer_is_refused():
    with pytest.raises(ValueError, match="0..2"):
        Delay(2, 1, max_delay=2).reset(torch.arange(2), torch.tensor([1, 3]))


def test_recent_gives_the_last_values_sent_newest_first_whatever_each_robots_delay():
    delay = Delay(num_envs=2, width=1, max_delay=1, keep=3)
    delay.reset(torch.arange(2), torch.tensor([0, 1]))
    for t in range(4):
        delay(torch.full((2, 1), float(t + 1)))
    assert delay.recent(3)[:, :, 0].tolist() == [[4.0, 3.0, 2.0], [4.0, 3.0, 2.0]]
    delay.reset(torch.tensor([1]), torch.tensor([1]))
    delay(torch.full((2, 1), 5.0))
    assert delay.recent(3)[:, :, 0].tolist() == [[5.0, 4.0, 3.0], [5.0, 0.0, 0.0]]


def test_keeping_values_does_not_delay_a_robot_without_latency():
    delay = Delay(num_envs=1, width=2, max_delay=0, keep=4)
    value = torch.randn(1, 2)
    assert torch.equal(delay(value), value)
    with pytest.raises(ValueError, match="keeps 4"):
        delay.recent(5)


def test_a_latency_ramp_raises_the_upper_end_in_equal_steps_and_then_holds_it():
    uppers = [ramped_upper(1, 5, ramp_steps=8, step=t) for t in range(11)]
    assert uppers == [1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 5]
    assert ramped_upper(0, 5, ramp_steps=0, step=0) == 5  # no ramp: the whole range at once
    late = [ramped_upper(1, 5, ramp_steps=8, step=t, start=3) for t in range(14)]
    assert late == [1, 1, 1, *uppers]  # a later start: the lower end until then, the same ramp after
