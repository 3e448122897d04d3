"""Each robustness disturbance happens as specified; the whole suite runs end to end on a few robots."""

import mujoco
import numpy as np
import pytest
import torch

from legged_gym.envs import task_registry
from legged_gym.evaluation.robustness import STANDING, run_scenario, summary_line
from legged_gym.evaluation.policies import EnvSettings, PolicySource, load_exported
from legged_gym.evaluation.scenarios import (SCENARIOS, JointDynamics, Latency, OodSpeed, Payload, SidePush, SingleLegFailure,
                                             Slippery, SoftTerrain, Tunnel, VerticalStomp, robot_mass)
from legged_gym.utils.runs import pretrained_policy_dir


def make_env(*overrides, num_envs=4, task="go2_sata"):
    base = [f"env.num_envs={num_envs}", "sim.threads=1", "growth.fixed_G=1.0", "domain_rand.push_robots=false",
            *STANDING]
    return task_registry.make_env(task, overrides=[*base, *overrides])


def merged(scenario, conditions, trials):
    return {f"{k}_per_robot": np.repeat(np.asarray([c[k] for c in conditions]), trials, axis=0)
            for k in conditions[0] if k not in ("label", "overrides")}


@pytest.mark.parametrize("task", ["go2_sata", "go2_position"])
def test_single_leg_failure_caps_the_front_left_leg_in_its_window_only(task):
    env = make_env(task=task)
    s = SingleLegFailure()
    s.setup(env, {}, np.random.default_rng(0))
    s.onset[:] = 2.0
    env.step(torch.zeros(4, 12))  # step_dt of the task's control rate
    nominal = torch.from_numpy(env.sim.torque_bound).float()
    leg = [i for i, n in enumerate(env.joint_names) if n.startswith("FL_")]
    s.disturb(env, 2.5)
    assert torch.allclose(env.actuator.torque_bound[:, leg], torch.tensor(4.7))
    others = [i for i in range(12) if i not in leg]
    assert torch.equal(env.actuator.torque_bound[:, others], nominal[others].expand(4, -1))
    env.step(torch.full((4, 12), 50.0))
    assert env.actuator.tau[:, leg].abs().max() <= 4.7 + 1e-6  # the torque the motors get, and observed
    s.disturb(env, 3.1)
    assert torch.equal(env.actuator.torque_bound, nominal.expand(4, -1))


def lateral_com_velocity(env):
    """(n, 3) velocity of each robot's centre of mass (its per-simulation masses included)."""
    out = []
    for i in range(env.num_envs):
        model = env.sim.batch.get_model(i)
        data = mujoco.MjData(model)
        env.sim.batch.get_data(i, data)
        mujoco.mj_forward(model, data)
        mujoco.mj_subtreeVel(model, data)
        out.append(data.subtree_linvel[model.body("base").id].copy())
    return np.array(out)


def test_side_push_changes_the_robots_velocity_by_dv():
    env = make_env("init_state.base_height=2.0", "init_state.standing_fraction=0.0", num_envs=2)  # in the air
    s = SidePush()
    conditions = [c for c in s.conditions() if c["label"] in ("dv=1.0 standing", "dv=2.0 standing")]
    s.setup(env, merged(s, conditions, 1), np.random.default_rng(0))
    s.onset[:] = 0.0
    before = lateral_com_velocity(env)
    t = 0.0
    while t < 0.1 - 1e-9:
        s.disturb(env, t)
        env.step(torch.zeros(2, 12))
        t += env.step_dt
    change = lateral_com_velocity(env) - before
    horizontal = np.linalg.norm(change[:, :2], axis=1)
    assert horizontal == pytest.approx([1.0, 2.0], rel=0.03)
    s.disturb(env, 0.2)
    assert not env.sim.xfrc_applied.any()


def test_vertical_stomp_pushes_down_with_one_and_two_body_weights():
    env = make_env(num_envs=2)
    s = VerticalStomp()
    s.setup(env, merged(s, s.conditions(), 1), np.random.default_rng(0))
    s.onset[:] = 1.0
    env.step(torch.zeros(2, 12))
    s.disturb(env, 1.1)
    base = env.sim.model.body("base").id
    weight = robot_mass(env) * 9.81
    assert env.sim.xfrc_applied[:, base, 2] == pytest.approx(-weight * np.array([1.0, 2.0]))
    s.disturb(env, 1.3 + 1e-6)
    assert not env.sim.xfrc_applied.any()


