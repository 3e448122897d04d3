"""The evaluation protocol's per-command figures."""

import numpy as np
import pytest
import torch

from legged_gym.evaluation.protocol import (COMMANDS, intervals, pooled_over_seeds, report, rollout, seed_spread,
                                            summary)
from legged_gym.metrics.intervals import half_width_95


def zero_policy(obs):
    return torch.zeros(obs["policy"].shape[0], 12)


def test_the_protocol_counts_the_robots_the_joint_limit_termination_reset(make_env):
    kept = rollout(make_env("env.episode_length_s=1000", num_envs=2 * len(COMMANDS)), zero_policy, 2, 0.5)
    ended = rollout(make_env("env.episode_length_s=1000", "asset.termination_margin=-1", num_envs=2 * len(COMMANDS)),
                    zero_policy, 2, 0.5)
    assert (kept["limit_ended"] == 0).all()
    assert (ended["limit_ended"] == 1).all()
    header, first = report({"flat": ended, "rough": kept}).splitlines()[:2]
    assert header.split()[-2:] == ["limit", "ends"] and first.split()[-1] == "1.000"


def fake_run(scale, robots=4):
    """Per-robot figures: command i's robots all at scale * i, rough ground twice flat; one cell a command."""
    per_command = scale * np.arange(len(COMMANDS), dtype=float)[:, None].repeat(robots, 1)
    figures = {key: per_command for key in ("err", "fall", "stand", "torque")}
    cell = np.arange(len(COMMANDS))[:, None].repeat(robots, 1)
    return {"flat": {**figures, "limit_ended": np.zeros_like(per_command), "cell": cell},
            "rough": {key: 2 * value for key, value in figures.items()} | {"limit_ended": np.ones_like(per_command),
                                                                           "cell": cell}}


def test_figures_pooled_over_seeds_are_the_mean_of_each_seeds_figures():
    runs = [fake_run(1.0), fake_run(2.0), fake_run(6.0)]
    pooled = pooled_over_seeds(runs)
    assert pooled["rough"]["err"].shape == (len(COMMANDS), 12)
    for key, value in summary(pooled).items():
        assert value == pytest.approx(np.mean([summary(run)[key] for run in runs]))
    line = seed_spread([1, 2, 3], runs)
    assert line.startswith("over seeds 1,2,3: flat_vx_err=")
    low, high = summary(runs[0])["rough_vx_err"], summary(runs[2])["rough_vx_err"]
    assert f"rough_vx_err={low:.3f}-{high:.3f}" in line


def test_the_interval_counts_only_the_spread_within_the_cells_the_protocol_sets():
    run = fake_run(1.0, robots=500)
    assert intervals(run)["rough_vx_err"] == 0.0  # every robot of a command alike: nothing left to chance
    run["rough"]["err"] = run["rough"]["err"] + np.random.default_rng(0).normal(0.0, 0.1, (len(COMMANDS), 500))
    within = 1.96 * 0.1 / np.sqrt(4 * 500)  # the commands' differences are set, not drawn
    assert intervals(run)["rough_vx_err"] == pytest.approx(within, rel=0.1)
    assert half_width_95(run["rough"]["err"][:4].ravel()) > 5 * within


def test_the_interval_of_a_mean_is_its_standard_error_times_1_96():
    samples = np.random.default_rng(1).normal(0.0, 2.0, 40000)
    assert half_width_95(samples) == pytest.approx(1.96 * 2.0 / 200, rel=0.02)
    assert np.isnan(half_width_95(samples, np.arange(len(samples))))  # one robot a stratum: no spread to see


def test_the_report_prints_the_intervals_above_the_machine_readable_line():
    run = fake_run(1.0)
    *_, ci, last = report(run).splitlines()  # 2 terrains x 8 commands x 4 robots
    assert last.startswith("eval: flat_vx_err=") and ci.startswith("ci95: flat_vx_err=0.000")
    assert ci.endswith("(+- over 64 robots)")
