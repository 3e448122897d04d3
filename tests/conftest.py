import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering for the video tests; read at mujoco import

import pytest

from legged_gym.deploy.profile import FORMAT_VERSION, KIND, write_profile
from legged_gym.envs import task_registry


@pytest.fixture
def make_env():
    """Build go2_sata with `key=value` overrides; flat ground and few envs unless overridden."""
    def make(*overrides, num_envs=8):
        base = [f"env.num_envs={num_envs}", "terrain.mesh_type=plane", "sim.threads=1"]
        return task_registry.make_env("go2_sata", overrides=[*base, *overrides])
    return make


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


@pytest.fixture
def known_robot_file(known_robot, tmp_path):
    """`known_robot` written as identify_go2.py writes a profile."""
    return write_profile(tmp_path / "known_robot.json", known_robot)
