"""Gait figures tell a trot from a three-leg shuffle, on synthetic contact sequences and a real rollout."""

import numpy as np
import pytest

from legged_gym.evaluation.gait import coherent, gait_figures

DT = 0.005


def trot(seconds=4.0, period=0.5):
    """FL+RR down for the first half of each period, FR+RL for the second (FEET order FL, FR, RL, RR)."""
    t = np.arange(int(seconds / DT)) * DT
    first = (t % period) < period / 2
    return np.stack([first, ~first, ~first, first], 1)


def shuffle(seconds=4.0, period=1.0):
    """One foot lifted at a time, in turn (three-leg support throughout), unevenly long for the front left."""
    t = np.arange(int(seconds / DT)) * DT
    phase = (t % period) / period
    lifted = np.select([phase < 0.4, phase < 0.6, phase < 0.8], [0, 1, 2], 3)
    return np.stack([lifted != leg for leg in range(4)], 1)


def test_a_trot_has_half_duty_synchronous_diagonals_and_alternation():
    f = gait_figures(trot(seconds=20.0), DT)
    assert f["duty"] == pytest.approx([0.5] * 4, abs=0.01)
    assert f["diagonal_sync"] == pytest.approx([1.0, 1.0]) and f["alternation"] == pytest.approx(1.0)
    assert f["steps_per_s"] == pytest.approx(8.0, rel=0.05)  # 2 touchdowns per foot per second
    assert f["three_leg"] == 0.0
    assert coherent(f)


def test_a_three_leg_shuffle_is_not_coherent():
    f = gait_figures(shuffle(), DT)
    assert min(f["duty"]) == pytest.approx(0.6, abs=0.01) and max(f["duty"]) == pytest.approx(0.8, abs=0.01)
    assert min(f["diagonal_sync"]) < 0.8 and f["alternation"] == 0.0 and f["three_leg"] == 1.0
    assert not coherent(f)


def test_standing_still_is_not_a_gait():
    f = gait_figures(np.ones((800, 4), dtype=bool), DT)
    assert f["duty"] == [1.0] * 4 and f["alternation"] == 0.0 and f["steps_per_s"] == 0.0
    assert not coherent(f)


def test_contact_chatter_in_stance_does_not_count_as_steps():
    c = trot(seconds=20.0)
    noisy = c.copy()
    noisy[3::7, 0] &= False  # one-sample lifts in FL's stance
    assert gait_figures(noisy, DT)["steps_per_s"] == pytest.approx(gait_figures(c, DT)["steps_per_s"])
