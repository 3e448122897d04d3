"""Run robustness scenarios on a policy in batches, with their success rates and safety figures.

Each condition of a scenario is `trials` robots; conditions that need the same
env overrides share one batch. Robots stand on flat ground, settle 2 s with a
zero command, then the scenario's phase runs. A robot fails, unless its
scenario says otherwise, if it falls (flipped, or its base below 0.12 m for
1 s), the task ends its episode (e.g. a joint held beyond its limit, the base
touching the ground) or its simulation diverges or blows up unflagged (the base
below the floor or faster than 10 m/s): a blow-up is a failure, never a success. The safety
figures cover the phase: mean |tau|, peak |tau| over the motor bound, peak
|qdot| over the Go2's joint-velocity limits, peak mechanical power sum
|tau qdot|, peak base acceleration and the share of robots that hit a hard
joint limit.
"""

import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import torch

from legged_gym.evaluation.conditions import latency_overrides
from legged_gym.evaluation.rollout import Falls, Observer, run_policy
from legged_gym.evaluation.scenarios import SCENARIOS
from legged_gym.robots.go2 import QDOT_LIMIT
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import LOG_ROOT, PRETRAINED_ROOT

STANDING = ["terrain.mesh_type=plane", "init_state.standing_fraction=1.0", "init_state.joint_scale_range=[1,1]",
            "env.episode_length_s=1000"]
LIMIT_HIT_RAD = 0.01  # a joint this close to (or beyond) its hard limit has hit it
BLOWN_UP_MPS = 10.0  # [m/s] no Go2 base moves this fast by itself
OWN_LATENCY = ("latency", "joint_dynamics")  # scenarios that set the latency themselves: run at 0 only
REPORT = LOG_ROOT / "robustness" / "robustness.md"  # where --all writes unless --out names a file


@dataclass
class ConditionResult:
    label: str
    success: float
    key: str
    value: float
    safety: dict
    trace: dict  # the condition's first robot over the phase: t, height, per-leg mean |tau|, its onset


