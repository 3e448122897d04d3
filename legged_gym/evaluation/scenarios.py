"""The paper's robustness experiments as small scenarios on the batched simulation.

A scenario states its conditions (each run by `trials` robots), the command
over time, the disturbance it applies before each policy step, and how long
its phase lasts: success is no fall during the phase (see
`evaluation/robustness.py`), which runs the stated seconds past the latest
onset. Time `t` counts from the end of the 2 s standing settle. Robots
start standing on flat ground at deployment conditions (G = 1, estimated
velocity, no pushes or noise), so that SATA and position policies meet the
same disturbance. Forces go through MuJoCo's `xfrc_applied` (world frame, at
the body's centre of mass); torque bounds through the actuator's own clamp.
"""

import itertools
from dataclasses import dataclass

import numpy as np
import torch

from legged_gym.envs.base.legged_robot_config import JointDynamicsCfg
from legged_gym.evaluation.conditions import NOMINAL, latency_overrides
from legged_gym.robots import go2

GRAVITY = 9.81


class Scenario:
    name = ""
    settle_s = 2.0  # standing still before the phase
    duration_s = 6.0  # the phase, after the settle

    def conditions(self) -> list[dict]:
        """One dict per condition: its label and the env overrides it needs."""
        return [{"label": "", "overrides": []}]

    def setup(self, env, condition: dict, rng: np.random.Generator) -> None:
        """Per-robot parameters (onsets, directions) before the rollout."""

    def command(self, t: float) -> tuple[float, float, float]:
        return (0.5, 0.0, 0.0)

    def commands(self, t: float, n: int) -> np.ndarray:
        """(n, 3) commands at time t; the same for every robot unless a scenario says otherwise."""
        return np.tile(np.asarray(self.command(t), dtype=np.float64), (n, 1))

    def disturb(self, env, t: float) -> None:
        """Apply this step's disturbance (called before every policy step, t >= 0)."""

    def measure(self, env, t: float) -> None:
        """Keep a scenario's own figures (called after every policy step of the phase)."""

    def success(self, record: dict) -> np.ndarray:
        """(n,) per robot: no fall, no ended episode, no divergence in the phase."""
        return ~(record["fallen"] | record["ended"])

    def key_figure(self, record: dict) -> tuple[str, float]:
        """The scenario's own figure for one condition; `record` holds (steps, n) height and vx_err and
        (n,) reward over the phase."""
        return ("vx_err", float(record["vx_err"].mean()))


def robot_mass(env) -> np.ndarray:
    """(n,) total mass of each simulated robot [kg], randomization included."""
    return env.sim.batch.expand("body_mass").sum(1)


def overlap(t: float, dt: float, onset: np.ndarray, length: float) -> np.ndarray:
    """(n,) share of the policy step [t, t + dt) inside each robot's window [onset, onset + length), so
    that a force scaled by it delivers the window's impulse at any control rate."""
    return np.clip(np.minimum(t + dt, onset + length) - np.maximum(t, onset), 0.0, dt) / dt


def set_base_force(env, force: np.ndarray) -> None:
    """(n, 3) world-frame force on every base (zero clears it)."""
    env.sim.xfrc_applied[:, env.sim.model.body(env.cfg.asset.base_body).id, 0:3] = force


@dataclass
class SingleLegFailure(Scenario):
    """Walking at 0.5 m/s, the front-left leg's torque bound drops to 0.2 x 23.5 N m for 1 s (paper's
    single-leg-failure figure); success: no fall within 5 s of the onset."""
    name = "single_leg_failure"
    fraction: float = 0.2
    tau_end: float = go2.TAU_END
    length_s: float = 1.0
    onset_s: tuple[float, float] = (2.0, 3.0)
    duration_s: float = 8.0

    def setup(self, env, condition, rng):
        self.onset = rng.uniform(*self.onset_s, env.num_envs)
        self.nominal = env.actuator.torque_bound.clone()
        self.leg = torch.tensor([n.startswith("FL_") for n in env.joint_names])
        self.cap = self.fraction * self.tau_end

    def disturb(self, env, t):
        failing = torch.from_numpy(overlap(t, env.step_dt, self.onset, self.length_s) > 0.5)[:, None] & self.leg
        env.actuator.torque_bound = torch.where(failing, torch.minimum(self.nominal, torch.tensor(self.cap)),
                                                self.nominal.expand(env.num_envs, -1))

    def key_figure(self, record):
        return ("min_height_m", float(record["height"].min(0).mean()))


