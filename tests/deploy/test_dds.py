"""The loopback rehearsal: deploy_go2.py against go2_dds_sim.py, two processes over DDS, as a robot owner runs
them; and the wire details (the SDK's motor order, the CRC the robot checks)."""

import ctypes
import os
import re
import signal
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np
import pytest

from legged_gym.deploy import sim2sim
from legged_gym.deploy.dds_sim import DDSStandIn, DelayLine, envelope_torque
from legged_gym.deploy.rehearsal import SCRIPTS, Rehearsal, own_core, own_domain, rehearse, start_stand_in
from legged_gym.deploy.replay import log_series, side_figures, simulate
from legged_gym.deploy.run_log import FLUSH_S, read_run_log
from legged_gym.deploy.safety import SafetyCfg
from legged_gym.deploy.spec import load_spec
from legged_gym.deploy.unitree import lowcmd_crc, sdk_motor_index
from legged_gym.robots import go2
from legged_gym.utils.runs import pretrained_policy_dir

POLICY = pretrained_policy_dir("go2_sata_robot")  # the policy for a real Go2
LATENCY_SENSITIVE = pretrained_policy_dir("go2_sata")  # one substep of latency moves its torque out of the band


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
    run = rehearse(policy, [1.0, 0.0, 0.0], 6.0, lockstep=True, world="training")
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


def test_dds_the_robot_policy_stands_up_on_the_go2s_joints_within_its_trained_range(dds):
    # the robot's world has the Go2's mechanical stops, not SATA's: only the policy keeps the joints in range
    run = rehearse(POLICY, [0.0, 0.0, 0.0], 3.0, lockstep=True, world="robot")
    past, joint = run.past_trained_range(POLICY)
    assert past <= SafetyCfg().joint_margin and "past its trained range" not in run.deploy_out, (past, joint)


def test_dds_lockstep_stand_in_applies_each_lowcmd_in_the_step_it_arrives(dds):
    _, lockstep = lockstep_walk(LATENCY_SENSITIVE)
    # a stand-in that applied each lowcmd one physics step late would be latency 1, which the band excludes
    latency_1 = sim2sim.rollout(LATENCY_SENSITIVE, [1.0, 0.0, 0.0], 6.0, latency_substeps=1).figures()
    assert not within(latency_1["tau_mean"], lockstep["tau_mean"], LOCKSTEP_REL), latency_1["tau_mean"]


def test_dds_lockstep_latency_applies_each_lowcmd_n_steps_late_as_deploy_mujocos_latency(dds):
    # 5 ms is one physics step: the rehearsal should then agree with deploy_mujoco's latency 1, not its latency 0
    run = rehearse(LATENCY_SENSITIVE, [1.0, 0.0, 0.0], 6.0, lockstep=True, world="training", latency_ms=5.0)
    assert "no trigger" in run.deploy_out and run.falls == 0, run.deploy_out + run.sim_out
    tau = run.figure("torque |tau|")[0]
    late = sim2sim.rollout(LATENCY_SENSITIVE, [1.0, 0.0, 0.0], 6.0, latency_substeps=1).figures()["tau_mean"]
    at_once = sim2sim.rollout(LATENCY_SENSITIVE, [1.0, 0.0, 0.0], 6.0).figures()["tau_mean"]
    assert within(tau, late, LOCKSTEP_REL) and not within(tau, at_once, LOCKSTEP_REL), (tau, late, at_once)


def test_dds_lockstep_rehearsal_with_latency_is_the_same_run_twice(dds):
    runs = [rehearse(POLICY, [1.0, 0.0, 0.0], 4.0, lockstep=True, latency_ms=20.0) for _ in range(2)]
    rows = [[r.figure(row) for row in ("achieved", "tracking error", "torque |tau|")] for r in runs]
    assert rows[0] == rows[1] and runs[0].settled.tolist() == runs[1].settled.tolist(), rows


