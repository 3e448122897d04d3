"""The turning stage: the paper's weights and commands until its step, from it pure turns, its tracking weights and
its cap on the turn rate of walking commands, on resume too; ramps; evaluation in the last stage."""

import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError

DT = 0.005  # rewards.dt


def short_lin_commands(env) -> float:
    """The share of fresh commands whose linear part is under 0.25 m/s but not zero."""
    env._resample_commands(torch.arange(env.num_envs))
    norm = env.commands[:, :2].norm(dim=1)
    return ((norm > 0) & (norm < 0.25)).float().mean().item()


def pure_turn_yaw_weights(env) -> tuple[set, set]:
    """The tracking-yaw weights (x dt) of fresh pure turns and of fresh commands with a linear part."""
    env._resample_commands(torch.arange(env.num_envs))
    scale = torch.as_tensor(env._reward_scale("tracking_yaw")).expand(env.num_envs)
    pure = (env.commands[:, :2] == 0).all(1)
    return {round(x / DT, 6) for x in scale[pure].tolist()}, {round(x / DT, 6) for x in scale[~pure].tolist()}


def test_the_turning_stage_pays_its_yaw_weights_from_its_step_and_a_resume_keeps_them(make_env):
    stage = ("turning.from_steps=3", "turning.walking_tracking_yaw=10", "growth.fixed_G=1.0")
    env = make_env(*stage, num_envs=256)
    assert pure_turn_yaw_weights(env) == (set(), {5.0}) and short_lin_commands(env) > 0.02
    for _ in range(2):
        env.step(torch.zeros(env.num_envs, env.num_actions))
    assert pure_turn_yaw_weights(env) == (set(), {5.0})  # step 2 of 3
    env.step(torch.zeros(env.num_envs, env.num_actions))
    assert pure_turn_yaw_weights(env) == ({25.0}, {10.0}) and short_lin_commands(env) == 0.0
    resumed = make_env(*stage, num_envs=256)
    resumed.load_state_dict(env.state_dict())
    assert pure_turn_yaw_weights(resumed) == ({25.0}, {10.0}) and short_lin_commands(resumed) == 0.0


def test_the_turning_stage_doubles_the_linear_tracking_weights_and_quadruples_the_soft_limit_penalty_from_its_step(
        make_env):
    def linear_weights(env):
        return tuple(round(env._reward_scale(name) / DT, 6) for name in ("tracking_x", "tracking_y", "joint_limits"))

    stage = ("turning.from_steps=2", "growth.fixed_G=1.0")
    env = make_env(*stage, num_envs=4)
    env.step(torch.zeros(env.num_envs, env.num_actions))
    assert linear_weights(env) == (10.0, 5.0, -5.0)  # the paper's, before the stage
    env.step(torch.zeros(env.num_envs, env.num_actions))
    assert linear_weights(env) == (20.0, 10.0, -20.0)
    resumed = make_env(*stage, num_envs=4)  # and a resume keeps them
    resumed.load_state_dict(env.state_dict())
    assert linear_weights(resumed) == (20.0, 10.0, -20.0)


def centripetal(env):
    """|yaw rate| x |(vx, vy)| of fresh commands, and the speeds."""
    env._resample_commands(torch.arange(env.num_envs))
    speed = env.commands[:, :2].norm(dim=1)
    return env.commands[:, 2].abs() * speed, speed


def test_the_turning_stage_caps_the_turn_rate_of_fast_commands_and_spreads_it_under_the_cap(make_env):
    env = make_env("turning.from_steps=1", "turning.max_turn_accel=0.8", "growth.fixed_G=1.0", num_envs=2048)
    accel, _ = centripetal(env)
    assert accel.max() > 1.5  # the paper's draw before the stage: up to 1.5 m/s x 1.5 rad/s
    env.step(torch.zeros(env.num_envs, env.num_actions))
    accel, speed = centripetal(env)
    assert accel.max() <= 0.8 + 1e-5
    fast = speed > 1.0
    assert (accel[fast] > 0.7).any() and (accel[fast] < 0.1).any()  # uniform under the cap, not piled on it
    slow = (speed > 0) & (speed < 0.4)
    assert env.commands[slow, 2].abs().max() > 1.4  # slow commands keep the whole yaw range


