"""An excitation run's log as the fit reads it: the excitation's ticks (lowstate q, dq and the lowcmd torque at
each) and what names the log (the file's hash, the export, when and where it ran)."""

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from legged_gym.deploy.identify.synthetic import EXCITE_MODE
from legged_gym.deploy.run_log import open_run
from legged_gym.deploy.spec import load_spec
from legged_gym.utils.errors import ConfigError

MIN_SECONDS = 8.0  # the fit's training and held-out seconds need at least this much excitation


@dataclass
class StandLog:
    t: np.ndarray  # (ticks,) [s]
    q: np.ndarray  # (ticks, joints) [rad], deploy.json's joint order
    dq: np.ndarray  # [rad/s]
    tau: np.ndarray  # [N m] the torque each lowcmd requested
    export_dir: Path
    spec: dict
    identity: dict

    @property
    def tick_dt(self) -> float:
        return float(np.median(np.diff(self.t)))


def longest_run(mask: np.ndarray) -> slice:
    """The longest stretch of consecutive True (a trigger ends the excitation; a log may hold more than one)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    starts, ends = edges[::2], edges[1::2]
    best = int(np.argmax(ends - starts))
    return slice(int(starts[best]), int(ends[best]))


def read_stand_log(path: Path, policy=None) -> StandLog:
    if not Path(path).is_file():
        raise ConfigError(f"no run log at {path}: excite_go2.py prints its log's path at the end of a run.")
    log, export_dir = open_run(path, policy)
    excite = np.array([tick.get("mode") == EXCITE_MODE for tick in log.ticks], dtype=bool)
    if not excite.any():
        raise ConfigError(f"{path} has no excitation ticks (mode '{EXCITE_MODE}'): record one with excite_go2.py.")
    run = longest_run(excite)
    t = log.t[run]
    if t[-1] - t[0] < MIN_SECONDS:
        raise ConfigError(f"{path} has {t[-1] - t[0]:.1f} s of excitation, under the fit's {MIN_SECONDS:g} s: "
                          "run excite_go2.py for longer (up to 60 s).")
    if np.any(log.series("kd")[run] != 0):
        raise ConfigError(f"{path}'s excitation sent kd > 0, which the fit does not model: record it again with "
                          "excite_go2.py.")
    identity = {"path": str(Path(path).resolve()), "sha256": hashlib.sha256(Path(path).read_bytes()).hexdigest(),
                "started": log.metadata.get("started", ""), "host": log.metadata.get("host", ""),
                "export": str(export_dir), "deploy_json_sha256": log.metadata.get("deploy_json_sha256", ""),
                "excitation_s": round(float(t[-1] - t[0]), 3), "complete": log.complete}
    return StandLog(t, log.series("q")[run], log.series("dq")[run], log.series("tau")[run], Path(export_dir),
                    load_spec(export_dir), identity)
