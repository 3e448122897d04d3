"""The readiness matrix: how a cell reads (walks / falls / trips, the tracking), the verdict, the machine-readable
line; a few cells on the stand-in over DDS, and on Unitree's simulator under UNITREE_MUJOCO=<checkout>."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from legged_gym.deploy.readiness import REQUIRED_MS, Cell, last_line, matrix, table, verdict
from legged_gym.deploy.rehearsal import SCRIPTS
from legged_gym.utils.runs import pretrained_policy_dir

LATENCY_SENSITIVE = pretrained_policy_dir("go2_sata")  # walks at 0 ms, trips within 2 s at 30 ms
VX = (1.0, 0.0, 0.0)


def cell(latency_ms=0.0, command=VX, fell_at=None, tripped_at=None, trigger=None, achieved=0.95, world="robot"):
    return Cell(world, latency_ms, command, fell_at, tripped_at, trigger, achieved)


def test_readiness_cell_reads_walks_falls_and_trips_in_time_order():
    assert cell().text() == "walks: 0.95, err 0.05"
    assert cell(fell_at=8.12, achieved=0.9).text() == "falls 8.1 s: 0.90, err 0.10"
    tripped = cell(fell_at=3.0, tripped_at=2.1, trigger="base tilted 62 deg (limit 60)", achieved=math.nan)
    assert tripped.text() == "trips 2.1 s (tilt), falls 3.0 s" and not tripped.walks
    joint = "joint FL_calf_joint at -3.30 rad, past its mechanical range [-2.72, -0.84]"
    assert cell(tripped_at=1.0, trigger=joint).check == "joint"


def test_readiness_cell_is_ready_when_it_walks_within_the_vx_tolerance_at_vx_commands_only():
    assert cell(achieved=0.81).ready() and not cell(achieved=0.79).ready()
    assert cell(command=(0.0, 0.0, 1.0), achieved=0.5).ready()  # a turn's tracking is reported, not required
    assert not cell(fell_at=9.0).ready()


def test_readiness_verdict_requires_every_cell_up_to_20_ms_and_reports_25_and_30():
    cells = [cell(latency) for latency in (0, 10, 20)] + [cell(30, tripped_at=1.0, trigger="base tilted")]
    assert verdict(cells) == (True, [])
    late = cell(REQUIRED_MS, command=(0.0, -0.3, 0.0), fell_at=5.0, achieved=-0.2)
    ready, failing = verdict(cells + [late])
    assert not ready and failing == [late]
    assert verdict([cell(30)]) == (False, [])  # nothing up to 20 ms: not shown ready


def test_readiness_table_has_a_row_per_latency_and_a_column_per_command_per_world():
    cells = [cell(lat, cmd, world=w) for w in ("robot", "unitree") for lat in (0, 25) for cmd in (VX, (0, 0, -1.0))]
    text = table(cells)
    assert text.count("| latency ms | vx +1 | yaw -1 |") == 2 and text.count("| 25 | walks") == 2
    assert "Unitree's simulator" in text and "the Go2 as built" in text


def test_readiness_last_line_is_one_json_object_with_every_cell():
    cells = [cell(), cell(30, tripped_at=1.2, trigger="base tilted 61 deg (limit 60)", achieved=math.nan)]
    line = last_line("go2_sata", cells)
    assert line.startswith("readiness: ") and "\n" not in line
    summary = json.loads(line.removeprefix("readiness: "))
    assert summary["ready"] and summary["policy"] == "go2_sata" and len(summary["cells"]) == 2
    assert summary["cells"][1]["check"] == "tilt" and summary["cells"][1]["achieved"] is None


def test_readiness_matrix_on_the_stand_in_tells_a_walk_from_a_trip(dds):
    # 5 s cells: the settled window is 4-5 s
    cells = matrix(LATENCY_SENSITIVE, ("robot",), (0, 30), (VX,), seconds=5.0, jobs=2)
    at_once, late = cells
    assert at_once.walks and at_once.ready() and at_once.latency_ms == 0, at_once
    assert not late.walks and late.check == "tilt" and late.tripped_at < 3.0, late


def test_readiness_script_prints_the_table_and_the_line_and_fails_an_unready_policy(dds, tmp_path):
    out = tmp_path / "readiness.md"
    run = subprocess.run([sys.executable, str(SCRIPTS / "readiness.py"), "--policy", str(LATENCY_SENSITIVE),
                          "--latencies", "30", "--commands", "1,0,0", "--seconds", "3", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 1 and "Not ready: no cell up to 20 ms" in run.stdout, run.stdout + run.stderr
    summary = json.loads(run.stdout.strip().splitlines()[-1].removeprefix("readiness: "))
    assert not summary["ready"] and summary["cells"][0]["check"] == "tilt", summary
    assert "readiness.py --policy" in out.read_text() and "| 30 | trips" in out.read_text()


def test_readiness_script_names_the_fix_for_a_folder_without_deploy_json(tmp_path):
    run = subprocess.run([sys.executable, str(SCRIPTS / "readiness.py"), "--policy", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "has no deploy.json" in run.stderr, run.stderr


def test_readiness_matrix_on_unitree_mujoco_walks_the_robot_policy_at_0_ms(dds):
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    [at_once] = matrix(pretrained_policy_dir("go2_sata_robot"), ("unitree",), (0,), (VX,), seconds=5.0, jobs=1,
                       unitree_mujoco=Path(checkout))
    assert at_once.walks and at_once.ready(), at_once


def test_readiness_on_a_profile_simulates_that_robot(dds, known_robot, tmp_path):
    from legged_gym.deploy.profile import write_profile
    for joint in known_robot["joints"].values():
        joint["damping"]["value"] = 3.0  # [N m s/rad] a Go2 with stiff joints walks slower than it is told
    stiff = write_profile(tmp_path / "stiff.json", known_robot)
    policy = pretrained_policy_dir("go2_sata_robot")
    [own] = matrix(policy, ("robot",), (0,), (VX,), seconds=5.0, jobs=1)
    [profiled] = matrix(policy, ("robot",), (0,), (VX,), seconds=5.0, jobs=1, profile=stiff)
    assert own.walks and profiled.achieved < own.achieved - 0.1, (own, profiled)


def test_readiness_script_names_the_fix_for_a_file_that_is_not_a_profile(tmp_path):
    (tmp_path / "robot.json").write_text("{}")
    run = subprocess.run([sys.executable, str(SCRIPTS / "readiness.py"), "--pretrained", "go2_sata_robot",
                          "--profile", str(tmp_path / "robot.json")], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "is not a robot profile" in run.stderr, run.stderr


def test_unitree_mujoco_on_a_profile_has_its_joints_and_motor_strength(known_robot):
    checkout = os.environ.get("UNITREE_MUJOCO")
    if not checkout:
        pytest.skip("set UNITREE_MUJOCO to a unitreerobotics/unitree_mujoco checkout to rehearse against it")
    from legged_gym.deploy.unitree_sim import unitree_scene
    model, changes = unitree_scene(Path(checkout), known_robot)
    calf, hip = model.joint("RR_calf_joint").dofadr[0], model.joint("FL_hip_joint").dofadr[0]
    assert model.dof_damping[calf] == pytest.approx(0.3) and model.dof_armature[hip] == pytest.approx(0.01)
    assert model.actuator_gear[model.actuator("FR_hip").id, 0] == pytest.approx(0.8)
    assert "the profile's joints and motor strength" in changes
