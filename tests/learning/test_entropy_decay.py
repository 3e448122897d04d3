"""go2_sata_robot's entropy bonus fades as the capacity grows: entropy_coef x (1 - G) at each update."""

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from legged_gym.envs import task_registry
from legged_gym.scripts import train

TINY = ["--num_envs", "16", "--sim_threads", "1", "--set", "terrain.mesh_type=plane", "--set",
        "train.runner.torch_compile_mode=null", "--max_iterations", "2"]


def test_the_robot_tasks_entropy_bonus_is_scaled_by_one_minus_g(tmp_path):
    assert train.main(["--task", "go2_sata_robot", "--log_root", str(tmp_path), "--headless", *TINY]) == 0
    (run,) = (tmp_path / "go2_sata_robot").iterdir()
    events = EventAccumulator(str(run))
    events.Reload()
    coef = [e.value for e in events.Scalars("Loss/entropy_coef")]
    growth = [e.value for e in events.Scalars("Growth/G")]
    assert len(coef) == 2 and coef == pytest.approx([0.01 * (1 - g) for g in growth], rel=0.05)
    assert coef[1] < coef[0] < 0.01


def test_an_unknown_entropy_decay_is_a_clear_error(tmp_path, capsys):
    assert task_registry.get_train_cfg("go2_sata_robot").algorithm.entropy_decay == "growth"
    assert task_registry.get_train_cfg("go2_sata").algorithm.entropy_decay == "none"  # the paper's PPO
    argv = ["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", *TINY,
            "--set", "train.algorithm.entropy_decay=sometimes"]
    assert train.main(argv) == 2
    assert "train.algorithm.entropy_decay must be one of ('none', 'growth')" in capsys.readouterr().err
