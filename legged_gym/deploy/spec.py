"""The deploy contract: an export's deploy.json, its format version, and reading it back with a clear error.

The export (`deploy/export.py`) writes it from the env's observation table, actuator and configs; the robot
side (`observation.py`, `actuators.py`, `controller.py`) reads nothing else. Format 3 added
`control.latency`: the actuation latency range the policy was trained with.
"""

import json
from pathlib import Path

from legged_gym.utils.errors import ConfigError

FORMAT_VERSION = 3


def check_format(spec: dict, where) -> None:
    version = spec.get("format_version", 1)
    if version != FORMAT_VERSION:
        raise ConfigError(f"{where} is deploy.json format {version}; this code reads format {FORMAT_VERSION}. "
                          "Export the policy again with play.py.")


def load_spec(export_dir: Path) -> dict:
    path = Path(export_dir) / "deploy.json"
    if not path.is_file():
        raise ConfigError(f"{export_dir} has no deploy.json; export a policy with play.py first.")
    spec = json.loads(path.read_text())
    check_format(spec, path)
    return spec


def latency_entry(substeps: tuple[int, int], sim_dt: float) -> dict:
    """deploy.json's `control.latency`: the range the policy was trained with, in substeps and ms."""
    return {"trained_substeps": list(substeps), "trained_ms": [round(d * sim_dt * 1e3, 3) for d in substeps],
            "meaning": "the actuation latency (sensor reading to torque at the motors, or to the PD target at the "
                       "motor driver) the policy was trained with, drawn per episode from this range; [0, 0]: "
                       "applied in the substep that read the sensors"}


def trained_latency_ms(spec: dict) -> tuple[float, float]:
    return tuple(spec["control"]["latency"]["trained_ms"])
