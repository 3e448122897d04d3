"""A run log replayed in MuJoCo: the same export from the log's first reading, through the log's modes and
commands, tick for tick; then the robot and the simulation side by side, the sim-to-real gap of that run as a
markdown table to paste into an issue.

The simulation starts from the first tick's joint angles and base orientation, at the lowest base height where
nothing touches the floor, in `world` (sim2sim.WORLDS: the Go2 as built by default). Each tick runs what the
robot side ran in the log's mode: damping mode with the logged kd, or the policy (started where the log's
started, with the safety layer's soft start) on the logged command. Both sides are measured alike
(`side_figures`), over the policy's ticks from `SKIP_S` after it started: the estimator's vx and the gyroscope's
yaw rate against the command (the robot knows no other velocity), the motors' torque (lowstate's tau_est; the
simulation's applied torque), the peak joint speed over its Hill limit, whether the base tipped past the safety
layer's tilt, and, where the log has foot forces, each foot's share of ticks in contact and touchdowns per second.
"""

from pathlib import Path

import mujoco
import numpy as np

from legged_gym.deploy.actuators import MotorCommand
from legged_gym.deploy.controller import Controller
from legged_gym.deploy.export import start_qpos
from legged_gym.deploy.observation import projected_gravity
from legged_gym.deploy.robot_loop import Loop
from legged_gym.deploy.run_log import RunLog
from legged_gym.deploy.safety import SafetyCfg, SafetyLayer
from legged_gym.deploy.sim2sim import foot_forces, load_world, read_sensors
from legged_gym.deploy.spec import load_spec
from legged_gym.deploy.unitree import SDK_LEGS
from legged_gym.robots.go2 import QDOT_LIMIT
from legged_gym.utils.errors import ConfigError

SKIP_S = 2.0  # [s] after the policy started: standing up
CONTACT_N = 10.0  # [N] a foot force above this is a foot on the ground
MIN_AIR_S = 0.02  # [s] a foot in the air at least this long before it touches down: a step


def simulate(log: RunLog, export_dir: Path, world: str = "robot") -> dict:
    """The log's run in MuJoCo: per tick, the series `side_figures` reads."""
    if not log.ticks:
        raise ConfigError("the run log has no ticks: nothing to replay.")
    controller = Controller(export_dir)
    spec = controller.spec
    model = load_world(export_dir, spec, world)
    data = mujoco.MjData(model)
    names = spec["joint_names"]
    qadr, dadr = [model.joint(n).qposadr[0] for n in names], [model.joint(n).dofadr[0] for n in names]
    first = log.ticks[0]
    data.qpos[:] = start_qpos(model, names, np.asarray(first["q"]), first["quat"])
    mujoco.mj_forward(model, data)
    loop = Loop(controller, None, SafetyLayer(SafetyCfg(), spec), None, lockstep=True)
    feet, bound = [model.body(f"{leg}_foot").id for leg in SDK_LEGS], np.asarray(spec["actuator"]["torque_bound"])
    out = {k: [] for k in ("mode", "command", "velocity_estimate", "gyro", "tau_est", "dq", "quat", "foot_force")}
    for tick in log.ticks:
        state = read_sensors(model, data, qadr, dadr)
        if tick["mode"] == "policy" and loop.mode != "policy":
            loop.start_policy(state, tick["t"])
        if tick["mode"] == "policy":
            motors, acted = loop.motor_command(state, tick["t"], np.asarray(tick["command"]))
        else:
            motors, acted = MotorCommand(np.zeros(len(names)), np.asarray(tick["kd"])), False
        data.ctrl[:] = motors.torque(data.qvel[dadr], bound)
        for name, value in (("mode", tick["mode"]), ("command", tick["command"]), ("gyro", state.gyro),
                            ("velocity_estimate", controller.velocity_estimate.copy() if acted else None),
                            ("tau_est", data.ctrl.copy()), ("dq", state.qdot), ("quat", state.quat),
                            ("foot_force", foot_forces(model, data, feet))):
            out[name].append(value)
        mujoco.mj_step(model, data)
    return out


def log_series(log: RunLog) -> dict:
    """The robot's side of the table, from its log."""
    names = ("command", "velocity_estimate", "gyro", "tau_est", "dq", "quat", "foot_force")
    return {"mode": [tick["mode"] for tick in log.ticks], **{n: [tick.get(n) for tick in log.ticks] for n in names}}


