"""retain_freed_memory: glibc's thresholds are raised where glibc exists."""

import platform

from legged_gym.utils.memory import retain_freed_memory


def test_thresholds_are_set_on_glibc():
    applied = retain_freed_memory()
    assert applied == (platform.libc_ver()[0] == "glibc")
