"""The robot side's fixtures: unitree_sdk2 and DDS on the loopback interface, skipped with a reason where absent."""

import subprocess
import sys

import pytest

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
