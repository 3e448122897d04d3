"""The evaluation protocol's per-command figures."""

import numpy as np
import pytest
import torch

from legged_gym.evaluation.protocol import COMMANDS, mean_over_seeds, report, rollout, seed_spread, summary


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


def fake_run(scale):
    figures = {key: scale * np.arange(len(COMMANDS), dtype=float) for key in ("err", "fall", "stand", "torque")}
    return {"flat": {**figures, "limit_ended": np.zeros(len(COMMANDS))},
            "rough": {key: 2 * value for key, value in figures.items()} | {"limit_ended": np.ones(len(COMMANDS))}}


def test_figures_averaged_over_seeds_are_the_mean_of_each_seeds_figures():
    runs = [fake_run(1.0), fake_run(2.0), fake_run(6.0)]
    mean = mean_over_seeds(runs)
    assert np.allclose(mean["rough"]["err"], 6 * np.arange(len(COMMANDS)))
    for key, value in summary(mean).items():
        assert value == pytest.approx(np.mean([summary(run)[key] for run in runs]))
    line = seed_spread([1, 2, 3], runs)
    assert line.startswith("over seeds 1,2,3: flat_vx_err=")
    low, high = summary(runs[0])["rough_vx_err"], summary(runs[2])["rough_vx_err"]
    assert f"rough_vx_err={low:.3f}-{high:.3f}" in line
