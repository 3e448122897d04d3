"""The entropy bonus' schedules: x (1 - G) with the growth decay; 0 from a policy step on (go2_sata_robot's)."""

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from legged_gym.envs import task_registry
from legged_gym.scripts import train

TINY = ["--num_envs", "16", "--sim_threads", "1", "--set", "terrain.mesh_type=plane", "--set",
        "train.runner.torch_compile_mode=null", "--max_iterations", "2"]


def _logged(run_root, task, tag):
    (run,) = (run_root / task).iterdir()
    events = EventAccumulator(str(run))
    events.Reload()
    return [e.value for e in events.Scalars(tag)]


def test_the_growth_decay_scales_the_entropy_bonus_by_one_minus_g(tmp_path):
    argv = ["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", *TINY,
            "--set", "train.algorithm.entropy_decay=growth"]
    assert train.main(argv) == 0
    coef, growth = (_logged(tmp_path, "go2_sata", tag) for tag in ("Loss/entropy_coef", "Growth/G"))
    assert len(coef) == 2 and coef == pytest.approx([0.01 * (1 - g) for g in growth], rel=0.05)
    assert coef[1] < coef[0] < 0.01


def test_the_entropy_bonus_is_off_from_its_policy_step_and_not_before(tmp_path):
    # 24 policy steps an iteration: the first update (step 24) keeps the bonus, the second (step 48) has none
    argv = ["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", *TINY,
            "--set", "train.algorithm.entropy_off_from_steps=48"]
    assert train.main(argv) == 0
    assert _logged(tmp_path, "go2_sata", "Loss/entropy_coef") == pytest.approx([0.01, 0.0])


def test_go2_sata_robot_keeps_the_papers_bonus_until_its_last_300_iterations():
    algorithm = task_registry.get_train_cfg("go2_sata_robot").algorithm
    assert (algorithm.entropy_coef, algorithm.entropy_decay, algorithm.entropy_off_from_steps) == (0.01, "none", 28800)
    assert task_registry.get_train_cfg("go2_sata").algorithm.entropy_off_from_steps is None  # the paper's PPO


@pytest.mark.parametrize("setting, message", [
    ("entropy_decay=sometimes", "train.algorithm.entropy_decay must be one of ('none', 'growth')"),
    ("entropy_off_from_steps=-1", "train.algorithm.entropy_off_from_steps counts policy steps and must be >= 0"),
])
def test_a_bad_entropy_schedule_is_a_clear_error(tmp_path, capsys, setting, message):
    argv = ["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", *TINY,
            "--set", f"train.algorithm.{setting}"]
    assert train.main(argv) == 2
    assert message in capsys.readouterr().err
