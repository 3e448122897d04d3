"""benchmark.py: the physics line and the learner line, on a tiny batch."""

import re

from legged_gym.scripts import benchmark

TINY = ["--task", "go2_sata", "--num_envs", "16", "--sim_threads", "1", "--set", "terrain.mesh_type=plane"]
NUMBER = r"[0-9.]+"


def test_physics_line_compares_the_env_with_raw_batch_steps(capsys):
    assert benchmark.main([*TINY, "--steps", "10"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert re.fullmatch(rf"benchmark: raw_physics_steps_per_s={NUMBER} env_physics_steps_per_s={NUMBER} "
                        rf"ratio={NUMBER} threads=1 num_envs=16", last)


def test_learner_line_has_every_figure_and_floors_below_the_measured_times(capsys):
    argv = [*TINY, "--learner", "--iterations", "1", "--set", "train.runner.torch_compile_mode=null",
            "--set", "train.runner.num_steps_per_env=4"]
    assert benchmark.main(argv) == 0
    info, last = capsys.readouterr().out.strip().splitlines()[-2:]
    match = re.search(rf"replay_match=({NUMBER}) elementwise_floor_s={NUMBER} ", info)
    assert match and float(match.group(1)) >= 0.5, info  # the replay is the rollout's physics, resets aside
    keys = ["collection_s", "physics_floor_s", "collection_ratio", "update_s", "gemm_floor_s", "update_ratio",
            "iteration_s"]
    pattern = "learner: " + " ".join(f"{k}=({NUMBER})" for k in keys) + r" threads=(\d+) num_envs=16"
    match = re.fullmatch(pattern, last)
    assert match, last
    f = dict(zip(keys, map(float, match.groups())))
    assert 0 < f["physics_floor_s"] and 0 < f["gemm_floor_s"] < f["update_s"]
    assert abs(f["iteration_s"] - f["collection_s"] - f["update_s"]) < 2e-3


def test_bad_override_is_a_clear_error(capsys):
    assert benchmark.main([*TINY, "--learner", "--set", "train.algorithm.no_such_field=1"]) == 2
    assert "error:" in capsys.readouterr().err
