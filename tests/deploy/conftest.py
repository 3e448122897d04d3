"""The robot side's fixtures: unitree_sdk2 and DDS on the loopback interface, skipped with a reason where absent;
a robot profile of known values."""

import subprocess
import sys

import pytest

from legged_gym.deploy.profile import FORMAT_VERSION, KIND
from legged_gym.utils.errors import ConfigError


@pytest.fixture(scope="module")
def sdk():
    from legged_gym.deploy.unitree import import_sdk
    try:
        return import_sdk()
    except ConfigError as err:
        pytest.skip(str(err).split(". Install")[0])


@pytest.fixture(scope="module")
def dds(sdk):
    probe = subprocess.run([sys.executable, "-c", "from legged_gym.deploy.unitree import import_sdk; "
                            "import_sdk().channel.ChannelFactoryInitialize(0, 'lo')"],
                           capture_output=True, text=True, timeout=60)
    if probe.returncode != 0:
        pytest.skip(f"DDS cannot start on lo: {(probe.stderr.strip().splitlines() or ['?'])[-1]}")


@pytest.fixture
def known_robot() -> dict:
    """A robot profile whose joint types differ, so that a value put on the wrong joint shows: damping 0.1 / 0.2 /
    0.3, friction loss 0.05 / 0.10 / 0.15, armature 0.01 / 0.02 / 0.03, strength 0.8 / 0.9 / 1.0 (hip, thigh,
    calf); 15 ms of latency."""
    def estimate(value):
        return {"value": value, "interval95": 0.01, "unit": "x", "identified": True, "at_bound": False}
    joints = {kind: {"damping": estimate(0.1 * i), "friction_loss": estimate(0.05 * i), "armature": estimate(0.01 * i),
                     "motor_strength": estimate(0.7 + 0.1 * i)} for i, kind in enumerate(("hip", "thigh", "calf"), 1)}
    return {"kind": KIND, "format_version": FORMAT_VERSION, "robot": "go2", "grouping": "joint_type",
            "joint_groups": {}, "joints": joints, "latency": estimate(15.0), "fit": {}, "log": {}}