@dataclass
class SidePush(Scenario):
    """A lateral force on the base for 0.1 s, impulse m dv, standing and walking at 0.5 m/s, random side;
    success: no fall within 4 s."""
    name = "side_push"
    dvs: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 2.5)
    length_s: float = 0.1
    onset_s: tuple[float, float] = (1.0, 2.0)
    duration_s: float = 6.0

    def conditions(self):
        return [{"label": f"dv={dv} {state}", "dv": dv, "walk": state == "walking", "overrides": []}
                for state in ("standing", "walking") for dv in self.dvs]

    def setup(self, env, condition, rng):
        n = env.num_envs
        self.onset = rng.uniform(*self.onset_s, n)
        self.side = rng.choice([-1.0, 1.0], n)
        self.dv = np.asarray(condition["dv_per_robot"])
        self.walk = np.asarray(condition["walk_per_robot"])
        self.mass = robot_mass(env)

    def commands(self, t, n):
        return np.stack([0.5 * self.walk, np.zeros(n), np.zeros(n)], 1)

    def disturb(self, env, t):
        yaw = _yaw(env)
        lateral = np.stack([-np.sin(yaw), np.cos(yaw), np.zeros_like(yaw)], 1) * self.side[:, None]
        magnitude = self.mass * self.dv / self.length_s * overlap(t, env.step_dt, self.onset, self.length_s)
        set_base_force(env, lateral * magnitude[:, None])


@dataclass
class VerticalStomp(Scenario):
    """A downward force of 1x and 2x body weight on the base for 0.3 s while walking at 0.5 m/s;
    success: no fall within 4 s."""
    name = "vertical_stomp"
    weights: tuple[float, ...] = (1.0, 2.0)
    length_s: float = 0.3
    onset_s: tuple[float, float] = (1.0, 2.0)
    duration_s: float = 6.0

    def conditions(self):
        return [{"label": f"{k:g}x weight", "k": k, "overrides": []} for k in self.weights]

    def setup(self, env, condition, rng):
        self.onset = rng.uniform(*self.onset_s, env.num_envs)
        self.force = np.asarray(condition["k_per_robot"]) * robot_mass(env) * GRAVITY

    def disturb(self, env, t):
        down = -self.force * overlap(t, env.step_dt, self.onset, self.length_s)
        set_base_force(env, np.stack([np.zeros_like(down), np.zeros_like(down), down], 1))

    def key_figure(self, record):
        return ("min_height_m", float(record["height"].min(0).mean()))


