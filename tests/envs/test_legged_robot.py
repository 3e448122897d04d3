"""Step/reset plumbing, observations, terminations, determinism and failure handling of go2_sata."""

import gc
import weakref

import numpy as np
import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError

CLEAN = ["noise.add_noise=false", "domain_rand.obs_loss_prob=0", "domain_rand.action_loss_prob=0"]


def test_observation_groups_and_shapes(make_env):
    env = make_env(num_envs=4)
    obs = env.get_observations()
    assert obs.batch_size == torch.Size([4])
    assert obs["policy"].shape == (4, 60)
    assert obs["critic"].shape == (4, 63)
    assert obs["estimator_history"].shape == (4, 11 * 33)
    assert obs["estimator_target"].shape == (4, 3)


def test_policy_observation_layout_and_scales(make_env):
    env = make_env(*CLEAN, num_envs=3)
    for _ in range(5):
        obs, *_ = env.step(torch.randn(3, 12))
    p = obs["policy"]
    assert torch.allclose(p[:, 0:3], env.base_lin_vel * 2.0)
    assert torch.allclose(p[:, 3:6], env.base_ang_vel * 0.25)
    assert torch.allclose(p[:, 6:9], env.projected_gravity)
    assert torch.allclose(p[:, 9:21], env.dof_pos - env.default_dof_pos)
    assert torch.allclose(p[:, 21:33], env.dof_vel * 0.05)
    assert torch.allclose(p[:, 33:36], env.commands * torch.tensor([2.0, 2.0, 0.25]))
    assert torch.allclose(p[:, 36:48], env.actuator.tau)
    assert torch.allclose(p[:, 48:60], env.actuator.zeta)
    assert torch.allclose(obs["estimator_target"], env.base_lin_vel)
    frame = obs["estimator_history"].view(3, 11, 33)[:, -1]
    assert torch.allclose(frame[:, :24], p[:, 9:33]) and torch.allclose(frame[:, 27:33], p[:, 3:9])


def test_noise_is_uniform_within_scaled_bounds(make_env):
    env = make_env("domain_rand.obs_loss_prob=0", num_envs=64)
    expected = {0: 1.5 * 0.1 * 2.0, 3: 1.5 * 0.2 * 0.25, 6: 1.5 * 0.2, 9: 1.5 * 0.01, 21: 1.5 * 1.5 * 0.05,
                33: 0.0, 36: 0.0, 48: 1.5 * 0.05}
    for start, bound in expected.items():
        assert env.noise_scale[start].item() == pytest.approx(bound)


def test_reset_pose_lies_flat_with_scaled_default_joints(make_env):
    env = make_env(num_envs=16)
    assert torch.allclose(env.base_pos[:, 2], torch.full((16,), env.spawn_height))
    ratio = env.dof_pos / env.default_dof_pos
    assert (ratio >= 0.95 - 1e-6).all() and (ratio <= 1.05 + 1e-6).all()
    assert env.default_dof_pos[:3].tolist() == pytest.approx([0.1, 1.45, -2.5])
    assert env.default_dof_pos[3] == pytest.approx(-0.1)  # FR hip mirrored
    assert (env.dof_vel == 0).all() and (env.actuator.alpha == 0).all()
    assert 0.10 <= env.spawn_height < 0.2


def test_standing_fraction_spawns_that_share_standing_above_the_ground(make_env):
    env = make_env("init_state.standing_fraction=0.5", num_envs=256)
    standing = env.base_pos[:, 2] > env.spawn_height + 0.05
    assert 0.35 < standing.float().mean() < 0.65
    assert torch.allclose(env.base_pos[standing, 2], torch.full((int(standing.sum()),), env.stand_height))
    ratio = env.dof_pos[standing] / env.stand_dof_pos
    assert (ratio >= 0.95 - 1e-6).all() and (ratio <= 1.05 + 1e-6).all()
    assert 0.3 < env.stand_height < 0.4  # feet on the ground, legs at thigh 0.8 / calf -1.5


