"""The evaluation protocol's per-command figures."""

import numpy as np
import pytest
import torch

from legged_gym.evaluation.protocol import (COMMANDS, intervals, pooled_over_seeds, protocol_overrides, report,
                                            rollout, seed_spread, spawn_tiles, summary)
from legged_gym.metrics.intervals import half_width_95


def zero_policy(obs):
    return torch.zeros(obs["policy"].shape[0], 12)


def test_the_protocol_counts_the_robots_the_joint_limit_termination_reset(make_env):
    counts = [2] * len(COMMANDS)
    kept = rollout(make_env("env.episode_length_s=1000", num_envs=sum(counts)), zero_policy, counts, 0.5)
    ended = rollout(make_env("env.episode_length_s=1000", "asset.termination_margin=-1", num_envs=sum(counts)),
                    zero_policy, counts, 0.5)
    assert (np.concatenate(kept["limit_ended"]) == 0).all()
    assert (np.concatenate(ended["limit_ended"]) == 1).all()
    header, first = report({"flat": ended, "rough": kept}).splitlines()[:2]
    assert header.split()[-2:] == ["limit", "ends"] and first.split()[-1] == "1.000"


def test_the_protocols_rough_ground_is_the_same_for_every_seed_and_each_block_of_robots_covers_it(make_env):
    one, two = (make_env(*protocol_overrides("heightfield"), f"env.seed={seed}", num_envs=128) for seed in (1, 2))
    assert torch.equal(one.terrain.heights, two.terrain.heights)
    assert not torch.equal(one.env_origins, two.env_origins)  # where on its tile a robot starts: the seed's
    assert (spawn_tiles(one) == np.arange(128) % 64).all()


def fake_run(scale, robots=4):
    """Per-robot figures: command i's robots all at scale * i, rough ground twice flat and with twice the robots
    of the fast commands; one cell a command."""
    def terrain(factor, counts):
        per_command = [np.full(n, factor * scale * i) for i, n in enumerate(counts)]
        return {**{key: per_command for key in ("err", "fall", "stand", "torque")},
                "limit_ended": [np.full(n, factor - 1.0) for n in counts], "cell": [np.zeros(n, int) for n in counts]}
    counts = [robots] * len(COMMANDS)
    return {"flat": terrain(1, counts), "rough": terrain(2, [2 * n if 1 <= i <= 3 else n for i, n in enumerate(counts)])}


def test_figures_pooled_over_seeds_are_the_mean_of_each_seeds_figures():
    runs = [fake_run(1.0), fake_run(2.0), fake_run(6.0)]
    pooled = pooled_over_seeds(runs)
    assert [len(e) for e in pooled["rough"]["err"]] == [12, 24, 24, 24, 12, 12, 12, 12]
    for key, value in summary(pooled).items():
        assert value == pytest.approx(np.mean([summary(run)[key] for run in runs]))
    line = seed_spread([1, 2, 3], runs)
    assert line.startswith("over seeds 1,2,3: flat_vx_err=")
    low, high = summary(runs[0])["rough_vx_err"], summary(runs[2])["rough_vx_err"]
    assert f"rough_vx_err={low:.3f}-{high:.3f}" in line


def test_the_interval_counts_only_the_spread_within_the_cells_the_protocol_sets():
    run = fake_run(1.0, robots=500)
    assert intervals(run)["rough_vx_err"] == 0.0  # every robot of a command alike: nothing left to chance
    noise = np.random.default_rng(0)
    run["rough"]["err"] = [e + noise.normal(0.0, 0.1, len(e)) for e in run["rough"]["err"]]
    # the commands' differences are set, not drawn: each command's mean varies by 0.1 / sqrt(its robots)
    within = 1.96 * 0.1 * np.sqrt(1 / 500 + 3 / 1000) / 4
    assert intervals(run)["rough_vx_err"] == pytest.approx(within, rel=0.1)
    assert half_width_95(np.concatenate(run["rough"]["err"][:4])) > 5 * within


def test_the_interval_of_a_mean_is_its_standard_error_times_1_96():
    samples = np.random.default_rng(1).normal(0.0, 2.0, 40000)
    assert half_width_95(samples) == pytest.approx(1.96 * 2.0 / 200, rel=0.02)
    assert np.isnan(half_width_95(samples, np.arange(len(samples))))  # one robot a stratum: no spread to see


def test_the_report_prints_the_intervals_above_the_machine_readable_line():
    run = fake_run(1.0)
    *_, ci, last = report(run).splitlines()  # 32 robots on flat, 44 on rough
    assert last.startswith("eval: flat_vx_err=") and ci.startswith("ci95: flat_vx_err=0.000")
    assert ci.endswith("(+- over 76 robots)")
