"""Identifying a hung Go2: the excitation's bounds, the hung model, the latency's staircase, and the fit
recovering a synthetic robot of known joints and latency from its noisy log; the whole path over DDS."""

import threading
import types

import mujoco
import numpy as np
import pytest

from legged_gym.deploy.identify import fit as identify_fit
from legged_gym.deploy.identify.excitation import Excitation, ExcitationCfg, carries_weight
from legged_gym.deploy.identify.model import JointModel, Layout, apply, export_scene, hung_spec
from legged_gym.deploy.identify.stand import excite, refuse_unless_hung
from legged_gym.deploy.identify.stand_log import read_stand_log
from legged_gym.deploy.identify.synthetic import simulate_run
from legged_gym.deploy.run_log import RunLogWriter, run_metadata
from legged_gym.deploy.safety import SafetyCfg, SafetyLayer
from legged_gym.deploy.spec import load_spec
from legged_gym.scripts import identify_go2
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

POLICY = pretrained_policy_dir("go2_sata_robot")
SPEC = load_spec(POLICY)
TRUTH = JointModel.uniform(damping=0.8, friction_loss=0.3, armature=0.02, motor_strength=0.9, latency_s=0.015)


def test_the_delayed_torque_is_the_staircase_averaged_over_each_step():
    ticks, tau = np.arange(4) * 0.005, np.array([[1.0], [2.0], [3.0], [4.0]])
    steps = identify_fit.delayed_torque(ticks, tau, 0.0075, np.array([0.005]), 10, 0.001)[0, :, 0]
    # tick 0's torque lands at 7.5 ms, tick 1's at 12.5 ms: steps from 5 ms hold 1, then the half step, then 2
    assert steps == pytest.approx([1, 1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0])


def test_the_first_velocity_is_the_models_own_slope_over_its_last_step():
    """MuJoCo's step moves q by the step x the new velocity: at a step of the tick, the backward difference; on
    any quartic in time, its slope over the step that ends at the tick."""
    assert np.allclose(identify_fit.slope_weights(1.0), [0, -1, 1, 0, 0])
    ticks, step = np.arange(-2, 3) * 0.005, 0.002
    quartic = np.polynomial.Polynomial([0.3, -1.0, 20.0, 400.0, -9000.0])
    slope = (quartic(0.0) - quartic(-step)) / step
    assert np.isclose(identify_fit.slope_weights(step / 0.005) @ quartic(ticks) / step, slope, rtol=1e-9)


def test_the_excitation_keeps_its_bounds_and_each_joint_its_own_frequencies():
    cfg = ExcitationCfg(seconds=20.0)
    e = Excitation(cfg, SPEC)
    assert len(np.unique(e.freqs)) == e.freqs.size  # no two joints share a frequency
    far = e.hold + 2.0  # far from the hold: the PD alone would ask for 24 N m
    assert np.abs(e.torque(5.0, far, np.zeros(12))).max() == pytest.approx(cfg.torque_max)
    assert e.envelope(0.0).max() == 0.0 and e.envelope(cfg.seconds).max() == pytest.approx(0.0, abs=1e-12)
    assert e.trigger(e.hold, np.zeros(12)) is None
    q = e.hold.copy()
    q[1] = e.high[1] + 0.01
    assert "FL_thigh_joint" in e.trigger(q, np.zeros(12))
    assert "rad/s" in e.trigger(e.hold, np.full(12, cfg.max_speed + 1))
    assert carries_weight([0, 3, 5, 0], cfg) is None and "carry weight" in carries_weight([0, 80, 90, 70], cfg)


def test_it_refuses_to_start_when_the_feet_carry_weight():
    e = Excitation(ExcitationCfg(), SPEC)
    standing = types.SimpleNamespace(wait_for_state=lambda _: types.SimpleNamespace(
        msg=types.SimpleNamespace(foot_force=[60, 55, 70, 65])))
    with pytest.raises(ConfigError, match="hang the robot"):
        refuse_unless_hung(standing, e)


def test_the_hung_model_has_a_fixed_base_and_the_joints_it_is_given():
    model = apply(hung_spec(export_scene(POLICY, SPEC)), SPEC["joint_names"], TRUTH).compile()
    layout = Layout.of(model, SPEC["joint_names"])
    assert model.nq == model.nv == model.nu == 12 and model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert model.dof_damping[layout.dadr] == pytest.approx(np.full(12, 0.8))
    assert model.dof_frictionloss[layout.dadr] == pytest.approx(np.full(12, 0.3))
    assert model.actuator_gear[layout.actuators, 0] == pytest.approx(np.full(12, 0.9))


