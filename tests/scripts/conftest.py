import pytest

from legged_gym.scripts import train


def tiny_run(root, task: str):
    assert train.main(["--task", task, "--log_root", str(root), "--num_envs", "16", "--sim_threads", "1",
                       "--max_iterations", "2", "--set", "terrain.mesh_type=plane",
                       "--set", "train.runner.torch_compile_mode=null"]) == 0
    return root


@pytest.fixture(scope="session")
def log_root(tmp_path_factory):
    """A logs/ root holding one go2_sata run trained for two iterations (flat, 16 envs)."""
    return tiny_run(tmp_path_factory.mktemp("logs"), "go2_sata")


@pytest.fixture(scope="session")
def position_log_root(tmp_path_factory):
    """A logs/ root holding one go2_position run trained for two iterations (flat, 16 envs)."""
    return tiny_run(tmp_path_factory.mktemp("position_logs"), "go2_position")


@pytest.fixture(scope="session")
def sent_log_root(tmp_path_factory):
    """A logs/ root holding one go2_sata_robot_sent run trained for two iterations (flat, 16 envs)."""
    return tiny_run(tmp_path_factory.mktemp("sent_logs"), "go2_sata_robot_sent")
