"""The safety layer's soft start and triggers, on recorded readings (no DDS)."""

import numpy as np
import pytest

from legged_gym.deploy.observation import RobotState
from legged_gym.deploy.safety import LoopTiming, SafetyCfg, SafetyLayer
from legged_gym.utils.errors import ConfigError

SPEC = {"joint_names": ["FL_calf_joint", "FL_thigh_joint"], "joint_limits": [[-2.72, -0.84], [0.0, 1.5]],
        "mechanical_joint_limits": [[-2.72, -0.84], [-1.57, 3.49]], "actuator": {"torque_bound": [35.55, 23.7]}}
LEVEL = np.array([1.0, 0.0, 0.0, 0.0])


def reading(q=(-1.5, 0.8), quat=LEVEL) -> RobotState:
    return RobotState(quat=np.asarray(quat), gyro=np.zeros(3), acc=np.zeros(3), q=np.asarray(q), qdot=np.zeros(2))


def test_soft_start_ramps_the_torque_cap_over_its_first_second():
    safety = SafetyLayer(SafetyCfg(), SPEC)
    big = np.array([100.0, -100.0])
    assert safety.cap(big, 0.0) == pytest.approx([0.0, 0.0])
    assert safety.cap(big, 0.5) == pytest.approx([35.55 / 2, -23.7 / 2])
    assert safety.cap(big, 3.0) == pytest.approx([35.55, -23.7])


def test_all_well_keeps_torque_mode():
    assert SafetyLayer(SafetyCfg(), SPEC).check(reading(), age_s=0.004, t=1.0) is None


@pytest.mark.parametrize("kwargs, words", [
    ({"age_s": 0.025}, "stale lowstate (25 ms old"),
    ({"state": reading(q=(-0.5, 0.8))}, "joint FL_calf_joint at -0.50 rad, past its mechanical range"),
    ({"state": reading(q=(-1.5, 3.9))}, "joint FL_thigh_joint at 3.90 rad, past its mechanical range"),
    ({"state": reading(quat=(np.cos(np.radians(35)), np.sin(np.radians(35)), 0.0, 0.0))}, "base tilted 70 deg"),
])
def test_each_trigger_latches_damping_mode_with_its_reason(kwargs, words):
    safety = SafetyLayer(SafetyCfg(), SPEC)
    args = {"state": reading(), "age_s": 0.004, "t": 2.0} | kwargs
    assert words in safety.check(**args)
    assert words in safety.check(reading(), 0.004, 3.0) and safety.tripped_at == 2.0  # latched


def test_a_joint_a_little_past_its_mechanical_stop_is_tolerated():
    # a stop yields under load: Unitree's simulator let a calf 0.24 rad past it
    assert SafetyLayer(SafetyCfg(mechanical_margin=0.3), SPEC).check(reading(q=(-0.62, 1.0)), 0.0, 1.0) is None


def test_a_joint_past_its_trained_range_warns_once_and_keeps_torque_mode():
    safety = SafetyLayer(SafetyCfg(joint_margin=0.2), SPEC)
    assert safety.check(reading(q=(-1.5, 1.6)), 0.0, 1.0) is None and not safety.warnings  # inside the margin
    assert safety.check(reading(q=(-1.5, 1.75)), 0.0, 1.5) is None  # the stand-up swings a thigh to 1.70-1.73 rad
    assert safety.check(reading(q=(-1.5, 1.9)), 0.0, 2.0) is None
    assert safety.warnings == [(1.5, "joint FL_thigh_joint at 1.75 rad, past its trained range [-0.20, 1.70] "
                                     "(margin included)")]


def test_an_export_without_mechanical_limits_is_refused_with_the_fix():
    old = {k: v for k, v in SPEC.items() if k != "mechanical_joint_limits"}
    with pytest.raises(ConfigError, match="export the policy again with play.py"):
        SafetyLayer(SafetyCfg(), old)


def test_loop_timing_reports_late_ticks():
    timing = LoopTiming(0.005)
    for start in (0.0, 0.005, 0.010, 0.030):
        timing.record(start, start + 0.001)
    report = timing.summary()
    assert "4 ticks at 200 Hz" in report and "1 ticks over 1.5x the period" in report and "max 20.00 ms" in report