def test_dds_delay_line_applies_the_newest_lowcmd_due_and_holds_it():
    line = DelayLine(0.010)
    line.push(0.0, "a")
    line.push(0.005, "b")
    assert line.due(0.005) is None and line.due(0.010) == "a" and line.due(0.015) == "b" and line.due(1.0) == "b"
    assert DelayLine(0.0).due(0.0) is None


def test_dds_a_profiles_stand_in_motors_apply_its_strength(sdk, known_robot):
    from types import SimpleNamespace
    sim = DDSStandIn(sdk, POLICY, [0.0, 0.0, 0.0], domain=own_domain(), lockstep=True, profile=known_robot)
    cmd = SimpleNamespace(motor_cmd=[SimpleNamespace(tau=1.0, kp=0.0, q=0.0, kd=0.0, dq=0.0)] * 20)
    strength = {"hip": 0.8, "thigh": 0.9, "calf": 1.0}
    names = load_spec(POLICY)["joint_names"]
    assert sim._motor_torques(cmd) == pytest.approx([strength[go2.part(n)] for n in names])


def test_go2_dds_sim_names_the_fix_for_a_missing_profile(tmp_path, capsys):
    from legged_gym.scripts import go2_dds_sim
    assert go2_dds_sim.main(["--policy", str(POLICY), "--profile", str(tmp_path / "go2.json")]) == 2
    assert "identify_go2.py writes one" in capsys.readouterr().err


def test_dds_stand_in_motors_keep_the_go2s_torque_speed_envelope():
    names = ["FL_hip_joint", "FL_calf_joint", "FR_calf_joint", "RL_calf_joint"]
    tau_max, qdot_max = np.array(go2.per_joint(names, go2.MOTOR_TORQUE)), np.array(go2.per_joint(names, go2.MOTOR_SPEED))
    assert tau_max.tolist() == [23.7, 45.43, 45.43, 45.43] and qdot_max.tolist() == [30.1, 15.70, 15.70, 15.70]
    tau = envelope_torque(np.array([100.0, 100.0, 100.0, -100.0]), np.array([0.0, 0.0, 7.85, 7.85]), tau_max, qdot_max)
    # standstill: the full torque (the calf's 45.43 N m, not the MJCF's 35.55); half the calf's speed limit: half the
    # torque that drives the joint along its motion, the full torque that brakes it
    assert tau == pytest.approx([23.7, 45.43, 45.43 / 2, -45.43])
    assert envelope_torque(np.array([5.0]), np.array([-20.0]), tau_max[1:2], qdot_max[1:2]) == pytest.approx([5.0])
    assert envelope_torque(np.array([5.0]), np.array([20.0]), tau_max[1:2], qdot_max[1:2]) == pytest.approx([0.0])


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
    both = ["--policy", str(POLICY), "--domain", str(own_domain()), "--seconds", "600", "--lockstep",
            "--command", "0,0,0"]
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
    # A slow or loaded CPU cannot keep 200 Hz (a 2-core Zen 1 EPYC: 161-168 Hz, compute 4.3-4.6 ms of the 5 ms) and
    # late ticks are latency that may trip the safety layer (docs/deploy.md, Deploy on a Go2). This checks that
    # deploy_go2 paces itself by the wall clock for the 2 s of torque and 1 s of damping, never faster than 200 Hz,
    # and that what it sends arrives intact; not that it keeps 200 Hz, nor that the robot walks.
    run = rehearse(POLICY, [0.0, 0.0, 0.0], 2.0)
    assert run.deploy_rc in (0, 3) and "safety:" in run.deploy_out, run.deploy_out
    timing = re.search(r"loop timing: (\d+) ticks at 200 Hz target; period mean ([\d.]+) ms", run.deploy_out)
    ticks, period_ms = int(timing.group(1)), float(timing.group(2))
    assert ticks <= 601 and abs(ticks * period_ms - 3000) <= 100, run.deploy_out
    received = int(re.search(r"lowcmd: (\d+) received", run.sim_out).group(1))
    # the stand-in queues 10 lowcmds (go2_dds_sim): one starved of CPU may miss a few
    assert ticks - received <= ticks // 50 and "0 dropped for a bad CRC" in run.sim_out, run.sim_out