@dataclass
class Slippery(Scenario):
    """Floor friction 0.2; 0.5 m/s for 3 s, then an abrupt 1.0 m/s for 3 s; success: no fall."""
    name = "slippery"
    friction: float = 0.2
    duration_s: float = 6.0

    def conditions(self):
        return [{"label": f"friction {self.friction}", "overrides": [
            f"domain_rand.friction_range=[{self.friction},{self.friction}]"]}]

    def command(self, t):
        return (0.5 if t < 3.0 else 1.0, 0.0, 0.0)

    def key_figure(self, record):
        steps = len(record["vx_err"])
        return ("vx_err_last_2s", float(record["vx_err"][-steps // 3:].mean()))


@dataclass
class LegSweep(Scenario):
    """Standing still, a backward horizontal force on the front-left foot for 0.3 s that sweeps it off
    the ground (the paper's lab test); success: no fall within 4 s."""
    name = "leg_sweep"
    force_n: float = 30.0
    length_s: float = 0.3
    onset_s: tuple[float, float] = (1.0, 2.0)
    foot: str = go2.FEET[0]
    duration_s: float = 6.0

    def setup(self, env, condition, rng):
        self.onset = rng.uniform(*self.onset_s, env.num_envs)

    def command(self, t):
        return (0.0, 0.0, 0.0)

    def disturb(self, env, t):
        yaw = _yaw(env)
        magnitude = self.force_n * overlap(t, env.step_dt, self.onset, self.length_s)
        backward = np.stack([-np.cos(yaw), -np.sin(yaw), np.zeros_like(yaw)], 1) * magnitude[:, None]
        env.sim.xfrc_applied[:, env.sim.model.body(self.foot).id, 0:3] = backward


@dataclass
class Payload(Scenario):
    """5 kg on the base against none, walking at 0.5 m/s; the key figure is the base height over the
    last 3 s, whose difference between the two is the sag (the paper's stated limitation); success: no fall."""
    name = "payload"
    mass_kg: float = 5.0
    duration_s: float = 6.0

    def conditions(self):
        return [{"label": f"{m:g} kg", "mass": m, "overrides": [
            f"domain_rand.added_mass_range=[{m},{m}]", "domain_rand.com_offset_x=[0,0]",
            "domain_rand.com_offset_y=[0,0]", "domain_rand.com_offset_z=[0,0]"]} for m in (0.0, self.mass_kg)]

    def key_figure(self, record):
        steps = len(record["height"])
        return ("height_m", float(record["height"][steps // 2:].mean()))


@dataclass
class OodSpeed(Scenario):
    """vx = 1.8 m/s for 10 s, beyond the trained range (paper Fig. 5b): cumulative task reward and
    tracking error; success: no fall."""
    name = "ood_speed"
    vx: float = 1.8
    duration_s: float = 10.0

    def command(self, t):
        return (self.vx, 0.0, 0.0)

    def key_figure(self, record):
        return ("reward", float(record["reward"].mean()))


@dataclass
class SoftTerrain(Scenario):
    """A compliant floor: the contacts' time constant raised so that a standing robot sinks about 4 cm
    (calibration in docs/results/robustness.md); 0.8 m/s for 3 m. Key figure: the feet's mean sink while in
    contact; success: no fall and 3 m covered."""
    name = "soft_terrain"
    solref: tuple[float, float] = (0.1, 1.0)
    distance_m: float = 3.0
    duration_s: float = 6.0
    feet: tuple[str, ...] = go2.FEET
    foot_radius: float = 0.022

    def conditions(self):
        tc, ratio = self.solref
        return [{"label": f"solref ({tc:g}, {ratio:g})", "overrides": [f"terrain.contact_solref=[{tc},{ratio}]"]}]

    def setup(self, env, condition, rng):
        self.ids = [env.sim.model.body(f).id for f in self.feet]
        self.start = env.base_pos[:, 0].numpy().copy()
        self.sinks = []

    def command(self, t):
        return (0.8, 0.0, 0.0)

    def measure(self, env, t):
        depth = self.foot_radius - env.sim.xpos[:, self.ids, 2]  # ground at z = 0 (the plane)
        self.sinks.append(np.where(depth > 0, depth, np.nan))

    def success(self, record):
        return super().success(record) & (record["x"].max(0) - self.start >= self.distance_m)

    def key_figure(self, record):
        return ("sink_m", float(np.nanmean(np.stack(self.sinks))))


@dataclass
class Tunnel(Scenario):
    """A ceiling at 0.30 m over 2 m of floor (low friction in place of the paper's passive wheels),
    0.5 m/s; success: out the far end within 15 s (crawling low is allowed: the fall rule does not
    apply, an ended episode or a diverged simulation still fails). Key figure: the lowest base height
    inside."""
    name = "tunnel"
    height_m: float = 0.30
    x_range: tuple[float, float] = (1.0, 3.0)
    duration_s: float = 15.0
    body_half_length: float = 0.35  # [m] base centre past the exit by this much: the whole robot is out

    def conditions(self):
        x0, x1 = self.x_range
        return [{"label": f"ceiling {self.height_m} m", "overrides": [
            f"terrain.ceiling_height={self.height_m}", f"terrain.ceiling_x=[{x0},{x1}]"]}]

    def success(self, record):
        return ~record["ended"] & (record["x"].max(0) >= self.x_range[1] + self.body_half_length)

    def key_figure(self, record):
        inside = (record["x"] >= self.x_range[0]) & (record["x"] <= self.x_range[1])
        return ("lowest_inside_m", float(record["height"][inside].min()) if inside.any() else float("nan"))


@dataclass
class Latency(Scenario):
    """Walking at 0.5 and 1.0 m/s on the nominal robot, every robot's torque (or PD target) reaching the
    motors `ms` after the state it was computed from, as on a real Go2; success: no fall and mean
    |vx - cmd| <= 0.2 m/s over the last 8 s."""
    name = "latency"
    latencies_ms: tuple[float, ...] = (0, 5, 10, 15, 20, 25, 30)
    speeds: tuple[float, ...] = (0.5, 1.0)
    max_vx_err: float = 0.2
    scored_s: float = 8.0
    duration_s: float = 10.0

    def conditions(self):
        return [{"label": f"{ms:g} ms vx={vx}", "vx": vx, "overrides": [*NOMINAL, *latency_overrides(ms)]}
                for ms in self.latencies_ms for vx in self.speeds]

    def setup(self, env, condition, rng):
        self.vx = np.asarray(condition["vx_per_robot"])

    def commands(self, t, n):
        return np.stack([self.vx, np.zeros(n), np.zeros(n)], 1)

    def _scored_vx_err(self, record) -> np.ndarray:
        steps = len(record["vx_err"])
        return record["vx_err"][-round(steps * self.scored_s / self.duration_s):].mean(0)

    def success(self, record):
        return super().success(record) & (self._scored_vx_err(record) <= self.max_vx_err)

    def key_figure(self, record):
        return ("vx_err_last_8s", float(self._scored_vx_err(record).mean()))


@dataclass
class JointDynamics(Latency):
    """Walking at 0.5 and 1.0 m/s on the nominal robot with the joints of each corner of the joint-model range
    training randomizes over (`domain_rand.joint_dynamics`: damping, friction loss, armature, motor strength),
    its middle, Unitree's own model and Unitree's with damping 2 N m s/rad, each with and without 15 ms of
    actuation latency; success: no fall and mean |vx - cmd| <= 0.2 m/s over the last 8 s."""
    name = "joint_dynamics"
    latencies_ms: tuple[float, ...] = (0, 15)

    def joint_models(self) -> dict:
        """label -> (damping, friction loss, armature, motor strength)."""
        jd = JointDynamicsCfg()
        ranges = (jd.damping_range, jd.friction_range, jd.armature_range, jd.motor_strength_range)
        models = {"corner " + "/".join(f"{v:g}" for v in corner): corner for corner in itertools.product(*ranges)}
        models["middle"] = tuple(sum(r) / 2 for r in ranges)
        unitree = (go2.UNITREE_JOINT["damping"], go2.UNITREE_JOINT["frictionloss"], go2.UNITREE_JOINT["armature"], 1.0)
        models["unitree"] = unitree
        models["unitree, damping 2"] = (2.0, *unitree[1:])
        return models

    def conditions(self):
        return [{"label": f"{ms:g} ms vx={vx} {label}", "vx": vx, "joints": joints,
                 "overrides": [*NOMINAL, *latency_overrides(ms)]}
                for ms in self.latencies_ms for label, joints in self.joint_models().items() for vx in self.speeds]

    def setup(self, env, condition, rng):
        super().setup(env, condition, rng)
        env.sim.set_joint_dynamics(np.arange(env.num_envs), np.asarray(condition["joints_per_robot"], dtype=np.float64))


def _yaw(env) -> np.ndarray:
    w, x, y, z = env.base_quat.double().numpy().T
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


SCENARIOS = {s.name: s for s in (SingleLegFailure, SidePush, VerticalStomp, SoftTerrain, Tunnel, Slippery, LegSweep,
                                  Payload, OodSpeed, Latency, JointDynamics)}
PAPER_SCENARIOS = tuple(name for name in SCENARIOS if name not in ("latency", "joint_dynamics"))  # the paper's own