def test_initial_fatigue_and_commands_follow_growth(make_env):
    env = make_env("growth.fixed_G=0.5", num_envs=256)
    assert env.actuator.zeta.max() <= 0.2 * 0.5 and env.actuator.zeta.max() > 0.05
    vx, vy, yaw = env.command_ranges()
    assert vx == pytest.approx((-0.5, 1.5)) and vy == pytest.approx((-0.25, 0.25)) and yaw == pytest.approx((-0.75, 0.75))
    assert (env.commands[:, 1].abs() <= 0.25).all() and (env.commands[:, 2].abs() <= 0.75).all()
    small = make_env("growth.fixed_G=0.1", num_envs=1).command_ranges()[0]
    assert small == pytest.approx((0.3, 0.7))


def test_small_linear_commands_become_exactly_zero_when_asked(make_env):
    paper = make_env("growth.fixed_G=1.0", num_envs=512).commands
    assert (paper[:, :2].norm(dim=1) > 0).all()
    env = make_env("growth.fixed_G=1.0", "commands.min_lin_vel_norm=0.2", num_envs=512)
    norm = env.commands[:, :2].norm(dim=1)
    zeroed = norm == 0
    assert 0.02 < zeroed.float().mean() < 0.15  # about pi 0.2^2 / (2 x 1), the share of the disc
    assert (norm[~zeroed] >= 0.2).all() and (env.commands[zeroed, 2] != 0).all()


def test_resetting_a_subset_leaves_the_others_untouched(make_env):
    env = make_env(num_envs=6)
    for _ in range(10):
        env.step(torch.randn(6, 12))
    qpos, zeta = env.sim.qpos.copy(), env.actuator.zeta.clone()
    env.reset_idx(torch.tensor([1, 4]))
    keep = [0, 2, 3, 5]
    assert np.array_equal(env.sim.qpos[keep], qpos[keep])
    assert torch.equal(env.actuator.zeta[keep], zeta[keep])
    assert env.sim.qpos[1, 2] == pytest.approx(env.spawn_height)
    assert (env.episode_length_buf[[1, 4]] == 0).all()


def test_same_seed_same_trajectory(make_env):
    actions = torch.randn(30, 4, 12, generator=torch.Generator().manual_seed(0))
    def rollout(seed):
        env = make_env(f"env.seed={seed}", num_envs=4)
        out = [env.step(a)[0]["policy"] for a in actions]
        return torch.stack(out)
    a, b, c = rollout(3), rollout(3), rollout(4)
    assert torch.equal(a, b)
    assert not torch.equal(a, c)


def test_an_env_is_freed_with_its_last_reference_not_at_the_next_garbage_collection(make_env):
    gc.disable()  # robustness --all builds envs by the hundred: a reference cycle kept their worlds to the OOM killer
    try:
        env = make_env(num_envs=2)
        env.step(torch.zeros(2, 12))
        freed = weakref.ref(env)
        del env
        assert freed() is None
    finally:
        gc.enable()


def test_flipped_robot_terminates_without_time_out(make_env):
    env = make_env(num_envs=2)
    env.sim.qpos[0, 3:7] = [0.0, 1.0, 0.0, 0.0]  # upside down
    env.sim.qpos[0, 2] = 0.4
    _, _, dones, extras = env.step(torch.zeros(2, 12))
    assert dones.tolist() == [True, False]
    assert not extras["time_outs"].any()
    assert extras["episode"]["termination_flipped"] == 1.0


def test_joint_beyond_limit_terminates_at_once_without_hold(make_env):
    env = make_env("asset.termination_hold_s=0", num_envs=2)
    env.sim.qpos[1, 7] = 1.0472 + 0.2  # FL hip well past SATA's limit
    _, _, dones, _ = env.step(torch.zeros(2, 12))
    assert dones.tolist() == [False, True]


def test_joint_held_beyond_limit_terminates_after_the_hold_but_an_impact_does_not(make_env):
    env = make_env("growth.fixed_G=1.0", "domain_rand.push_robots=false", num_envs=2)  # 200 Hz: dt 0.005
    hold_steps = round(env.cfg.asset.termination_hold_s / 0.005)
    env.sim.qpos[0, 7] = 1.0472 + 0.2  # an overshoot the limit then undoes
    for step in range(hold_steps + 5):
        env.sim.qpos[1, 7] = 1.0472 + 0.2  # forced through the limit on every step
        _, _, dones, _ = env.step(torch.zeros(2, 12))
        assert not dones[0]
        assert dones[1] == (step == hold_steps - 1)
        if dones[1]:
            break
    assert dones[1]


