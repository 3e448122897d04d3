"""The loopback rehearsal: deploy_go2.py against go2_dds_sim.py, two processes over DDS, as a robot owner runs
them; and the wire details (the SDK's motor order, the CRC the robot checks)."""

import ctypes
import re
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest

from legged_gym.deploy import sim2sim
from legged_gym.deploy.rehearsal import SCRIPTS, Rehearsal, own_core, rehearse, start_stand_in
from legged_gym.deploy.unitree import import_sdk, lowcmd_crc, sdk_motor_index
from legged_gym.utils.config import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

POLICY = pretrained_policy_dir("go2_sata")


@pytest.fixture(scope="module")
def sdk():
    try:
        return import_sdk()
    except ConfigError as err:
        pytest.skip(str(err).split(". Install")[0])


@pytest.fixture(scope="module")
def dds(sdk):
    probe = subprocess.run([sys.executable, "-c", "from legged_gym.deploy.unitree import import_sdk; "
                            "import_sdk().channel.ChannelFactoryInitialize(0, 'lo')"],
                           capture_output=True, text=True, timeout=60)
    if probe.returncode != 0:
        pytest.skip(f"DDS cannot start on lo: {(probe.stderr.strip().splitlines() or ['?'])[-1]}")


def policy_tripped(deploy_out: str, expected: str = "") -> bool:
    """Whether the safety layer damped the robot other than as the test expects (`expected`: a pattern of
    "<time> s: <reason>", so that a tilt of the policy's own before the tilt fault counts as the policy's)."""
    trip = re.search(r"safety: damping mode at ([\d.]+ s: .*)", deploy_out)
    return trip is not None and not (expected and re.search(expected, trip.group(1)))


def retried(attempt, expected: str = "", tries: int = 3) -> Rehearsal:
    """`attempt()` (a rehearsal's output), again when the policy itself tripped the safety layer: about one
    rehearsal in six on a slow 2-core CPU, in its stand-up or walk (README, Deploy on a Go2). Wiring faults
    (joint order, CRC, the observation) trip or fail on every try."""
    for _ in range(tries):
        run = attempt()
        if not policy_tripped(run.deploy_out, expected):
            break
    return run


def damping_commands(run) -> int:
    return int(run.sim_out.split(" in damping mode")[0].rsplit("(", 1)[1])


def test_dds_sdk_motor_order_is_fr_fl_rr_rl():
    names = ["FL_hip_joint", "FL_thigh_joint", "FL_calf_joint", "FR_hip_joint", "RL_calf_joint", "RR_thigh_joint"]
    assert sdk_motor_index(names).tolist() == [3, 4, 5, 0, 11, 7]


def test_dds_lowcmd_crc_equals_the_sdks_own(sdk, monkeypatch):
    # the PyPI wheel lacks the SDK's native CRC library; its pure-Python CRC (used off Linux) is the reference
    monkeypatch.setattr(ctypes, "CDLL", lambda *a, **k: types.SimpleNamespace(crc32_core=types.SimpleNamespace()))
    from unitree_sdk2py.utils.crc import CRC
    reference = CRC()
    monkeypatch.setattr(reference, "platform", "Windows")
    cmd = sdk.new_lowcmd()
    cmd.head, cmd.level_flag = [0xFE, 0xEF], 0xFF
    rng = np.random.default_rng(0)
    for i, m in enumerate(cmd.motor_cmd[:12]):
        m.mode, m.tau, m.kd, m.q = 1, float(rng.normal() * 10), 0.5 * (i % 2), float(rng.normal())
    assert lowcmd_crc(cmd) == reference.Crc(cmd)
    cmd.motor_cmd[3].tau += 1.0
    assert lowcmd_crc(cmd) == reference.Crc(cmd)