def test_payload_puts_five_kg_on_the_base_and_slippery_sets_the_floor_friction():
    light, heavy = (make_env(*c["overrides"], num_envs=1) for c in Payload().conditions())
    assert robot_mass(heavy) - robot_mass(light) == pytest.approx([5.0], abs=1e-6)
    (slippery,) = Slippery().conditions()
    env = make_env(*slippery["overrides"], num_envs=1)
    assert np.allclose(env.sim.batch.expand("pair_friction")[:, :, 0:2], 0.2)
    assert Slippery().command(2.9)[0] == 0.5 and Slippery().command(3.0)[0] == 1.0
    assert OodSpeed().command(0.0) == (1.8, 0.0, 0.0)


def test_the_whole_suite_runs_and_reports_every_scenario(tmp_path):
    def make(num_envs, overrides):
        env = make_env(*overrides, num_envs=num_envs)
        return env, lambda obs: torch.zeros(num_envs, 12)

    results = {}
    for name, cls in SCENARIOS.items():
        results[name] = run_scenario(quick(cls)(), make, trials=1, seed=0)
    line = summary_line(results)
    assert line.split(": ")[1].split(" ")[0].startswith("single_leg_failure=")
    assert [kv.split("=")[0] for kv in line.split(": ")[1].split()] == list(SCENARIOS)
    assert len(results["side_push"]) == 10 and all(0.0 <= r.success <= 1.0 for rows in results.values() for r in rows)


def test_a_conditions_trace_holds_its_one_robot_not_the_whole_batch():
    """A result outlives its batch (robustness --all keeps every policy's): a view into the batch's arrays would
    keep all of them alive, and --all ran out of memory so."""
    def make(num_envs, overrides):
        return make_env(*overrides, num_envs=num_envs), lambda obs: torch.zeros(num_envs, 12)

    results = run_scenario(quick(SidePush)(), make, trials=2, seed=0)
    for r in results:
        for key in ("t", "height", "tau_leg"):
            assert r.trace[key].base is None, key
        assert r.trace["tau_leg"].shape == (len(r.trace["t"]), 4)


def test_the_soft_floor_sinks_a_standing_robot_4_cm():
    (condition,) = SoftTerrain().conditions()
    env, policy = load_exported(PolicySource.shipped("go2_sata"), EnvSettings(num_envs=4, seed=1, sim_threads=1),
                                [*STANDING, *condition["overrides"]])
    scenario = SoftTerrain()
    scenario.setup(env, {}, np.random.default_rng(0))
    env.set_fixed_commands(torch.zeros(3))
    obs = env.get_observations()
    for i in range(300):  # 1.5 s standing at 200 Hz
        with torch.no_grad():
            obs, *_ = env.step(policy(obs))
        if i >= 100:
            scenario.measure(env, 0.0)
    sink = scenario.key_figure({})[1]
    assert 0.03 <= sink <= 0.05


def test_the_tunnel_ceiling_is_0_30_m_above_the_floor_and_keeps_its_low_friction():
    (condition,) = Tunnel().conditions()
    env = make_env(*condition["overrides"], "domain_rand.friction_range=[0.9,0.9]", num_envs=2)
    m = env.sim.model
    ceiling = m.geom("ceiling").id
    assert m.geom_pos[ceiling, 2] - m.geom_size[ceiling, 2] == pytest.approx(0.30)
    x0, x1 = m.geom_pos[ceiling, 0] - m.geom_size[ceiling, 0], m.geom_pos[ceiling, 0] + m.geom_size[ceiling, 0]
    assert (x0, x1) == pytest.approx((1.0, 3.0))
    pairs = m.pair_geom1 == ceiling
    assert pairs.sum() == sum(m.geom(i).name.endswith("_collision") for i in range(m.ngeom))
    friction = env.sim.batch.expand("pair_friction")
    assert np.allclose(friction[:, pairs, 0], 0.1) and np.allclose(friction[:, ~pairs, 0], 0.9)


def test_robustness_cli_runs_a_scenario_on_the_shipped_policy_and_names_its_solver(capsys, monkeypatch):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness
    monkeypatch.setattr(suite, "SCENARIOS", {name: quick(cls) for name, cls in SCENARIOS.items()})
    argv = ["--task", "go2_sata", "--pretrained", "--scenarios", "leg_sweep", "--trials", "1", "--sim_threads", "1",
            "--set", "sim.solver_iterations=6"]
    assert robustness.main(argv) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-1].startswith("robustness: leg_sweep=")
    assert any(line.startswith("solver: NEWTON iterations=6 ls_iterations=8") for line in out)
    assert robustness.main(["--scenarios", "nope"]) == 2


