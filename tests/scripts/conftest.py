import pytest

from legged_gym.scripts import train


@pytest.fixture(scope="session")
def log_root(tmp_path_factory):
    """A logs/ root holding one go2_sata run trained for two iterations (flat, 16 envs)."""
    root = tmp_path_factory.mktemp("logs")
    assert train.main(["--task", "go2_sata", "--log_root", str(root), "--num_envs", "16", "--sim_threads", "1",
                       "--max_iterations", "2", "--set", "terrain.mesh_type=plane",
                       "--set", "train.runner.torch_compile_mode=null"]) == 0
    return root