def test_the_turning_stage_makes_its_share_of_commands_pure_turns(make_env):
    env = make_env("turning.from_steps=1", "turning.pure_turn_share=0.5", "growth.fixed_G=1.0", num_envs=512)
    env._resample_commands(torch.arange(env.num_envs))
    assert (env.commands[:, :2] == 0).all(1).float().mean().item() < 0.2  # before the stage: the norm rule only
    env.step(torch.zeros(env.num_envs, env.num_actions))
    env._resample_commands(torch.arange(env.num_envs))
    assert 0.45 < (env.commands[:, :2] == 0).all(1).float().mean().item() < 0.65  # half, and those under 0.25 m/s


def test_a_checkpoint_from_before_the_stages_resumes_at_its_latency_step(make_env):
    env = make_env("turning.from_steps=3", num_envs=2)
    env.load_state_dict({"growth": env.growth.state_dict(), "latency_step": 5})
    assert env.policy_step == 5 and env.pure_turn_yaw_scale == pytest.approx(25 * DT)


def test_go2_sata_robot_turns_from_iteration_600_and_its_latency_ramps_in_to_900():
    cfg = task_registry.get_env_cfg("go2_sata_robot")
    assert cfg.turning.from_steps == 600 * 24 and cfg.rewards.scales.tracking_yaw == 5.0
    assert cfg.commands.min_lin_vel_norm == 0.0 and cfg.latency.ramp_start_steps == 600 * 24
    assert cfg.latency.ramp_start_steps + cfg.latency.ramp_steps == 900 * 24


def test_a_ramp_is_nothing_before_its_start_and_all_from_its_end():
    from legged_gym.schedules import ramp_fraction
    assert [ramp_fraction(step, 4, 8) for step in (0, 4, 8, 12, 20)] == [0.0, 0.0, 0.5, 1.0, 1.0]
    assert ramp_fraction(4, 4, 0) == 1.0 and ramp_fraction(3, 4, 0) == 0.0


def test_a_negative_turn_acceleration_cap_is_a_clear_error(make_env):
    with pytest.raises(ConfigError, match="cannot be negative"):
        make_env("turning.max_turn_accel=-1")


def test_a_turning_stage_without_a_yaw_reward_is_a_clear_error(make_env):
    with pytest.raises(ConfigError, match="tracking_yaw = 0"):
        make_env("turning.from_steps=3", "rewards.scales.tracking_yaw=0")


def test_evaluation_runs_go2_sata_robot_in_its_last_stage_with_its_whole_latency_range():
    from legged_gym.evaluation.policies import EnvSettings, deployment_overrides
    env_cfg, train_cfg = task_registry.get_env_cfg("go2_sata_robot"), task_registry.get_train_cfg("go2_sata_robot")
    deployment_overrides(EnvSettings(), env_cfg, train_cfg, [], trained_latency=True)
    assert env_cfg.rewards.scales.tracking_yaw == 25.0 and env_cfg.rewards.pure_turn_tracking_yaw == 25.0
    assert env_cfg.rewards.scales.tracking_x == 20.0 and env_cfg.rewards.scales.tracking_y == 10.0
    assert env_cfg.rewards.scales.joint_limits == -20.0
    assert env_cfg.commands.min_lin_vel_norm == 0.25 and env_cfg.commands.max_turn_accel == 1.0
    assert env_cfg.turning.from_steps == 0 and env_cfg.latency.ramp_start_steps == 0
    assert tuple(env_cfg.latency.substeps) == (0, 5) and env_cfg.latency.ramp_steps == 0
    joints = env_cfg.domain_rand.joint_dynamics
    assert joints.ramp_start_steps == joints.ramp_steps == 0
    assert env_cfg.asset.termination_from_steps == env_cfg.asset.mechanical_stops_from_steps == 0