# by the remote alone, in the stand-in's robot world: start, stand, walk (left stick 0.7: 1.0 m/s), turn (right
# stick -0.7: 1.0 rad/s), sticks released (stand), damping; times after deploy_go2's first lowcmd
REMOTE_DRIVE = "0:L2+A; 0.3:; 1.5:ly=0.7; 6:rx=-0.7; 9.5:; 12.5:L2+B"


def window(log, name: str, start: float, end: float) -> np.ndarray:
    t = log.t
    return log.series(name)[(t >= start) & (t < end)]


@pytest.fixture(scope="module")
def remote_drive(dds, tmp_path_factory):
    """One lockstep rehearsal of go2_sata_robot steered by REMOTE_DRIVE alone, and its run log."""
    path = tmp_path_factory.mktemp("remote") / "drive.mcap"
    run = rehearse(POLICY, None, 14.0, lockstep=True, remote=REMOTE_DRIVE, deploy_args=["--log", str(path)])
    assert run.deploy_rc == 0 and "steered by the remote" in run.deploy_out, run.deploy_out
    return run, read_run_log(run.log_path)


def test_dds_the_remote_alone_walks_turns_stands_and_damps(remote_drive):
    _, log = remote_drive
    walk = np.nanmean(window(log, "velocity_estimate", 3.5, 6.0), axis=0)
    turn = window(log, "gyro", 7.5, 9.5)[:, 2].mean()
    stand = np.nanmean(window(log, "velocity_estimate", 11.0, 12.5), axis=0)
    assert walk[0] >= 0.8 and turn >= 0.6 and np.hypot(*stand[:2]) < 0.1, (walk, turn, stand)
    modes = [tick["mode"] for tick in log.ticks]
    first_b = next(i for i, tick in enumerate(log.ticks) if "B" in tick["remote"]["buttons"])
    assert modes[first_b - 1] == "policy" and modes[first_b] == "damping"  # latched in the tick it came
    assert log.ticks[first_b]["tau"] == [0.0] * 12 and log.ticks[first_b]["kd"] == [4.0] * 12
    assert set(modes[first_b:]) <= {"damping", "ending"}


def test_dds_a_rehearsals_run_log_has_every_tick(remote_drive):
    run, log = remote_drive
    ticks = int(re.search(r"loop timing: (\d+) ticks", run.deploy_out).group(1))
    assert log.complete and len(log.ticks) == ticks, (len(log.ticks), ticks)
    assert np.allclose(np.diff(log.t), 0.005) and log.metadata["task"] == "go2_sata_robot"
    assert len(log.metadata["policy_sha256"]) == 64 and log.metadata["host"]


def test_dds_a_rehearsals_replay_agrees_with_its_log(remote_drive):
    _, log = remote_drive
    spec = load_spec(POLICY)
    qdot_limit, dt = np.asarray(spec["actuator"]["qdot_limit"]), spec["control"]["sim_dt"]
    robot = side_figures(log_series(log), dt, qdot_limit, 60.0)
    sim = side_figures(simulate(log, POLICY), dt, qdot_limit, 60.0)
    # the same world and export, tick for tick; only the lowstate's float32 rounding differs (walking is chaotic)
    assert abs(robot["vx_err"] - sim["vx_err"]) < 0.03 and abs(robot["yaw_err"] - sim["yaw_err"]) < 0.05, (robot, sim)
    assert within(sim["tau_mean"], robot["tau_mean"], LOCKSTEP_REL) and not sim["fell"] and not robot["fell"]
    assert np.abs(robot["duty"] - sim["duty"]).max() < 0.1, (robot["duty"], sim["duty"])


