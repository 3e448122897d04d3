"""What a fit says: the table of values and intervals with what the data could not identify, the held-out
residuals, the robot profile (`legged_gym/deploy/profile.py`) and the figure of measured and fitted joints."""

import time

import matplotlib
import mujoco
import numpy as np

from legged_gym.deploy.identify.fit import FitResult
from legged_gym.deploy.identify.model import JOINT_TYPES, QUANTITIES, UNITS, groups
from legged_gym.deploy.identify.stand_log import StandLog
from legged_gym.deploy.profile import FORMAT_VERSION, KIND

SHOWN = {"latency": 1e3}  # printed and profiled in ms, fitted in s


def shown(name: str, value: float) -> float:
    return value * SHOWN.get(name, 1.0)


def flag(e) -> str:
    if e.at_bound:
        return "NOT IDENTIFIED: at its bound"
    if not e.identified:
        return "NOT IDENTIFIED: interval over half the value"
    return ""


def table(result: FitResult) -> list[str]:
    lines = [f"{'parameter':24s} {'start':>9s} {'fitted':>9s} {'95 % interval':>14s}  unit"]
    for e in result.estimates:
        unit = UNITS[e.name.split("_", 1)[1] if e.name != "latency" else "latency"]
        lines.append(f"{e.name:24s} {shown(e.name, e.start):9.4g} {shown(e.name, e.value):9.4g} "
                     f"{'+- ' + format(shown(e.name, e.interval), '.3g'):>14s}  {unit:10s} {flag(e)}")
    r = result.residuals
    lines += [f"held-out {result.holdout_s:g} s, RMS of measured - predicted: q {r.q_before:.4g} -> {r.q_after:.4g} "
              f"rad, dq {r.dq_before:.4g} -> {r.dq_after:.4g} rad/s (default model -> fitted); weighted residual "
              f"x {r.ratio:.3f}",
              f"fit: {result.iterations} iterations, {result.wall_s:.0f} s; intervals simultaneous 95 %, widened "
              f"x {result.widening.min():.2f}-{result.widening.max():.2f} for errors correlated within a chunk"]
    return lines


def estimate_entry(e) -> dict:
    unit = "ms" if e.name == "latency" else UNITS[e.name.split("_", 1)[1]]
    interval = shown(e.name, e.interval) if np.isfinite(e.interval) else None
    return {"value": shown(e.name, e.value), "interval95": interval, "unit": unit, "identified": e.identified,
            "at_bound": e.at_bound, "start": shown(e.name, e.start)}


def profile_of(result: FitResult, log: StandLog, noise) -> dict:
    """The robot profile (format FORMAT_VERSION) of a fit of `log`."""
    by_name = {e.name: e for e in result.estimates}
    r = result.residuals
    return {
        "kind": KIND, "format_version": FORMAT_VERSION, "robot": "go2", "grouping": "joint_type",
        "joint_groups": groups(log.spec["joint_names"]),
        "joints": {k: {q: estimate_entry(by_name[f"{k}_{q}"]) for q in QUANTITIES} for k in JOINT_TYPES},
        "latency": estimate_entry(by_name["latency"]),
        "meaning": "per joint type: viscous damping, friction loss and rotor armature of each joint, motor "
                   "strength (torque at the joint per N m requested: the actuator's gear); latency: from the "
                   "lowstate a lowcmd answers to its torque at the motors. interval95: half-width of the "
                   "simultaneous 95 % interval; identified: inside its bounds with an interval under half "
                   "the value",
        "fit": {"model": str(result.model.resolve()), "dt_s": result.dt, "heldout_s": result.holdout_s,
                "chunk_s": result.chunk_s, "iterations": result.iterations,
                "wall_s": round(result.wall_s, 1), "interval_widening": np.round(result.widening, 3).tolist(),
                "heldout_rms": {"q_default_rad": r.q_before, "q_fitted_rad": r.q_after,
                                "dq_default_rad_s": r.dq_before, "dq_fitted_rad_s": r.dq_after,
                                "weighted_ratio": r.ratio},
                "encoder_noise": {"q_std_rad": noise.q_std, "dq_std_rad_s": noise.dq_std}},
        "log": log.identity,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "versions": {"mujoco": mujoco.__version__},
    }


def figure(result: FitResult, names, path, seconds: float = 4.0):
    """Measured, default-model and fitted q of each joint over the first `seconds` of the held-out log, one
    panel per joint; each chunk starts again from its measured state (hence the default's jumps)."""
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    h = result.heldout
    keep = h["t"] <= h["t"][0] + seconds
    t = h["t"][keep] - h["t"][0]
    fig, axes = plt.subplots(4, 3, figsize=(13, 10), sharex=True)
    for j, ax in enumerate(axes.ravel()):
        ax.plot(t, h["measured"][keep, j], ".", ms=2, color="k", label="measured")
        ax.plot(t, h["default"][keep, j], color="tab:red", lw=0.8, alpha=0.7, label="default model")
        ax.plot(t, h["fitted"][keep, j], color="tab:blue", lw=1.0, label="fitted")
        ax.set_title(names[j], fontsize=9)
        ax.set_ylim(*padded(h["measured"][keep, j]))
    axes[0, 0].legend(fontsize=8, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("s into the held-out log")
    for ax in axes[:, 0]:
        ax.set_ylabel("q [rad]")
    fig.suptitle(f"held-out q: RMS {result.residuals.q_before:.3g} rad (default) -> {result.residuals.q_after:.3g} "
                 "rad (fitted)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def padded(values: np.ndarray, pad: float = 0.3) -> tuple[float, float]:
    """The measured range and a margin: the default model's prediction may leave it far behind."""
    lo, hi = float(values.min()), float(values.max())
    return lo - pad * (hi - lo), hi + pad * (hi - lo)
