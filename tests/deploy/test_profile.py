"""The robot profile: what identify_go2 writes reads back; a malformed or foreign file is a one-line error."""

import json

import pytest

from legged_gym.deploy.profile import FORMAT_VERSION, KIND, QUANTITIES, load_profile, write_profile
from legged_gym.utils.errors import ConfigError


def estimate(value=0.5):
    return {"value": value, "interval95": 0.01, "unit": "x", "identified": True, "at_bound": False}


def profile():
    return {"kind": KIND, "format_version": FORMAT_VERSION, "robot": "go2", "grouping": "joint_type",
            "joint_groups": {"hip": ["FL_hip_joint"], "thigh": ["FL_thigh_joint"], "calf": ["FL_calf_joint"]},
            "joints": {k: {q: estimate() for q in QUANTITIES} for k in ("hip", "thigh", "calf")},
            "latency": estimate(15.0), "fit": {}, "log": {"sha256": "0" * 64}}


def test_a_written_profile_reads_back(tmp_path):
    path = write_profile(tmp_path / "go2.json", profile())
    assert load_profile(path)["joints"]["calf"]["armature"]["value"] == 0.5


@pytest.mark.parametrize("break_it, words", [
    (lambda p: p.update(kind="something_else"), "is not a robot profile"),
    (lambda p: p.update(format_version=FORMAT_VERSION + 1), f"format {FORMAT_VERSION + 1}"),
    (lambda p: p.pop("latency"), "lacks latency"),
    (lambda p: p["joints"].pop("thigh"), "joint type 'thigh'"),
    (lambda p: p["joints"]["hip"]["damping"].pop("interval95"), "joints.hip.damping lacks"),
    (lambda p: p["joints"]["calf"]["motor_strength"].update(value="0.9"), "must be numbers"),
])
def test_a_malformed_profile_is_a_one_line_error(tmp_path, break_it, words):
    p = profile()
    break_it(p)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(p))
    with pytest.raises(ConfigError) as err:
        load_profile(path)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_foreign_files_are_one_line_errors(tmp_path):
    (tmp_path / "deploy.json").write_text(json.dumps({"format_version": 3, "task": "go2_sata"}))
    (tmp_path / "garbage.json").write_text("{not json")
    for name, words in (("deploy.json", "is not a robot profile"), ("garbage.json", "is not JSON"),
                        ("absent.json", "no robot profile")):
        with pytest.raises(ConfigError) as err:
            load_profile(tmp_path / name)
        assert words in str(err.value) and "\n" not in str(err.value)


def test_the_robot_world_of_a_profile_has_that_robots_joints(known_robot):
    from legged_gym.deploy.sim2sim import load_world
    from legged_gym.deploy.spec import load_spec
    from legged_gym.robots import go2
    from legged_gym.utils.runs import pretrained_policy_dir
    export = pretrained_policy_dir("go2_sata_robot")
    spec, robot = load_spec(export), known_robot
    model = load_world(export, spec, "robot", robot)
    for name in spec["joint_names"]:
        dof, kind = model.joint(name).dofadr[0], go2.part(name)
        assert model.dof_damping[dof] == pytest.approx(robot["joints"][kind]["damping"]["value"])
        assert model.dof_frictionloss[dof] == pytest.approx(robot["joints"][kind]["friction_loss"]["value"])
        assert model.dof_armature[dof] == pytest.approx(robot["joints"][kind]["armature"]["value"])
    unitree = load_world(export, spec, "robot")
    assert unitree.dof_damping[6:] == pytest.approx(go2.UNITREE_JOINT["damping"])
    with pytest.raises(ConfigError, match="use the robot world"):
        load_world(export, spec, "training", robot)