def side_figures(series: dict, dt: float, qdot_limit: np.ndarray, max_tilt_deg: float) -> dict:
    """One side's figures over its policy ticks from SKIP_S on (module docstring)."""
    policy = np.array([m == "policy" for m in series["mode"]])
    if not policy.any():
        raise ConfigError("the policy never ran in this log (the remote's start combination did not come).")
    start = np.flatnonzero(policy)[0] + int(round(SKIP_S / dt))
    use = policy & (np.arange(len(policy)) >= start)
    if not use.any():
        raise ConfigError(f"the policy ran under {SKIP_S:g} s in this log: too short to compare (standing up).")
    def pick(name, mask=use):
        return np.array([v for v, m in zip(series[name], mask) if m], dtype=np.float64)
    acted = np.array([e is not None for e in series["velocity_estimate"]]) & use  # the policy's own ticks
    v, cmd, gyro = pick("velocity_estimate", acted), pick("command"), pick("gyro")
    tilt = np.degrees(np.arccos(np.clip([-projected_gravity(q)[2] for q in pick("quat")], -1, 1)))
    feet = pick("foot_force") > CONTACT_N
    return {"vx_err": np.abs(v[:, 0] - pick("command", acted)[:, 0]).mean(),
            "yaw_err": np.abs(gyro[:, 2] - cmd[:, 2]).mean(),
            "tau_mean": np.abs(pick("tau_est")).mean(), "qdot_ratio": (np.abs(pick("dq")) / qdot_limit).max(),
            "fell": bool((tilt > max_tilt_deg).any()), "duty": feet.mean(0), "touchdowns": touchdown_rate(feet, dt),
            "has_feet": bool(pick("foot_force").any()), "seconds": use.sum() * dt}


def touchdown_rate(in_contact: np.ndarray, dt: float, min_air_s: float = MIN_AIR_S) -> float:
    """Touchdowns per foot per second, (ticks, feet) contact flags: a foot lands after at least min_air_s in the
    air (shorter gaps are the force flickering about CONTACT_N while it stands)."""
    landings = 0
    for foot in in_contact.T:
        edges = np.flatnonzero(np.diff(foot.astype(int)))  # the last tick before each change
        starts = np.concatenate([[-1], edges])
        runs = np.diff(np.concatenate([starts, [len(foot) - 1]]))  # each run's length, in ticks
        values = foot[starts + 1]
        landings += int(np.sum(~values[:-1] & (runs[:-1] * dt >= min_air_s)))
    return landings / (in_contact.shape[1] * len(in_contact) * dt)


def replay_table(log: RunLog, export_dir: Path, world: str = "robot") -> str:
    """The markdown table: robot (the log) and simulation (its replay in `world`)."""
    spec = load_spec(export_dir)
    dt = spec["control"]["sim_dt"]
    qdot_limit = np.resize(spec["actuator"].get("qdot_limit", QDOT_LIMIT), 12)  # per leg: hip, thigh, calf
    tilt = SafetyCfg().max_tilt_deg
    robot = side_figures(log_series(log), dt, qdot_limit, tilt)
    sim = side_figures(simulate(log, export_dir, world), dt, qdot_limit, tilt)
    rows = [("vx tracking error [m/s] (estimator's vx)", "{vx_err:.3f}"),
            ("yaw tracking error [rad/s]", "{yaw_err:.3f}"),
            ("mean \\|tau\\| [N m]", "{tau_mean:.2f}"), ("peak \\|qdot\\| / Hill limit", "{qdot_ratio:.2f}"),
            ("tipped past the safety tilt", "{fell}")]
    lines = [f"replay of {log.metadata.get('argv', '?')} ({log.metadata.get('task', '?')}, "
             f"{robot['seconds']:.1f} s of policy from {SKIP_S:g} s after it started; simulation: {world} world)",
             "", "| | robot (log) | simulation |", "|---|---|---|"]
    lines += [f"| {label} | {fmt.format(**robot)} | {fmt.format(**sim)} |" for label, fmt in rows]
    if robot["has_feet"]:
        duty = lambda f: " / ".join(f"{d:.2f}" for d in f["duty"])
        lines += [f"| contact share {'/'.join(SDK_LEGS)} | {duty(robot)} | {duty(sim)} |",
                  f"| steps per foot per second | {robot['touchdowns']:.2f} | {sim['touchdowns']:.2f} |"]
    events = "; ".join(f"{e['t']:.2f} s {e['kind']}: {e['text']}" for e in log.events
                       if e["kind"] in ("safety", "warning"))
    lines.append(f"| safety events in the log | {events or 'none'} | |")
    return "\n".join(lines)