class SafetyMeter:
    """Running peaks of the safety figures, per robot."""

    def __init__(self, env):
        n = env.num_envs
        self.bound = torch.from_numpy(env.sim.torque_bound).float()
        self.qdot_limit = torch.tensor(QDOT_LIMIT).repeat(env.num_actions // 3)
        self.lo, self.hi = env.dof_limits[:, 0] + LIMIT_HIT_RAD, env.dof_limits[:, 1] - LIMIT_HIT_RAD
        self.peaks = {k: torch.zeros(n) for k in ("tau_ratio", "qdot_ratio", "power_w", "base_acc")}
        self.limit_hit = torch.zeros(n, dtype=torch.bool)
        self.tau_sum, self.steps = torch.zeros(n), torch.zeros(n)
        self.last_v = None

    def update(self, env, active: torch.Tensor) -> None:
        """Peaks of this step over the `active` robots (a robot whose episode ended was reset: its state
        after that is not the disturbance's)."""
        tau, qdot = env.actuator.tau, env.dof_vel
        v = torch.from_numpy(env.sim.qvel[:, 0:3]).float()
        acc = (v - self.last_v).norm(dim=1) / env.step_dt if self.last_v is not None else torch.zeros(len(v))
        self.last_v = v
        for key, value in (("tau_ratio", (tau.abs() / self.bound).amax(1)),
                           ("qdot_ratio", (qdot.abs() / self.qdot_limit).amax(1)),
                           ("power_w", (tau * qdot).abs().sum(1)), ("base_acc", torch.nan_to_num(acc))):
            self.peaks[key] = torch.where(active, torch.maximum(self.peaks[key], value), self.peaks[key])
        self.limit_hit |= active & ((env.dof_pos <= self.lo) | (env.dof_pos >= self.hi)).any(1)
        self.tau_sum += torch.where(active, tau.abs().mean(1), 0.0)
        self.steps += active.float()

    def figures(self, robots: np.ndarray) -> dict:
        out = {k: float(v.numpy()[robots].max()) for k, v in self.peaks.items()}
        out["limit_hits"] = float(self.limit_hit.numpy()[robots].mean())
        steps = self.steps.numpy()[robots]
        out["tau_mean"] = float(self.tau_sum.numpy()[robots].sum() / max(steps.sum(), 1.0))
        return out


def blown_up(env) -> np.ndarray:
    """(n,) robots whose state is no longer physical though MuJoCo did not flag it: the base below the
    floor or faster than BLOWN_UP_MPS (a robot squeezed between floor and ceiling can be launched)."""
    speed = np.linalg.norm(env.sim.qvel[:, 0:3], axis=1)
    return (env.base_height.numpy() < 0.0) | ~(speed < BLOWN_UP_MPS)


class Phase(Observer):
    """The scenario's command and disturbance before each step; after each step of its phase (t > 0), what it
    scores: ended episodes, the safety peaks, heights, positions, per-leg |tau|, vx error and reward."""

    def __init__(self, scenario, env):
        self.scenario, self.meter, n = scenario, SafetyMeter(env), env.num_envs
        self.ended, self.reward, self.commands = np.zeros(n, dtype=bool), np.zeros(n), None
        self.heights, self.xs, self.legs, self.times, self.vx_err = [], [], [], [], []

    def before(self, env, t, obs):
        n = env.num_envs
        self.commands = np.zeros((n, 3)) if t < 0 else self.scenario.commands(t, n)
        env.set_fixed_commands(torch.from_numpy(self.commands).float(), observe=False)  # seen from the next step
        if t >= 0:
            self.scenario.disturb(env, t)

    def after(self, env, t, actions, rewards, dones):
        if t > 0:
            self.ended |= dones.numpy() & ~env.time_out_buf.numpy() | env.diverged.numpy() | blown_up(env)
            self.meter.update(env, torch.from_numpy(~self.ended))
            self.scenario.measure(env, t)
            self.heights.append(env.base_height.numpy().copy())
            self.xs.append(env.base_pos[:, 0].numpy().copy())
            self.legs.append(env.actuator.tau.abs().reshape(env.num_envs, -1, 3).mean(2).numpy())
            self.times.append(t)
            self.vx_err.append(np.abs(env.base_lin_vel[:, 0].numpy() - self.commands[:, 0]))
            self.reward += rewards.numpy()
        return False


def run_batch(scenario, env, policy, conditions: list[dict], trials: int, seed: int) -> list[ConditionResult]:
    """One batch of robots (`trials` per condition) through settle and phase."""
    n = env.num_envs
    merged = {f"{key}_per_robot": np.repeat(np.asarray([c[key] for c in conditions]), trials, axis=0)
              for key in conditions[0] if key not in ("label", "overrides")}
    scenario.setup(env, merged, np.random.default_rng(seed))
    falls, phase = Falls(env), Phase(scenario, env)
    run_policy(env, policy, scenario.duration_s, [falls, phase], start=-scenario.settle_s,
               desc=f"{scenario.name}, {n} robots")
    record = {"height": np.stack(phase.heights), "x": np.stack(phase.xs), "vx_err": np.stack(phase.vx_err),
              "reward": phase.reward, "fallen": falls.detector.fallen, "ended": phase.ended}
    succeeded, legs = scenario.success(record), np.stack(phase.legs)
    results = []
    for i, condition in enumerate(conditions):
        robots = np.arange(i * trials, (i + 1) * trials)
        sub = {k: (v[:, robots] if v.ndim == 2 else v[robots]) for k, v in record.items()}
        key, value = scenario.key_figure(sub)
        first = robots[0]
        # copies: a view of one robot would keep the whole batch's arrays alive as long as the result (robustness
        # --all kept every policy's and ran out of memory)
        trace = {"t": np.array(phase.times), "height": record["height"][:, first].copy(),
                 "tau_leg": legs[:, first].copy(), "onset": float(getattr(scenario, "onset", np.zeros(n))[first])}
        results.append(ConditionResult(condition["label"], float(succeeded[robots].mean()), key, value,
                                       phase.meter.figures(robots), trace))
    return results


def run_scenario(scenario, make, trials: int, seed: int) -> list[ConditionResult]:
    """All conditions of a scenario; `make(num_envs, overrides)` returns (env, policy)."""
    groups: dict[tuple, list[dict]] = {}
    for condition in scenario.conditions():
        groups.setdefault(tuple(condition["overrides"]), []).append(condition)
    results = []
    for overrides, conditions in groups.items():
        env, policy = make(trials * len(conditions), [*STANDING, *overrides])
        results += run_batch(scenario, env, policy, conditions, trials, seed)
    return results


def solver_settings(env) -> str:
    o = env.sim.model.opt
    return (f"solver: {mujoco.mjtSolver(o.solver).name.removeprefix('mjSOL_')} iterations={o.iterations} ls_iterations={o.ls_iterations} "
            f"tolerance={o.tolerance:g} timestep={o.timestep:g} s")


def table(results: dict[str, list[ConditionResult]]) -> str:
    w = max([22, *(len(r.label) + 2 for rows in results.values() for r in rows)])  # joint_dynamics' labels are long
    lines = [f"{'scenario':20}{'condition':{w}}{'success':>8}  {'key figure':24}{'|tau|':>7}{'tau/bound':>10}"
             f"{'qdot/lim':>9}{'power W':>9}{'acc m/s2':>9}{'lim hits':>9}"]
    for name, rows in results.items():
        for r in rows:
            s = r.safety
            lines.append(f"{name:20}{r.label:{w}}{r.success:>8.3f}  {f'{r.key}={r.value:.3f}':24}"
                         f"{s['tau_mean']:>7.2f}{s['tau_ratio']:>10.2f}{s['qdot_ratio']:>9.2f}{s['power_w']:>9.0f}{s['base_acc']:>9.1f}"
                         f"{s['limit_hits']:>9.2f}")
    return "\n".join(lines)


def summary_line(results: dict[str, list[ConditionResult]]) -> str:
    """`robustness: <scenario>=<success over all its robots> ...` in the order run."""
    return "robustness: " + " ".join(f"{name}={np.mean([r.success for r in rows]):.3f}"
                                     for name, rows in results.items())


def selected(scenarios: str, trials: int) -> list[str]:
    """The scenario names of a comma-separated list, checked; ConfigError on an unknown one or no trials."""
    names = [n.strip() for n in scenarios.split(",") if n.strip()]
    unknown = [n for n in names if n not in SCENARIOS]
    if unknown or not names:
        raise ConfigError(f"Unknown scenario(s) {', '.join(unknown) or '(none given)'}; choose from {', '.join(SCENARIOS)}.")
    if trials < 1:
        raise ConfigError(f"--trials must be at least 1, got {trials}.")
    return names


def latencies(latency_ms) -> list[float]:
    """The milliseconds of a comma-separated list, each a whole number of substeps (ConfigError otherwise)."""
    try:
        values = [float(v) for v in str(latency_ms).split(",") if v.strip()]
    except ValueError:
        raise ConfigError(f"--latency_ms takes comma-separated milliseconds, e.g. 0,15; got '{latency_ms}'.") from None
    for ms in values:
        latency_overrides(ms)  # a clear error for one that is not a whole number of substeps
    return values or [0.0]


def run_suite(source, settings, names: list[str], latency_ms: list[float], trials: int, seed: int,
               log=print, robot=()) -> tuple[dict, str]:
    """Every scenario's results at every latency (keyed "<scenario>", or "<scenario>@15ms" for a latency other
    than 0) for one policy, and the solver settings they ran at. `settings(num_envs)` gives the EnvSettings;
    `robot`, overrides of the robot simulated (a profile's joints), come before a scenario's own."""
    from legged_gym.evaluation.policies import load
    from legged_gym.evaluation.report import latency_key
    runs = [(name, ms) for ms in latency_ms for name in names if ms == 0 or name not in OWN_LATENCY]
    results, solver = {}, ""
    for i, (name, ms) in enumerate(runs, 1):
        def make(num_envs, overrides, late=latency_overrides(ms)):  # a scenario's own latency comes after, and wins
            nonlocal solver
            env, policy = load(source, settings(num_envs), [*late, *robot, *overrides])[:2]
            solver = solver_settings(env)
            return env, policy
        start, key = time.perf_counter(), latency_key(name, ms)
        results[key] = run_scenario(SCENARIOS[name](), make, trials, seed)
        rate = sum(r.success for r in results[key]) / len(results[key])
        log(f"[{i}/{len(runs)}] {key}: success {rate:.3f} ({time.perf_counter() - start:.0f} s)")
    return results, solver


def run_all(settings, names: list[str], latency_ms: list[float], trials: int, seed: int, out: Path,
            command: str, log=print) -> Path:
    """The suite on every shipped policy (resources/policies/*/deploy.json): the report at `out`, its figures
    beside it."""
    from legged_gym.deploy.spec import load_spec
    from legged_gym.evaluation import figures
    from legged_gym.evaluation.policies import PolicySource
    from legged_gym.evaluation.report import write_report
    start = time.perf_counter()
    shipped = sorted(p for p in PRETRAINED_ROOT.glob("*") if (p / "deploy.json").is_file())
    if not shipped:
        raise ConfigError(f"No shipped policy in {PRETRAINED_ROOT}; run one with --policy or --load_run.")
    per_policy, solver = {}, ""
    for folder in shipped:
        log(f"== {folder.name}")
        per_policy[folder.name], solver = run_suite(PolicySource(folder.name, folder), settings, names, latency_ms,
                                                    trials, seed, log)
        log(summary_line(per_policy[folder.name]))
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    trained_ms = {f.name: load_spec(f)["control"]["latency"]["trained_ms"] for f in shipped}
    write_report(out, per_policy, solver, command, time.perf_counter() - start, trained_ms)
    joint_names = load_spec(shipped[-1])["joint_names"]
    ran = set(next(iter(per_policy.values())))
    if "single_leg_failure" in ran:
        figures.single_leg_failure(per_policy, out.with_name("robustness_single_leg_failure.png"), joint_names)
    if "side_push" in ran:
        figures.push_success(per_policy, out.with_name("robustness_side_push.png"))
    return out
