"""The evaluation protocol's per-command figures."""

import torch

from legged_gym.evaluation.protocol import COMMANDS, report, rollout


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
