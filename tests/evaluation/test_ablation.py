"""The ablation's per-speed figures from a walk's records: reward, tracking, falls and gait."""

import numpy as np
import pytest

from legged_gym.evaluation.ablation import per_speed

DT = 0.005


def record(robots=2, seconds=4.0):
    """Two speeds: robots at 0.5 m/s trot and track it; robots at 1.5 m/s fell and shuffled at 1 m/s."""
    t = np.arange(int(seconds / DT)) * DT
    first = (t % 0.5) < 0.25
    trot = np.stack([first, ~first, ~first, first], 1)
    contacts = np.concatenate([np.repeat(trot[:, None], robots, 1), np.ones((len(t), robots, 4), bool)], 1)
    vx = np.concatenate([np.full((len(t), robots), 0.5), np.full((len(t), robots), 1.0)], 1)
    terms = {"tracking_x": np.array([12.0, 14.0, 2.0, 4.0]), "fatigue": np.array([-2.0, -2.0, -1.0, -1.0])}
    return {"reward": np.array([10.0, 12.0, 1.0, 3.0]), "terms": terms, "vx": vx, "contacts": contacts, "dt": DT,
            "fallen": np.array([False, False, True, True]), "command": np.repeat([0.5, 1.5], robots)}


def test_per_speed_figures_separate_a_trot_from_robots_that_fell():
    trotting, fell = per_speed(record(), [0.5, 1.5], robots=2)
    assert trotting["reward"] == pytest.approx(11.0) and trotting["reward_std"] == pytest.approx(1.0)
    assert trotting["terms"] == pytest.approx({"tracking_x": 13.0, "fatigue": -2.0})
    assert fell["terms"] == pytest.approx({"tracking_x": 3.0, "fatigue": -1.0})
    assert trotting["vx_err"] == pytest.approx(0.0) and trotting["fall"] == 0.0
    assert trotting["coherent"] == 1.0 and trotting["gait"]["duty"] == pytest.approx([0.5] * 4, abs=0.01)
    assert fell["vx_err"] == pytest.approx(0.5) and fell["fall"] == 1.0
    assert fell["gait"] is None and fell["coherent"] == 0.0  # no robot left to have a gait