def test_time_out_is_reported_for_bootstrapping(make_env):
    env = make_env("env.episode_length_s=0.05", "growth.fixed_G=1.0", "domain_rand.push_robots=false", num_envs=2)
    assert env.max_episode_length == 10
    for _ in range(9):
        _, _, dones, extras = env.step(torch.zeros(2, 12))
        assert not dones.any()
    _, _, dones, extras = env.step(torch.zeros(2, 12))
    assert dones.all() and extras["time_outs"].all()


def test_pushes_kick_the_base_and_scale_with_growth(make_env):
    env = make_env("domain_rand.push_interval_s=0.01", "growth.fixed_G=1.0", num_envs=64)
    env.step(torch.zeros(64, 12))
    env.step(torch.zeros(64, 12))
    assert env.sim.qvel[:, 0:2].std() > 0.3
    calm = make_env("domain_rand.push_interval_s=0.01", "growth.fixed_G=0.0", num_envs=64)
    calm.step(torch.zeros(64, 12))
    calm.step(torch.zeros(64, 12))
    assert np.abs(calm.sim.qvel[:, 0:2]).max() < 0.3


def test_extras_log_growth_and_episode_terms(make_env):
    env = make_env("growth.fixed_G=1.0", num_envs=2)
    _, _, _, extras = env.step(torch.zeros(2, 12))
    log = extras["episode"]
    assert log["Growth/G"] == 1.0 and log["Growth/torque_limit"] == 23.5 and log["Growth/policy_frequency"] == 200.0
    env.reset_idx(torch.tensor([0]))
    assert {f"rew_{n}" for n in env.reward_functions} <= set(env.extras["episode"])


def test_diverging_simulations_are_reset_counted_and_never_reach_the_learner():
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=4096"])
    gen = torch.Generator().manual_seed(0)
    for i in range(12):
        if i == 5:
            env.sim.qvel[7, :] = np.nan  # a simulation blowing up
            env.sim.qpos[9, 3:7] = 1e30
        actions = 100.0 * torch.sign(torch.randn(4096, 12, generator=gen))  # random maximal torques
        obs, rewards, dones, extras = env.step(actions)
        for group in obs.values():
            assert torch.isfinite(group).all()
        assert torch.isfinite(rewards).all()
        if i == 5:
            assert dones[7] and dones[9]
            assert extras["episode"]["termination_diverged"] > 0
    assert env.diverged_count >= 2
    assert extras["episode"]["Sim/diverged_total"] >= 2
    assert np.isfinite(env.sim.qpos).all() and np.isfinite(env.sim.qvel).all()


def test_unknown_task_names_the_registered_ones():
    with pytest.raises(ConfigError, match="Unknown task 'go2_sat'. Did you mean 'go2_sata'"):
        task_registry.make_env("go2_sat")


def test_non_positive_num_envs_is_rejected():
    with pytest.raises(ConfigError, match="num_envs must be positive"):
        task_registry.make_env("go2_sata", overrides=["env.num_envs=0"])


def test_unknown_config_field_is_rejected():
    with pytest.raises(ConfigError, match="Did you mean 'num_envs'"):
        task_registry.make_env("go2_sata", overrides=["env.num_env=4"])


def test_broken_mjcf_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body><geom type='sphere'/></worldbody></mujoco>")
    with pytest.raises(ConfigError, match="Cannot load robot MJCF"):
        task_registry.make_env("go2_sata", overrides=["env.num_envs=1", f"asset.file={bad}"])


def test_unknown_reward_form_is_rejected(make_env):
    with pytest.raises(ConfigError, match="rewards.form must be"):
        make_env("rewards.form=mine", num_envs=1)


def test_ablation_tasks_switch_off_their_mechanism():
    no_bio = task_registry.make_env("go2_sata_no_biomech", overrides=["env.num_envs=1", "terrain.mesh_type=plane"])
    a = no_bio.cfg.actuator
    assert (a.activation, a.hill, a.fatigue) == (False, False, False) and a.smoothing
    no_growth = task_registry.make_env("go2_sata_no_growth", overrides=["env.num_envs=1", "terrain.mesh_type=plane"])
    assert no_growth.G == 1.0 and no_growth.growth.tau_limit == 23.5
