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
from legged_gym.deploy.rehearsal import SCRIPTS, Rehearsal, own_core, own_domain, rehearse, start_stand_in
from legged_gym.deploy.unitree import import_sdk, lowcmd_crc, sdk_motor_index
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

POLICY = pretrained_policy_dir("go2_sata_robot")  # the policy for a real Go2
LATENCY_SENSITIVE = pretrained_policy_dir("go2_sata")  # one substep of latency moves its torque out of the band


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


def within(value: float, reference: float, rel: float) -> bool:
    return abs(value - reference) <= rel * abs(reference)


# Walking is chaotic. go2_sata: rounding the lowstate to float32 moves vx by up to 4 % (deploy_mujoco's lockstep loop
# with the soft start and float32 sensors perturbed by 1e-7: vx 0.85-0.91, |tau| 6.62-6.69 over 10 runs at 1 m/s), and
# deploy_go2's soft start, which deploy_mujoco lacks, lowers mean |tau| by 4 % (6.92 -> 6.67). One substep of
# latency raises it by 22 % (8.45); go2_sata_robot's, trained for latency, by none (5.50 -> 5.02).
LOCKSTEP_REL = 0.08


def lockstep_walk(policy) -> tuple[dict, dict]:
    """6 s at 1 m/s in lockstep over DDS from lying, checked to run clean and to agree with deploy_mujoco's
    lockstep rollout; both figures."""
    run = rehearse(policy, [1.0, 0.0, 0.0], 6.0, lockstep=True)
    assert run.deploy_rc == 0, run.deploy_out
    ticks = int(re.search(r"loop timing: (\d+) ticks at 200 Hz", run.deploy_out).group(1))
    assert "no trigger" in run.deploy_out and ticks == 1401, run.deploy_out  # 6 s of torque mode, 1 s of damping
    assert "0 dropped for a bad CRC" in run.sim_out and "falls: 0 of 1 robots in 6.0 s" in run.sim_out, run.sim_out
    assert damping_commands(run) == 201  # the 1 s of damping mode that ends every run
    vx, tau = run.figure("achieved")[0], run.figure("torque |tau|")[0]
    lockstep = sim2sim.rollout(policy, [1.0, 0.0, 0.0], 6.0).figures()
    assert within(vx, lockstep["vel"][0], LOCKSTEP_REL), (vx, lockstep["vel"][0])
    assert within(tau, lockstep["tau_mean"], LOCKSTEP_REL), (tau, lockstep["tau_mean"])
    return {"vx": vx, "tau_mean": tau}, lockstep


def test_dds_lockstep_rehearsal_walks_the_robot_policy_at_1_mps_as_deploy_mujoco(dds):
    rehearsed, _ = lockstep_walk(POLICY)
    assert rehearsed["vx"] >= 0.8, rehearsed


def test_dds_lockstep_stand_in_applies_each_lowcmd_in_the_step_it_arrives(dds):
    _, lockstep = lockstep_walk(LATENCY_SENSITIVE)
    # a stand-in that applied each lowcmd one physics step late would be latency 1, which the band excludes
    latency_1 = sim2sim.rollout(LATENCY_SENSITIVE, [1.0, 0.0, 0.0], 6.0, latency_substeps=1).figures()
    assert not within(latency_1["tau_mean"], lockstep["tau_mean"], LOCKSTEP_REL), latency_1["tau_mean"]


def trip_time(deploy_out: str) -> float:
    return float(re.search(r"safety: damping mode at ([\d.]+) s", deploy_out).group(1))


@pytest.mark.parametrize("fault, reason", [("stale", "stale lowstate"), ("tilt", "base tilted"),
                                           ("joint", "joint FL_calf_joint")])
def test_dds_fault_puts_the_robot_in_damping_mode_when_it_happens(dds, fault, reason):
    run = rehearse(POLICY, [0.0, 0.0, 0.0], 4.0, fault=fault, fault_at=2.0, lockstep=True)
    assert run.deploy_rc == 3, run.deploy_out + run.sim_out
    assert reason in run.deploy_out and 2.0 <= trip_time(run.deploy_out) <= 2.01, run.deploy_out
    # damping mode from 2 s to the end of the 4 s run, and the 1 s after it; once lowstate is stale, deploy_go2
    # sends by the wall clock, and a starved stand-in may drop some of those
    assert abs(damping_commands(run) - 600) <= (100 if fault == "stale" else 2), run.sim_out


def ctrl_c_after(seconds: float) -> Rehearsal:
    """deploy_go2 against the stand-in, both in lockstep, Ctrl-C after `seconds` of the wall clock."""
    both = ["--policy", str(POLICY), "--domain", str(own_domain()), "--seconds", "600", "--lockstep"]
    sim, first_sim = start_stand_in(both)
    try:
        deploy = subprocess.Popen([sys.executable, str(SCRIPTS / "deploy_go2.py"), *both, "--net", "lo"],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                  preexec_fn=own_core("deploy"))
        first = deploy.stdout.readline()  # printed once the controller and DDS are up
        assert "go2_sata_robot at 200 Hz on lo" in first, first
        time.sleep(seconds)
        deploy.send_signal(signal.SIGINT)
        out = first + deploy.communicate(timeout=60)[0]
        sim.send_signal(signal.SIGINT)
        return Rehearsal(first_sim + sim.communicate(timeout=30)[0], out, deploy.returncode)
    finally:
        sim.kill()


def test_dds_ctrl_c_damps_for_a_second_then_exits_with_timing(dds):
    run = ctrl_c_after(3.0)
    assert run.deploy_rc == 0, run.deploy_out
    assert "safety: damping mode at" in run.deploy_out and "Ctrl-C" in run.deploy_out, run.deploy_out
    assert "loop timing:" in run.deploy_out
    # lockstep: 1 s is 200 ticks, or 201 as t - t_ctrl_c > 1 s rounds at the tick Ctrl-C came
    assert damping_commands(run) in (200, 201), run.sim_out


def test_dds_real_time_rehearsal_talks_over_dds(dds):
    # real time on a loaded CPU may trip the safety layer (late ticks are latency; README, Deploy on a Go2): this
    # checks the two processes talk at 200 Hz, not that the robot walks
    run = rehearse(POLICY, [0.0, 0.0, 0.0], 2.0)
    assert run.deploy_rc in (0, 3), run.deploy_out
    assert "loop timing:" in run.deploy_out and "safety:" in run.deploy_out, run.deploy_out
    received = int(re.search(r"lowcmd: (\d+) received", run.sim_out).group(1))
    assert received >= 500 and "0 dropped for a bad CRC" in run.sim_out, run.sim_out  # 2 s of torque, 1 s of damping


def test_rehearsal_puts_the_stand_in_and_the_controller_on_different_cores():
    if own_core("sim") is None:
        pytest.skip("one core: nothing to pin")
    show = [sys.executable, "-c", "import os; print(sorted(os.sched_getaffinity(0)))"]
    cores = [subprocess.run(show, capture_output=True, text=True, preexec_fn=own_core(p)).stdout for p in ("sim", "deploy")]
    assert cores[0] != cores[1] and all(c.count(",") == 0 for c in cores), cores