def test_plot_run_draws_a_rehearsals_log(remote_drive, tmp_path):
    from legged_gym.scripts import plot_run
    run, _ = remote_drive
    assert plot_run.main([str(run.log_path), "--out", str(tmp_path / "run.png")]) == 0
    assert (tmp_path / "run.png").stat().st_size > 20_000


SATA_POLICIES = ["go2_sata", "go2_sata_fast", "go2_sata_no_biomech", "go2_sata_no_growth", "go2_sata_1000",
                 "go2_sata_robot"]


@pytest.mark.parametrize("task", SATA_POLICIES)
def test_dds_shipped_sata_policy_stands_up_from_lying_with_no_trigger_on_the_robots_joint_ranges(dds, task):
    run = rehearse(pretrained_policy_dir(task), [0.0, 0.0, 0.0], 3.0, lockstep=True)  # the robot world
    assert run.deploy_rc == 0 and "no trigger" in run.deploy_out, run.deploy_out
    assert run.height >= 0.25, run.sim_out


def test_dds_a_run_log_cut_by_sigkill_opens_with_all_but_its_last_second(dds, tmp_path):
    both = ["--policy", str(POLICY), "--domain", str(own_domain()), "--seconds", "600"]
    sim, _ = start_stand_in(both)
    try:
        deploy = subprocess.Popen([sys.executable, str(SCRIPTS / "deploy_go2.py"), *both, "--net", "lo", "--log",
                                   str(tmp_path / "cut.mcap")], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, preexec_fn=own_core("deploy"))
        deploy.stdout.readline()  # the controller and DDS are up: the loop starts
        time.sleep(4.0)
        deploy.kill()
        deploy.wait(timeout=30)
        sim.send_signal(signal.SIGINT)
        sim_out = sim.communicate(timeout=30)[0]
    finally:
        sim.kill()
    sent = int(re.search(r"lowcmd: (\d+) received", sim_out).group(1))
    log = read_run_log(tmp_path / "cut.mcap")
    assert not log.complete and log.metadata["task"] == "go2_sata_robot"
    assert 0 <= sent - len(log.ticks) <= 200 * FLUSH_S + 50, (sent, len(log.ticks))  # 200 ticks a second


def test_dds_unitree_mujoco_stands_the_robot_policy_up_with_no_trigger_and_it_walks(dds):
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    run = rehearse(POLICY, [1.0, 0.0, 0.0], 6.0, unitree_mujoco=Path(checkout))  # real time: nothing else running
    assert "no trigger" in run.deploy_out, run.deploy_out + run.sim_out
    assert run.figure("achieved")[0] >= 0.5 and run.falls == 0, run.sim_out


def test_dds_unitree_mujoco_lockstep_with_latency_is_the_same_run_twice(dds):
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    runs = [rehearse(POLICY, [1.0, 0.0, 0.0], 5.0, lockstep=True, latency_ms=20.0, unitree_mujoco=Path(checkout))
            for _ in range(2)]
    assert all("lockstep, lowcmd applied 20 ms late" in r.sim_out for r in runs), runs[0].sim_out
    rows = [[r.figure(row) for row in ("achieved", "tracking error", "torque |tau|")] for r in runs]
    assert rows[0] == rows[1] and runs[0].tripped == runs[1].tripped, (rows, runs[0].tripped, runs[1].tripped)


def test_rehearsal_puts_the_stand_in_and_the_controller_on_different_cores():
    if own_core("sim") is None:
        pytest.skip("one core: nothing to pin")
    show = [sys.executable, "-c", "import os; print(sorted(os.sched_getaffinity(0)))"]
    cores = [subprocess.run(show, capture_output=True, text=True, preexec_fn=own_core(p)).stdout for p in ("sim", "deploy")]
    assert cores[0] != cores[1] and all(c.count(",") == 0 for c in cores), cores