def test_dds_rehearsal_walks_and_agrees_with_deploy_mujoco(dds):
    # 0.5 m/s: at 1 m/s go2_sata trips the joint limits in some rehearsals on a slow 2-core CPU (README, Deploy)
    run = retried(lambda: rehearse(POLICY, [0.5, 0.0, 0.0], 6.0))
    assert run.deploy_rc == 0, run.deploy_out
    ticks = int(re.search(r"loop timing: (\d+) ticks at 200 Hz", run.deploy_out).group(1))
    assert "no trigger" in run.deploy_out and abs(ticks - 1400) <= 2  # 6 s of torque mode, 1 s of damping
    assert "0 dropped for a bad CRC" in run.sim_out
    assert 150 < damping_commands(run) < 260  # the 1 s of damping mode that ends every run
    vx, tau = run.figure("achieved")[0], run.figure("torque |tau|")[0]
    # the stand-in's torques land 0 to 1 physics substep late, between deploy_mujoco's lockstep and latency 1;
    # the 20 % band still excludes 2 substeps (vx 0.08, |tau| 11.5 against 0.37-0.39 and 5.5-7.3)
    bounds = [sim2sim.rollout(POLICY, [0.5, 0.0, 0.0], 6.0, latency_substeps=n).figures() for n in (0, 1)]
    for value, key in ((vx, "vel"), (tau, "tau_mean")):
        ends = [b[key][0] if key == "vel" else b[key] for b in bounds]
        assert 0.8 * min(ends) <= value <= 1.2 * max(ends), (key, value, ends)


@pytest.mark.parametrize("fault, reason", [("stale", "stale lowstate"), ("tilt", "base tilted"),
                                           ("joint", "joint FL_calf_joint")])
def test_dds_fault_puts_the_robot_in_damping_mode(dds, fault, reason):
    run = retried(lambda: rehearse(POLICY, [0.0, 0.0, 0.0], 4.0, fault=fault, fault_at=2.0),
                  expected=rf"^2\.\d+ s: {re.escape(reason)}")
    assert run.deploy_rc == 3, run.deploy_out + run.sim_out
    assert "damping mode at 2." in run.deploy_out and reason in run.deploy_out, run.deploy_out
    if fault != "stale":  # damping from 2 s to the end of the 4 s run, and the 1 s after it
        assert damping_commands(run) > 400, run.sim_out


def ctrl_c_after(seconds: float) -> Rehearsal:
    """deploy_go2 against the stand-in, Ctrl-C after `seconds`."""
    sim, _ = start_stand_in(["--policy", str(POLICY), "--seconds", "60"])
    try:
        deploy = subprocess.Popen([sys.executable, str(SCRIPTS / "deploy_go2.py"), "--policy", str(POLICY),
                                   "--net", "lo", "--seconds", "60"], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, preexec_fn=own_core("deploy"))
        deadline = time.monotonic() + 60
        first = deploy.stdout.readline()  # printed once the controller and DDS are up
        assert "go2_sata at 200 Hz on lo" in first and time.monotonic() < deadline
        time.sleep(seconds)
        deploy.send_signal(signal.SIGINT)
        out = first + deploy.communicate(timeout=30)[0]
        return Rehearsal(sim_out="", deploy_out=out, deploy_rc=deploy.returncode)
    finally:
        sim.kill()


def test_dds_ctrl_c_damps_then_exits_with_timing(dds):
    run = retried(lambda: ctrl_c_after(2.0), expected="Ctrl-C")
    assert run.deploy_rc == 0, run.deploy_out
    assert "safety: damping mode at" in run.deploy_out and "Ctrl-C" in run.deploy_out
    assert "loop timing:" in run.deploy_out


def test_rehearsal_puts_the_stand_in_and_the_controller_on_different_cores():
    if own_core("sim") is None:
        pytest.skip("one core: nothing to pin")
    show = [sys.executable, "-c", "import os; print(sorted(os.sched_getaffinity(0)))"]
    cores = [subprocess.run(show, capture_output=True, text=True, preexec_fn=own_core(p)).stdout for p in ("sim", "deploy")]
    assert cores[0] != cores[1] and all(c.count(",") == 0 for c in cores), cores