def _base_after_two_seconds(model: mujoco.MjModel, joint_names) -> np.ndarray:
    from legged_gym.robots import go2
    data = mujoco.MjData(model)
    data.qpos[[model.joint(n).qposadr[0] for n in joint_names]] = go2.pose(joint_names, go2.STANDING)
    for _ in range(int(2.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return data.qpos[:3]


def test_the_stand_ins_hung_world_holds_the_base_where_it_hangs():
    from legged_gym.deploy.sim2sim import load_world
    from legged_gym.robots.go2 import HANG_HEIGHT
    base = _base_after_two_seconds(load_world(POLICY, SPEC, "hung"), SPEC["joint_names"])
    assert np.abs(base - [0.0, 0.0, HANG_HEIGHT]).max() < 0.002, base


def test_unitree_mujoco_hung_holds_its_base_where_it_hangs():
    import os
    from pathlib import Path
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    from legged_gym.deploy.unitree_sim import unitree_scene
    from legged_gym.robots.go2 import HANG_HEIGHT
    model, changes = unitree_scene(Path(checkout), hung=True)
    assert np.abs(_base_after_two_seconds(model, SPEC["joint_names"]) - [0.0, 0.0, HANG_HEIGHT]).max() < 0.002
    assert f"the base welded {HANG_HEIGHT:g} m up" in changes


def test_a_log_without_excitation_is_refused(tmp_path):
    log = RunLogWriter(tmp_path / "walk.mcap", run_metadata(POLICY, SPEC))
    for k in range(10):
        log.tick(k * 0.005, {"mode": "policy", "q": np.zeros(12)})
    log.close()
    with pytest.raises(ConfigError, match="no excitation ticks"):
        read_stand_log(tmp_path / "walk.mcap")


def test_an_estimate_at_its_bound_or_with_a_wide_interval_is_not_identified():
    assert identify_fit.Estimate("x", 0.5, 0.1, (0.0, 1.0), 0.5).identified
    assert not identify_fit.Estimate("x", 0.0, 0.01, (0.0, 1.0), 0.5).identified
    assert not identify_fit.Estimate("x", 0.5, 0.3, (0.0, 1.0), 0.5).identified


@pytest.fixture(scope="module")
def synthetic_log(tmp_path_factory):
    """10 s of excitation on the synthetic robot TRUTH, with the encoders' noise."""
    return simulate_run(POLICY, TRUTH, tmp_path_factory.mktemp("identify") / "synthetic.mcap",
                        ExcitationCfg(seconds=10.0), seed=3)


@pytest.fixture(scope="module")
def synthetic_fit(synthetic_log):
    """The fit of `synthetic_log`, 2.5 s held out."""
    return identify_fit.fit(read_stand_log(synthetic_log), holdout_s=2.5, progress=False)


def test_a_model_without_the_exports_joints_gets_a_one_line_error(synthetic_log, tmp_path, capsys):
    other = tmp_path / "arm.xml"
    other.write_text('<mujoco><worldbody><body name="base"><freejoint/><geom size="0.1"/>'
                     '<body name="link"><joint name="elbow"/><geom size="0.05"/></body></body></worldbody>'
                     '<actuator><motor joint="elbow"/></actuator></mujoco>')
    assert identify_go2.main([str(synthetic_log), "--model", str(other)]) == 2
    err = capsys.readouterr().err
    assert "has no joint with a motor named FL_hip_joint" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("quantity, tolerance", [("damping", 0.10), ("friction_loss", 0.10),
                                                 ("motor_strength", 0.10), ("armature", 0.25)])
def test_the_fit_recovers_each_joint_type(synthetic_fit, quantity, tolerance):
    for kind in ("hip", "thigh", "calf"):
        e = synthetic_fit.estimate(f"{kind}_{quantity}")
        true = TRUTH.values[kind][quantity]
        assert abs(e.value - true) <= tolerance * true and e.identified, (e, true)


def test_the_fit_recovers_the_latency_and_predicts_the_held_out_seconds(synthetic_fit):
    latency = synthetic_fit.estimate("latency")
    assert abs(latency.value - TRUTH.latency_s) <= 0.0025 and latency.identified
    assert synthetic_fit.residuals.ratio <= 0.5 and synthetic_fit.residuals.dq_after < 0.1  # noise: 0.05 rad/s


def test_every_estimate_of_the_synthetic_robot_is_inside_its_interval(synthetic_fit):
    for e in synthetic_fit.estimates:
        kind, _, quantity = e.name.partition("_")
        true = TRUTH.latency_s if e.name == "latency" else TRUTH.values[kind][quantity]
        assert abs(e.value - true) <= e.interval, (e, true)


def test_the_whole_path_over_dds_on_the_hung_stand_in(sdk, tmp_path, capsys):
    from legged_gym.deploy.dds_sim import DDSStandIn
    from legged_gym.deploy.encoders import EncoderNoise
    from legged_gym.deploy.rehearsal import own_domain
    from legged_gym.deploy.unitree import Go2Link
    domain = own_domain()
    sim = DDSStandIn(sdk, POLICY, [0.0, 0.0, 0.0], domain=domain, lockstep=True, world="hung",
                     encoder_noise=EncoderNoise())
    threading.Thread(target=sim.run, args=(60.0,), daemon=True).start()
    link = Go2Link(sdk, SPEC["joint_names"], "lo", domain)
    log = RunLogWriter(tmp_path / "stand.mcap", run_metadata(POLICY, SPEC))
    try:
        result = excite(link, SafetyLayer(SafetyCfg(), SPEC), Excitation(ExcitationCfg(seconds=9.0), SPEC), log,
                        threading.Event(), SPEC["control"]["sim_dt"], lockstep=True, progress=False)
    finally:
        log.close()
        sim.stop.set()
    assert result.reason is None and result.excited_s >= 8.9
    code = identify_go2.main([str(tmp_path / "stand.mcap"), "--holdout_s", "2", "--max_iter", "10"])
    out = capsys.readouterr().out
    assert code == 0 and "latency" in out and (tmp_path / "stand.json").is_file() and (tmp_path / "stand.png").is_file()
    ratio = float(out.split("weighted residual x ")[1].split()[0])
    assert ratio <= 0.5  # the stand-in's Unitree joints predict its held-out seconds better than the default


def test_the_whole_path_over_dds_on_unitree_mujoco_recovers_its_robot(sdk, known_robot, known_robot_file, tmp_path,
                                                                       capsys):
    """Unitree's simulator hung with a known robot's joints, its encoders with a Go2's noise, 10 s of excitation
    in lockstep, the fit on Unitree's MJCF at its own 5 ms step: every value inside its interval. The loop's
    latency there: the profile's, plus the bridge's lowstate one step stale."""
    import json
    import os
    import signal
    from pathlib import Path
    from legged_gym.deploy.rehearsal import own_domain, start_stand_in
    from legged_gym.deploy.unitree import Go2Link
    from legged_gym.deploy.unitree_sim import DT, SCENE
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    domain = own_domain()
    sim, _ = start_stand_in(["--unitree_mujoco", checkout, "--policy", str(POLICY), "--domain", str(domain),
                             "--hung", "--lockstep", "--encoder_noise", "--profile", str(known_robot_file),
                             "--seconds", "60"],
                            "unitree_mujoco_sim", pin=False)
    log = RunLogWriter(tmp_path / "stand.mcap", run_metadata(POLICY, SPEC))
    try:
        link = Go2Link(sdk, SPEC["joint_names"], "lo", domain)
        result = excite(link, SafetyLayer(SafetyCfg(), SPEC), Excitation(ExcitationCfg(seconds=10.0), SPEC), log,
                        threading.Event(), SPEC["control"]["sim_dt"], lockstep=True, progress=False)
    finally:
        log.close()
        sim.send_signal(signal.SIGINT)
        sim.communicate(timeout=30)
    assert result.reason is None and result.excited_s >= 9.9
    code = identify_go2.main([str(tmp_path / "stand.mcap"), "--model", str(Path(checkout) / SCENE),
                              "--fit_dt", str(DT), "--holdout_s", "2.5"])
    capsys.readouterr()
    fitted = json.loads((tmp_path / "stand.json").read_text())
    assert code == 0 and fitted["fit"]["heldout_rms"]["weighted_ratio"] <= 0.5
    for kind, values in known_robot["joints"].items():
        for quantity, tolerance in (("damping", 0.10), ("friction_loss", 0.10), ("motor_strength", 0.10),
                                    ("armature", 0.25)):
            true, got = values[quantity]["value"], fitted["joints"][kind][quantity]
            assert abs(got["value"] - true) <= min(tolerance * true, got["interval95"]), (kind, quantity, got, true)
    latency = fitted["latency"]
    assert abs(latency["value"] - (known_robot["latency"]["value"] + DT * 1e3)) <= min(2.5, latency["interval95"])
