"""A robot profile: one Go2's identified joints and latency, as identify_go2.py writes them, and reading one back
with a one-line error for a file that is not one (docs/identification.md, "The profile").

    {"kind": "legged_gym.robot_profile", "format_version": 1, "robot": "go2",
     "grouping": "joint_type", "joint_groups": {"hip": [names], "thigh": [...], "calf": [...]},
     "joints": {"hip": {"damping": {"value", "interval95", "unit", "identified", "at_bound"}, "friction_loss",
                        "armature", "motor_strength"}, "thigh": ..., "calf": ...},
     "latency": {"value", "interval95", "unit": "ms", "identified", "at_bound"},
     "fit": {...}, "log": {...}, "created", "versions"}
"""

import json
import math
from pathlib import Path

from legged_gym.robots import go2
from legged_gym.utils.errors import ConfigError

KIND = "legged_gym.robot_profile"
FORMAT_VERSION = 1
JOINT_TYPES = ("hip", "thigh", "calf")
QUANTITIES = ("damping", "friction_loss", "armature", "motor_strength")
ESTIMATE_KEYS = ("value", "interval95", "unit", "identified", "at_bound")
REQUIRED = ("robot", "grouping", "joint_groups", "joints", "latency", "fit", "log")


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _check_estimate(entry, where: str, path) -> None:
    if not isinstance(entry, dict) or any(k not in entry for k in ESTIMATE_KEYS):
        raise ConfigError(f"{path}: {where} lacks one of {', '.join(ESTIMATE_KEYS)}; write the profile again "
                          "with identify_go2.py.")
    if not _number(entry["value"]) or not (_number(entry["interval95"]) or entry["interval95"] is None):
        raise ConfigError(f"{path}: {where}'s value and interval95 must be numbers; write the profile again "
                          "with identify_go2.py.")


def check_profile(profile, path) -> dict:
    """The profile itself, or a one-line ConfigError naming what is wrong and the fix."""
    if not isinstance(profile, dict) or profile.get("kind") != KIND:
        raise ConfigError(f"{path} is not a robot profile (its 'kind' is not '{KIND}'): give the JSON that "
                          "identify_go2.py wrote.")
    version = profile.get("format_version")
    if version != FORMAT_VERSION:
        raise ConfigError(f"{path} is robot profile format {version}; this code reads format {FORMAT_VERSION}. "
                          "Fit the log again with identify_go2.py.")
    missing = [k for k in REQUIRED if k not in profile]
    if missing:
        raise ConfigError(f"{path} lacks {', '.join(missing)}; write the profile again with identify_go2.py.")
    joints = profile["joints"]
    for kind in JOINT_TYPES:
        if not isinstance(joints, dict) or not isinstance(joints.get(kind), dict):
            raise ConfigError(f"{path}: joints lacks the joint type '{kind}'; write the profile again with "
                              "identify_go2.py.")
        for quantity in QUANTITIES:
            _check_estimate(joints[kind].get(quantity), f"joints.{kind}.{quantity}", path)
    _check_estimate(profile["latency"], "latency", path)
    return profile


def load_profile(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"no robot profile at {path}: identify_go2.py writes one from an excitation log.")
    try:
        profile = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ConfigError(f"{path} is not JSON ({str(err).splitlines()[0]}): give the profile identify_go2.py "
                          "wrote.") from None
    return check_profile(profile, path)


def write_profile(path, profile: dict) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(check_profile(profile, path), indent=2))
    return path


def joint_values(profile: dict, joint_names, quantity: str) -> list[float]:
    """One of QUANTITIES as one fitted value per joint of `joint_names` (each joint its type's value)."""
    return [float(profile["joints"][go2.part(name)][quantity]["value"]) for name in joint_names]


def latency_ms(profile: dict) -> float:
    """The loop's fitted actuation latency [ms]."""
    return float(profile["latency"]["value"])

