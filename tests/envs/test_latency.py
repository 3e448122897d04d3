"""Actuation latency in the env: the torque (SATA) or the joint target (PD) computed at a substep reaches the
motors each robot's own number of substeps later; with no latency, in the same substep."""

import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.utils.errors import ConfigError


def record_substeps(env, steps: int):
    """Per physics substep: what the motors got (`sim.ctrl`) and what the actuator computed (`actuator.tau`)."""
    sent, computed, step = [], [], env.sim.step

    def recording_step():
        sent.append(torch.tensor(env.sim.ctrl.copy()))
        computed.append(env.actuator.tau.clone())
        return step()
    env.sim.step = recording_step
    torch.manual_seed(0)
    for _ in range(steps):
        env.step(torch.randn(env.num_envs, env.num_actions) * 3)
    return torch.stack(sent), torch.stack(computed)


def test_each_robots_torque_reaches_the_motors_its_own_delay_late_and_none_before(make_env):
    env = make_env("latency.substeps=[0,4]", num_envs=16)
    delays = env.actuator.delay.delay
    assert set(delays.tolist()) > {0, 4}  # the range's ends are drawn
    sent, computed = record_substeps(env, 6)
    for robot, d in enumerate(delays.tolist()):
        assert (sent[:d, robot] == 0).all()
        assert torch.equal(sent[d:, robot], computed[:len(sent) - d, robot]), (robot, d)


def test_without_latency_the_motors_get_the_torque_of_the_same_substep(make_env):
    env = make_env(num_envs=4)
    assert env.latency_range == (0, 0) and env.actuator.delay.max_delay == 0
    sent, computed = record_substeps(env, 3)
    assert torch.equal(sent, computed)


def test_a_reset_draws_a_new_delay_and_empties_what_was_in_flight(make_env):
    env = make_env("latency.substeps=[3,3]", num_envs=2)
    record_substeps(env, 2)
    env.reset_idx(torch.tensor([0]))
    env.sim.ctrl[:] = 0.0
    sent, _ = record_substeps(env, 1)
    assert (sent[:, 0] == 0).all() and (sent[:, 1] != 0).any()


def test_a_latency_ramp_draws_only_the_narrow_range_early_and_a_checkpoint_keeps_how_far_it_is(make_env):
    env = make_env("latency.substeps=[0,4]", "latency.ramp_steps=4", num_envs=64)
    assert not env.actuator.delay.delay.any()  # step 0: only the range's lower end
    for _ in range(4):
        env.step(torch.zeros(env.num_envs, env.num_actions))
    env.reset_idx(torch.arange(env.num_envs))
    assert set(env.actuator.delay.delay.tolist()) == {0, 1, 2, 3, 4}
    resumed = make_env("latency.substeps=[0,4]", "latency.ramp_steps=4", num_envs=64)
    resumed.load_state_dict(env.state_dict())
    resumed.reset_idx(torch.arange(resumed.num_envs))
    assert resumed.policy_step == 4 and resumed.actuator.delay.delay.max() == 4


def test_the_pd_target_crosses_the_wire_late_and_the_law_uses_the_current_joint_state():
    env = task_registry.make_env("go2_position", overrides=["env.num_envs=2", "terrain.mesh_type=plane",
                                                            "sim.threads=1", "latency.substeps=[2,2]"])
    calls, compute = [], env.actuator.compute

    def recording_compute(action, q, qdot):
        tau = compute(action, q, qdot).clone()
        calls.append((action.clone(), q.clone(), qdot.clone(), tau))
        return tau
    env.actuator.compute = recording_compute
    for _ in range(2):
        env.step(torch.randn(2, 12))
    cfg, bound = env.actuator.cfg, env.actuator.torque_bound
    for t, (_, q, qdot, tau) in enumerate(calls):
        sent = calls[t - 2][0] if t >= 2 else torch.zeros(2, 12)  # before the first: the default pose
        expected = cfg.stiffness * (env.default_dof_pos + cfg.action_scale * sent - q) - cfg.damping * qdot
        assert torch.allclose(tau, expected.clamp(-bound, bound), atol=1e-5), t


def test_a_bad_latency_range_is_a_clear_error(make_env):
    with pytest.raises(ConfigError, match="latency.substeps"):
        make_env("latency.substeps=[3,1]")
    with pytest.raises(ConfigError, match="latency.ramp_steps"):
        make_env("latency.ramp_steps=-1")


def test_an_export_records_the_range_trained_with_not_the_one_it_is_evaluated_at(tmp_path):
    from legged_gym.deploy.export import write_deployment
    from legged_gym.deploy.spec import load_spec, trained_latency_ms
    from legged_gym.evaluation.policies import EnvSettings, deployment_overrides
    env_cfg, train_cfg = task_registry.get_env_cfg("go2_sata_robot"), task_registry.get_train_cfg("go2_sata_robot")
    deployment_overrides(EnvSettings(num_envs=1, sim_threads=1), env_cfg, train_cfg, ["terrain.mesh_type=plane"])
    env = task_registry.make_env("go2_sata_robot", env_cfg)
    write_deployment(env, tmp_path)
    assert env.latency_range == (0, 0)  # evaluated with the command applied at once...
    assert trained_latency_ms(load_spec(tmp_path)) == (0.0, 25.0)  # ...trained for 0-25 ms


def test_the_sent_torques_observation_holds_the_last_five_substeps_torques_newest_first():
    env = task_registry.make_env("go2_sata_robot_sent", overrides=[
        "env.num_envs=4", "terrain.mesh_type=plane", "sim.threads=1", "latency.substeps=[0,3]"])
    _, computed = record_substeps(env, 4)
    # the critic's copy of the observation: no noise, no observation loss
    at = env.obs_slices["tau_sent"]
    sent = env.get_observations()["critic"][:, at].reshape(env.num_envs, 5, env.num_actions)
    assert torch.equal(sent[:, 0], env.actuator.tau)
    for k in range(5):
        assert torch.equal(sent[:, k], computed[-1 - k]), k


def test_a_reset_clears_the_sent_torques_also_without_latency():
    env = task_registry.make_env("go2_sata_robot_sent", overrides=[
        "env.num_envs=2", "terrain.mesh_type=plane", "sim.threads=1", "latency.substeps=[0,0]"])
    record_substeps(env, 3)
    env.reset_idx(torch.tensor([0]))
    assert not env.actuator.sent(5)[0].any() and env.actuator.sent(5)[1].any()