def test_robustness_on_a_robot_profile_runs_at_its_latency(capsys, monkeypatch, known_robot_file):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness
    monkeypatch.setattr(suite, "SCENARIOS", {name: quick(cls) for name, cls in SCENARIOS.items()})
    argv = ["--task", "go2_sata_robot", "--pretrained", "--scenarios", "leg_sweep", "--trials", "1",
            "--sim_threads", "1", "--profile", str(known_robot_file)]
    assert robustness.main(argv) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[0] == f"the Go2 of {known_robot_file}: its joints, latency 15 ms"
    assert out[-1].startswith("robustness: leg_sweep@15ms=")
    assert robustness.main([*argv, "--latency_ms", "20"]) == 2


def test_all_writes_the_report_and_its_figures(tmp_path, monkeypatch):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness
    report = tmp_path / "robustness.md"
    argv = ["--all", "--scenarios", "single_leg_failure,side_push", "--trials", "1", "--sim_threads", "1",
            "--out", str(report)]
    monkeypatch.setattr(suite, "SCENARIOS", {name: quick(cls) for name, cls in SCENARIOS.items()})
    assert robustness.main(argv) == 0
    text = report.read_text()
    assert "| go2_sata |" in text and "| go2_position |" in text and "solver: NEWTON" in text
    for figure in ("robustness_single_leg_failure.png", "robustness_side_push.png"):
        assert (tmp_path / figure).stat().st_size > 5_000 and figure in text


def test_latency_delays_every_robot_alike_on_the_nominal_robot_and_scores_the_last_8_s():
    conditions = Latency().conditions()
    assert [c["label"] for c in conditions[:2]] == ["0 ms vx=0.5", "0 ms vx=1.0"] and len(conditions) == 14
    assert [c["label"] for c in conditions[-4:-2]] == ["25 ms vx=0.5", "25 ms vx=1.0"]  # every 5 ms to 25, then 30
    env = make_env(*conditions[8]["overrides"], num_envs=2)  # 20 ms
    assert env.actuator.delay.delay.tolist() == [4, 4] and env.added_mass.tolist() == [0.0, 0.0]
    assert env.friction.tolist() == [1.0, 1.0]
    steps, scenario = 100, Latency()
    record = {"fallen": np.zeros(2, bool), "ended": np.zeros(2, bool), "vx_err": np.zeros((steps, 2))}
    record["vx_err"][:20, 0] = 5.0  # off before the scored 8 s of 10: still a success
    record["vx_err"][20:, 1] = 0.25
    assert scenario.success(record).tolist() == [True, False]


def test_all_writes_a_latency_table_with_a_column_per_policy(tmp_path, monkeypatch):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness

    def latency():
        scenario = quick(Latency)()
        scenario.latencies_ms = (0, 20)
        return scenario
    report, shipped = tmp_path / "latency.md", tmp_path / "policies"
    for name in ("go2_position", "go2_sata"):  # two of the shipped policies, one per actuator
        (shipped / name).mkdir(parents=True)
        (shipped / name / "deploy.json").symlink_to(pretrained_policy_dir(name) / "deploy.json")
        for f in ("policy.pt", "scene.xml"):
            (shipped / name / f).symlink_to(pretrained_policy_dir(name) / f)
    monkeypatch.setattr(suite, "PRETRAINED_ROOT", shipped)
    monkeypatch.setattr(suite, "SCENARIOS", {"latency": latency})
    assert robustness.main(["--all", "--scenarios", "latency", "--trials", "1", "--sim_threads", "1",
                            "--out", str(report)]) == 0
    text = report.read_text()
    assert "### Latency: peak \\|tau\\| / motor bound" in text and "| 20 ms vx=1.0 |" in text
    assert "go2_sata (trained 0-0 ms)" in text and "go2_position (trained 0-0 ms)" in text
    assert "### Joint dynamics" not in text


def quick(cls):
    """The scenario with a 0.3 s phase and onsets at its start, for a fast end-to-end run."""
    def make():
        scenario = cls()
        scenario.duration_s, scenario.settle_s = 0.3, 0.1
        if hasattr(scenario, "onset_s"):
            scenario.onset_s = (0.0, 0.05)
        return scenario
    return make


