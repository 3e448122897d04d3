import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering for the video tests; read at mujoco import

import pytest

from legged_gym.envs import task_registry


@pytest.fixture
def make_env():
    """Build go2_sata with `key=value` overrides; flat ground and few envs unless overridden."""
    def make(*overrides, num_envs=8):
        base = [f"env.num_envs={num_envs}", "terrain.mesh_type=plane", "sim.threads=1"]
        return task_registry.make_env("go2_sata", overrides=[*base, *overrides])
    return make
