"""Figures of one run log (plot_run.py): what a person checks after a run on the robot, on one time axis.

Five panels, one PNG: the command against the estimator's velocity (vx, vy) and the gyroscope's yaw rate; each
joint's motor torque over its bound; each joint's speed over its Hill limit; the loop's period (tick to tick, by
the wall clock) as a histogram, late ticks (over 1.5x the period) counted; and the events (mode changes, safety
triggers and warnings) as vertical lines on every time axis.
"""

from pathlib import Path

import numpy as np

from legged_gym.deploy.run_log import RunLog
from legged_gym.robots.go2 import QDOT_LIMIT

LATE = 1.5  # a tick later than this many periods is late (as LoopTiming counts them)
EVENT_COLOURS = {"mode": "tab:green", "safety": "tab:red", "warning": "tab:orange"}


def plot_run(log: RunLog, spec: dict, path: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, dt = log.t, spec["control"]["sim_dt"]
    fig, axes = plt.subplots(5, 1, figsize=(11, 14), constrained_layout=True)
    _velocity(axes[0], log, t)
    bound = np.asarray(spec["actuator"]["torque_bound"])
    _per_joint(axes[1], t, log.series("tau_est") / bound, spec["joint_names"], "motor torque / its bound")
    qdot_limit = np.resize(spec["actuator"].get("qdot_limit", QDOT_LIMIT), len(bound))
    _per_joint(axes[2], t, log.series("dq") / qdot_limit, spec["joint_names"], "joint speed / its Hill limit")
    for ax in axes[:3]:
        _events(ax, log)
        ax.set_xlabel("time [s]")
    _periods(axes[3], log, dt)
    _event_list(axes[4], log)
    fig.suptitle(f"{log.metadata.get('task', '?')}: {Path(log.metadata.get('export', '?')).name}, "
                 f"{len(log.ticks)} ticks{'' if log.complete else ' (log cut short)'}")
    path = Path(path)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def _velocity(ax, log: RunLog, t: np.ndarray) -> None:
    cmd, est, gyro = log.series("command"), log.series("velocity_estimate"), log.series("gyro")
    acted = ~np.isnan(est[:, 0])
    for i, (label, colour) in enumerate((("vx [m/s]", "tab:blue"), ("vy [m/s]", "tab:purple"))):
        ax.plot(t, cmd[:, i], color=colour, ls="--", lw=1, label=f"commanded {label}")
        ax.plot(t[acted], est[acted, i], color=colour, lw=1, label=f"estimated {label}")
    ax.plot(t, cmd[:, 2], color="tab:brown", ls="--", lw=1, label="commanded yaw [rad/s]")
    ax.plot(t, gyro[:, 2], color="tab:brown", lw=0.8, alpha=0.8, label="gyroscope yaw [rad/s]")
    ax.set_ylabel("velocity")
    ax.legend(fontsize=7, ncol=3, loc="upper left")


def _per_joint(ax, t: np.ndarray, ratio: np.ndarray, names, ylabel: str) -> None:
    for j, name in enumerate(names):
        ax.plot(t, ratio[:, j], lw=0.6, label=name.replace("_joint", ""))
    for edge in (-1.0, 1.0):
        ax.axhline(edge, color="k", ls=":", lw=1)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=6, ncol=6, loc="upper left")


def _periods(ax, log: RunLog, dt: float) -> None:
    periods = np.diff(log.series("wall_s")) * 1e3
    late = int(np.sum(periods > LATE * dt * 1e3))
    ax.hist(periods, bins=60, color="tab:gray")
    ax.axvline(LATE * dt * 1e3, color="tab:red", ls="--", lw=1)
    ax.set_yscale("log")
    ax.set_xlabel("loop period, tick to tick by the wall clock [ms]")
    ax.set_ylabel("ticks")
    ax.set_title(f"{late} of {len(periods)} ticks later than {LATE:g}x the {dt * 1e3:g} ms period", fontsize=9)


def _events(ax, log: RunLog) -> None:
    for event in log.events:
        ax.axvline(event["t"], color=EVENT_COLOURS.get(event["kind"], "k"), lw=1, alpha=0.7)


def _event_list(ax, log: RunLog) -> None:
    ax.axis("off")
    lines = [f"{e['t']:7.2f} s  {e['kind']:8s} {e['text']}" for e in log.events] or ["no events"]
    ax.text(0.0, 1.0, "events (vertical lines above: green mode, red safety, orange warning)\n" + "\n".join(lines[:25]),
            va="top", family="monospace", fontsize=8)