def test_a_robot_launched_or_below_the_floor_counts_as_blown_up():
    from legged_gym.evaluation.robustness import blown_up
    env = make_env(num_envs=3)
    env.sim.qvel[1, 0] = 25.0
    env.base_height[2] = -0.5
    assert blown_up(env).tolist() == [False, True, True]


def test_joint_dynamics_gives_each_condition_its_joint_model_and_latency():
    scenario = JointDynamics()
    conditions = scenario.conditions()
    labels = [c["label"] for c in conditions]
    assert len(conditions) == 2 * 19 * 2 and "0 ms vx=1.0 unitree, damping 2" in labels  # 16 corners, 3 more
    assert "15 ms vx=0.5 corner 2.5/0.3/0.02/1.1" in labels
    picked = [c for c in conditions if c["label"] in ("15 ms vx=0.5 corner 0.01/0/0.005/0.9",
                                                      "15 ms vx=1.0 unitree, damping 2")]
    env = make_env(*picked[0]["overrides"], num_envs=4)
    scenario.setup(env, merged(scenario, picked, 2), np.random.default_rng(0))
    damping = env.sim.batch.expand("dof_damping")[:, env.sim.dof_adr]
    assert np.allclose(damping[:2], 0.01) and np.allclose(damping[2:], 2.0)
    assert np.allclose(env.sim.batch.expand("dof_frictionloss")[2:, env.sim.dof_adr], 0.2)
    assert np.allclose(env.sim.batch.expand("actuator_gear")[:2, :, 0], 0.9)
    assert env.actuator.delay.delay.tolist() == [3] * 4 and scenario.vx.tolist() == [0.5, 0.5, 1.0, 1.0]


def test_robustness_latency_ms_makes_every_scenario_late_but_the_latency_ones_keep_theirs(monkeypatch, capsys):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness
    from legged_gym.evaluation import policies
    seen = []
    real_load = policies.load

    def spy(source, settings, overrides):
        env, policy, path = real_load(source, settings, overrides)
        seen.append(env.actuator.delay.delay.unique().tolist())
        return env, policy, path
    monkeypatch.setattr(policies, "load", spy)
    monkeypatch.setattr(suite, "SCENARIOS", {name: quick(cls) for name, cls in SCENARIOS.items()})
    argv = ["--task", "go2_sata", "--pretrained", "--scenarios", "payload,latency", "--trials", "1",
            "--sim_threads", "1", "--latency_ms", "0,15"]
    assert robustness.main(argv) == 0
    assert seen[0] == [0] and [6] in seen[1:-1] and seen[-1] == [3]  # payload; latency's own 0-30 ms; payload 15 ms
    out = capsys.readouterr().out.strip().splitlines()[-1]
    assert out.startswith("robustness: payload=") and " payload@15ms=" in out and "latency@15ms" not in out
    assert robustness.main([*argv[:-1], "7"]) == 2  # not a whole number of 5 ms substeps


def test_all_at_two_latencies_writes_table_iv_side_by_side(tmp_path, monkeypatch):
    from legged_gym.evaluation import robustness as suite
    from legged_gym.scripts import robustness
    report = tmp_path / "robustness.md"
    monkeypatch.setattr(suite, "SCENARIOS", {name: quick(cls) for name, cls in SCENARIOS.items()})
    argv = ["--all", "--scenarios", "side_push,tunnel", "--trials", "1", "--sim_threads", "1", "--latency_ms",
            "0,15", "--out", str(report)]
    assert robustness.main(argv) == 0
    text = report.read_text()
    assert "| policy | side_push@0ms | side_push@15ms | tunnel@0ms | tunnel@15ms |" in text
    assert "| go2_sata_robot | " in text and (tmp_path / "robustness_side_push.png").is_file()


def test_a_profiles_latency_becomes_the_nearest_whole_substep(known_robot, tmp_path):
    from legged_gym.deploy.profile import write_profile
    from legged_gym.evaluation.conditions import profile_overrides
    known_robot["latency"]["value"] = 7.9
    overrides, ms = profile_overrides(write_profile(tmp_path / "robot.json", known_robot))
    assert "latency.substeps=[2,2]" in overrides and ms == 10.0
    assert "domain_rand.joint_dynamics.randomize=false" in overrides


def test_a_fine_tune_for_a_profile_trains_one_substep_either_side_of_its_latency(known_robot_file):
    from legged_gym.evaluation.conditions import profile_training_overrides
    overrides = profile_training_overrides(known_robot_file)  # 15 ms: 3 substeps
    assert "latency.substeps=[2,4]" in overrides and "domain_rand.joint_dynamics.randomize=true" in overrides
