"""Fit a hung Go2's joints and latency to an excitation log with `mujoco.sysid`.

The model: the export's Go2 (or another MJCF of it, `--model`) hung (`model.hung_spec`), its joint model per joint
type as `sysid.Parameter`s whose modifiers write the MjSpec, and the loop's latency, which the rollout applies to
the logged torque. The log is cut into CHUNK_S pieces; each is replayed open loop from its measured first state
with the torque the robot requested (the soft hold's feedback is in it), delayed and averaged over each physics
step so that the residual moves smoothly with the latency. The residual: measured minus predicted q and dq at
every tick, each divided by the encoders' noise. Gauss-Newton (MuJoCo's least squares, all chunks and finite-difference
columns in one batched rollout) from the default model: the export's joint model at the middle of its trained
latency; first on every COARSE_EVERY-th chunk (a quarter of the cost per iteration, most of the way), then on
all of them. The last `holdout_s` of the log is never fitted: the residual there, before and after, says whether
the fitted model predicts the robot.

Intervals: from the Jacobian at the optimum (`sysid.calculate_intervals`), simultaneous 95 % (Bonferroni over
the parameters: all of them inside at once, not each in 19 of 20 fits), and widened by the residual's
correlation of the errors within a chunk (a chunk's first velocity, measured with noise, runs through it): the
chunk-clustered sandwich estimate of each parameter's variance over the one that counts every tick as
independent, where it is larger.
"""

import io
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import mujoco
import mujoco.minimize
import mujoco.rollout
import numpy as np
from mujoco import sysid
from tqdm import tqdm

from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.identify.model import (FIT_DT, JOINT_TYPES, QUANTITIES, JointModel, Layout,
                                              export_scene, hung_spec, set_joint_values)
from legged_gym.deploy.identify.stand_log import StandLog
from legged_gym.deploy.spec import trained_latency_ms
from legged_gym.utils.errors import ConfigError

CHUNK_S = 0.5
HOLDOUT_S = 12.0
BOUNDS = {"damping": (0.0, 5.0), "friction_loss": (0.0, 3.0), "armature": (1e-4, 0.2),
          "motor_strength": (0.5, 1.5), "latency": (0.0, 0.04)}
FD_EPS = 1e-6  # finite-difference step, relative above 1: far over the converged solver's noise
XTOL = 1e-3  # a step this small moved the cost by under 1e-4 of itself on 60 s of log
MAX_ITER = 25  # on the coarse chunks; each iteration's cost is one rollout per parameter and chunk
COARSE_EVERY = 4  # the fit converges on every 4th chunk, then polishes on all of them
FINE_ITER = 8
AT_BOUND = 1e-3  # of the bound's range
MAX_REL_INTERVAL = 0.5


@dataclass
class Chunks:
    """Tick index where each chunk starts, and the ticks per chunk (its first tick is its initial state)."""
    train: np.ndarray
    heldout: np.ndarray
    ticks: int


def chunks(log: StandLog, chunk_s: float = CHUNK_S, holdout_s: float = HOLDOUT_S) -> Chunks:
    n = int(round(chunk_s / log.tick_dt))
    lead = int(np.ceil(BOUNDS["latency"][1] / log.tick_dt)) + 1  # ticks whose torque lands in the first chunk
    split = len(log.t) - int(round(holdout_s / log.tick_dt))
    return Chunks(np.arange(lead, split - n + 1, n), np.arange(split, len(log.t) - n + 1, n), n)


def parameters(spec: dict, values: JointModel) -> sysid.ParameterDict:
    """The fit's parameters at `values` (clipped to BOUNDS), each with its MjSpec modifier; the latency has
    none: the rollout delays the torque by it."""
    names = spec["joint_names"]
    params = sysid.ParameterDict()
    for kind in JOINT_TYPES:
        for quantity in QUANTITIES:
            lo, hi = BOUNDS[quantity]
            params.add(sysid.Parameter(
                f"{kind}_{quantity}", np.clip(values.values[kind][quantity], lo, hi), lo, hi,
                modifier=lambda s, p, k=kind, qty=quantity: set_joint_values(s, names, k, qty, float(p.value[0]))))
    params.add(sysid.Parameter("latency", np.clip(values.latency_s, *BOUNDS["latency"]), *BOUNDS["latency"]))
    return params


def joint_model(params: sysid.ParameterDict) -> JointModel:
    values = {k: {q: float(params[f"{k}_{q}"].value[0]) for q in QUANTITIES} for k in JOINT_TYPES}
    return JointModel(values, float(params["latency"].value[0]))


def delayed_torque(tick_t: np.ndarray, tau: np.ndarray, delay: float, starts: np.ndarray, steps: int,
                   h: float) -> np.ndarray:
    """(chunks, steps, joints) the mean over each physics step of the torque requested at `tick_t`, landing
    `delay` later and held until the next lands: the integral of that staircase, differenced."""
    lands = tick_t + delay
    area = np.vstack([np.zeros(tau.shape[1]), np.cumsum(tau[:-1] * np.diff(lands)[:, None], axis=0)])
    edges = starts[:, None] + h * np.arange(steps + 1)[None]
    k = np.clip(np.searchsorted(lands, edges, side="right") - 1, 0, None)
    integral = area[k] + tau[k] * (edges - lands[k])[..., None]
    return np.diff(integral, axis=1) / h


def at_ticks(state: np.ndarray, ticks_t: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """The rollout's `columns` (state rows start with their time) linearly interpolated at `ticks_t`."""
    times = state[:, 0]
    i = np.clip(np.searchsorted(times, ticks_t), 1, len(times) - 1)
    w = ((ticks_t - times[i - 1]) / (times[i] - times[i - 1]))[:, None]
    return state[i - 1][:, columns] * (1 - w) + state[i][:, columns] * w


def slope_weights(step: float) -> np.ndarray:
    """The weights on q at ticks -2..2 that sum to p(0) - p(-step), p the quartic through them (`step` in ticks)."""
    ticks = np.arange(-2, 3)
    at_step_back = [np.prod([(-step - u) / (i - u) for u in ticks if u != i]) for i in ticks]
    return (ticks == 0) - np.array(at_step_back)


@dataclass
class Problem:
    """One log's fit: the chunks as sysid trajectories, and the rollout and residual the fit runs on them."""
    log: StandLog
    noise: EncoderNoise
    scene: mujoco.MjSpec
    layout: Layout
    cuts: Chunks
    dt: float = FIT_DT
    threads: int = field(default_factory=lambda: os.cpu_count() or 1)

    @classmethod
    def of(cls, log: StandLog, noise: EncoderNoise, chunk_s: float, holdout_s: float, model: Path, dt: float):
        scene = hung_spec(model, dt)
        motors = {a.target for a in scene.actuators}
        missing = [n for n in log.spec["joint_names"] if scene.joint(n) is None or n not in motors]
        if missing:
            raise ConfigError(f"{model} has no joint with a motor named {', '.join(missing)}: give an MJCF of the Go2 "
                              "with deploy.json's joint names.")
        return cls(log, noise, scene, Layout.of(scene.compile(), log.spec["joint_names"]),
                   chunks(log, chunk_s, holdout_s), dt)

    @property
    def q_scale(self) -> float:
        """[rad] q's weight: not the encoder's noise but the chunk's first velocity's, integrated over the
        mean time into the chunk, which dominates a correct model's q error."""
        return float(np.hypot(self.noise.q_std, self.noise.dq_std * self.cuts.ticks * self.log.tick_dt / 2))

    def first_velocity(self, s: int) -> np.ndarray:
        """A chunk's first dq: the measured one and the one q implies, weighted by their noise. What q implies is
        the model's own velocity: MuJoCo's step moves q by `dt` x the new velocity, so a state's velocity is q's
        slope over the step that ended at it, (q(t) - q(t - dt)) / dt, q between ticks from the quartic through
        the five ticks around t. At a step of the tick (a simulator's log at its own step) that is the backward
        difference, exact; at a short one, q's derivative half a step back. A first velocity off by the encoders'
        0.05 rad/s biases the fit (a lighter rotor forgets it sooner: armature 1 % low on 60 s); q's centred
        derivative is not the model's velocity: at a 5 ms step it biased a latency by 0.4 ms."""
        log = self.log
        tick = (log.t[s + 2] - log.t[s - 2]) / 4
        weights = slope_weights(self.dt / tick) / self.dt
        implied = weights @ log.q[s - 2:s + 3]
        var_implied, var_measured = float(weights @ weights) * self.noise.q_std ** 2, self.noise.dq_std ** 2
        return (implied * var_measured + log.dq[s] * var_implied) / (var_measured + var_implied)

    @property
    def steps(self) -> int:
        return int(round(self.cuts.ticks * self.log.tick_dt / self.dt))

    def trajectories(self, starts: np.ndarray) -> list:
        model, log, n = self.scene.compile(), self.log, self.cuts.ticks
        columns = [("q", len(self.layout.qadr), sysid.SignalType.CustomObs),
                   ("dq", len(self.layout.dadr), sysid.SignalType.CustomObs)]
        out = []
        for s in starts:
            qpos, qvel = np.zeros(model.nq), np.zeros(model.nv)
            qpos[self.layout.qadr], qvel[self.layout.dadr] = log.q[s], self.first_velocity(s)
            initial = sysid.create_initial_state(model, qpos, qvel)
            initial[0] = log.t[s]
            measured = sysid.TimeSeries.from_custom_map(log.t[s + 1:s + n], np.hstack([log.q, log.dq])[s + 1:s + n],
                                                        columns)
            control = sysid.TimeSeries(log.t[s:s + n], log.tau[s:s + n])
            out.append(sysid.SystemTrajectory(model, control, measured, initial, None))
        return out

    def rollout_fn(self, starts: np.ndarray):
        """sysid's custom rollout: each finite-difference column's latency applied to the logged torque."""
        log, h, steps, act = self.log, self.dt, self.steps, self.layout.actuators
        chunk_t = log.t[starts]

        def rollout(models, datas, control_signal, initial_states, param_dicts, **_):
            ctrl = np.zeros((len(models), steps, models[0].nu))
            per_column = len(starts)
            for column, params in enumerate(param_dicts):
                torque = delayed_torque(log.t, log.tau, float(params["latency"].value[0]), chunk_t, steps, h)
                ctrl[column * per_column:(column + 1) * per_column][..., act] = torque
            state, _ = mujoco.rollout.rollout(list(models), list(datas), np.stack(initial_states), ctrl)
            return [sysid.SystemTrajectory(m, c, sysid.TimeSeries(s[:, 0], np.zeros((steps, 0))), x0,
                                           sysid.TimeSeries(s[:, 0], s))
                    for m, c, x0, s in zip(models, control_signal, initial_states, state)]
        return rollout

    def residual_of(self, measured: sysid.TimeSeries, state: np.ndarray) -> tuple[np.ndarray, sysid.TimeSeries]:
        columns = np.concatenate([1 + self.layout.qadr, 1 + len(self.layout.qadr) + self.layout.dadr])
        predicted = at_ticks(state, measured.times, columns)
        scale = np.repeat([self.q_scale, self.noise.dq_std], len(self.layout.qadr))
        return ((measured.data - predicted) / scale).ravel(), sysid.TimeSeries(measured.times, predicted,
                                                                               measured.signal_mapping)

    def residual_fn(self, starts: np.ndarray):
        """(x, params) -> ([residual], predicted, measured), as sysid.optimize calls it; x one column or many."""
        chunk_trajectories, rollout = self.trajectories(starts), self.rollout_fn(starts)

        def modify(params, predicted, measured, model, return_pred_all, state):
            residual, prediction = self.residual_of(measured, state)
            return residual, prediction, measured

        def residual(x, params):
            r, predicted, measured = sysid.model_residual(
                x, params, lambda p: sysid.apply_param_modifiers(p, self.scene), chunk_trajectories,
                modify_residual=modify, custom_rollout=rollout, n_threads=self.threads, resample_true=False)
            if x.ndim > 1:  # model_residual lays out (tick, column x chunk): regroup as (chunk x tick, column)
                r = r.T.reshape(x.shape[1], -1).T
            return [r], predicted, measured
        return residual



@dataclass
class Estimate:
    name: str
    value: float
    interval: float  # 95 % half-width
    bounds: tuple
    start: float

    @property
    def at_bound(self) -> bool:
        lo, hi = self.bounds
        return min(self.value - lo, hi - self.value) <= AT_BOUND * (hi - lo)

    @property
    def identified(self) -> bool:
        return (not self.at_bound and bool(np.isfinite(self.interval))
                and self.interval <= MAX_REL_INTERVAL * abs(self.value))


@dataclass
class Residuals:
    """Held-out RMS of measured minus predicted q [rad] and dq [rad/s], default model and fitted; `ratio`, the
    fitted over the default of the noise-weighted residual's norm (what the fit minimizes)."""
    q_before: float
    q_after: float
    dq_before: float
    dq_after: float
    ratio: float


@dataclass
class FitResult:
    estimates: list
    residuals: Residuals
    fitted: JointModel
    default: JointModel
    heldout: dict  # "t", "measured", "default", "fitted": (ticks, 2 x joints) over the held-out chunks
    iterations: int
    wall_s: float
    chunk_s: float
    holdout_s: float
    widening: np.ndarray  # per parameter, the intervals' factor for the errors' correlation within a chunk
    model: Path  # the MJCF whose links the fit's joints move
    dt: float  # [s] its physics step in the replays

    def estimate(self, name: str) -> Estimate:
        return next(e for e in self.estimates if e.name == name)


def chunk_robust_factor(jac: np.ndarray, r: np.ndarray, chunks: int) -> np.ndarray:
    """Per parameter, how much wider the chunk-clustered (sandwich) standard error is than the one that counts
    every tick as independent, at least 1: errors within a chunk are correlated (its first state, measured
    with noise, runs through it), across chunks they are not."""
    h_inv = np.linalg.pinv(jac.T @ jac)
    s2 = float(r @ r) / (r.size - jac.shape[1])
    scores = np.einsum("cri,cr->ci", jac.reshape(chunks, -1, jac.shape[1]), r.reshape(chunks, -1))
    robust = h_inv @ (scores.T @ scores) @ h_inv
    return np.sqrt(np.maximum(np.diag(robust) / (s2 * np.diag(h_inv)), 1.0))


def progress_bar(total: int, show: bool):
    """A bar over the optimizer's iterations, and the callback that moves it (both stages on one bar)."""
    bar = tqdm(total=total, desc="fit", unit="iter", disable=not show)
    done = [0]

    def stage(desc: str):
        done[0] = bar.n
        bar.set_description(desc)

        def callback(trace):
            bar.update(min(done[0] + len(trace), bar.total) - bar.n)
            bar.set_postfix(cost=f"{trace[-1].objective:.4g}")
        return callback
    return bar, stage


def optimize(problem: Problem, start: sysid.ParameterDict, starts: np.ndarray, max_iter: int, callback):
    residual = problem.residual_fn(starts)
    params, _ = sysid.optimize(start, residual, optimizer="mujoco", verbose=False, max_iters=max_iter,
                               eps=FD_EPS, xtol=XTOL, x_scale="jac", iter_callback=callback,
                               output=io.StringIO())  # the bar reports progress; the optimizer's lines would not
    return params, residual


def intervals(problem: Problem, params: sysid.ParameterDict, residual) -> tuple[np.ndarray, np.ndarray]:
    """Simultaneous 95 % half-widths at the optimum, widened for the errors' correlation within a chunk; and
    each parameter's widening."""
    x = params.as_vector()
    lo, hi = params.get_bounds()

    def vectorized(xs):
        return residual(xs, params)[0][0]
    r = vectorized(x.reshape(-1, 1))
    jac, _ = mujoco.minimize.jacobian_fd(vectorized, x.reshape(-1, 1), r, FD_EPS, 0,
                                         [lo.reshape(-1, 1), hi.reshape(-1, 1)])
    params.update_from_vector(x)
    _, half = sysid.calculate_intervals([r.ravel()], jac, alpha=0.05 / len(x))
    widening = chunk_robust_factor(jac, r.ravel(), len(problem.cuts.train))
    return half * widening, widening


def predict(problem: Problem, starts: np.ndarray, joints: JointModel) -> tuple[np.ndarray, np.ndarray]:
    """(ticks, 2 x joints) predicted q and dq at the chunks' ticks, and the noise-weighted residual."""
    params = parameters(problem.log.spec, joints)
    r, predicted, _ = problem.residual_fn(starts)(params.as_vector(), params)
    return np.vstack([p.data for p in predicted]), r[0]


def heldout(problem: Problem, default: JointModel, fitted: JointModel) -> tuple[Residuals, dict]:
    starts, n, joints = problem.cuts.heldout, problem.cuts.ticks, len(problem.layout.qadr)
    ticks = (starts[:, None] + np.arange(1, n)[None]).ravel()
    log = problem.log
    measured = np.hstack([log.q, log.dq])[ticks]
    before, r_before = predict(problem, starts, default)
    after, r_after = predict(problem, starts, fitted)

    def rms(pred, cols):
        return float(np.sqrt(np.mean((measured[:, cols] - pred[:, cols]) ** 2)))
    q, dq = slice(0, joints), slice(joints, 2 * joints)
    residuals = Residuals(rms(before, q), rms(after, q), rms(before, dq), rms(after, dq),
                          float(np.linalg.norm(r_after) / np.linalg.norm(r_before)))
    return residuals, {"t": log.t[ticks], "measured": measured, "default": before, "fitted": after,
                       "chunk_ticks": n - 1}


def default_model(spec: dict) -> JointModel:
    """The model a policy was trained on: the export's joint model at the middle of its trained latency."""
    return JointModel.nominal(spec, float(np.mean(trained_latency_ms(spec))) / 1e3)


def fit(log: StandLog, noise: EncoderNoise = EncoderNoise(), chunk_s: float = CHUNK_S,
        holdout_s: float = HOLDOUT_S, max_iter: int = MAX_ITER, progress: bool = True,
        model: Optional[Path] = None, dt: float = FIT_DT) -> FitResult:
    """The log's joints and latency on `model`'s links (default: the export's scene), its physics stepped at `dt`
    (a simulator's log: its own step)."""
    started = time.monotonic()
    model = Path(model or export_scene(log.export_dir, log.spec))
    problem = Problem.of(log, noise, chunk_s, holdout_s, model, dt)
    default = default_model(log.spec)
    initial = parameters(log.spec, default).move_off_bounds()  # a start at a bound can stall there
    bar, stage = progress_bar(max_iter + FINE_ITER, progress)
    try:
        coarse, _ = optimize(problem, initial, problem.cuts.train[::COARSE_EVERY], max_iter, stage("fit, coarse"))
        params, residual = optimize(problem, coarse, problem.cuts.train, FINE_ITER, stage("fit, all chunks"))
        iterations = bar.n
    finally:
        bar.close()
    half, widening = intervals(problem, params, residual)
    estimates = [Estimate(p.name, float(p.value[0]), float(w), (float(p.min_value[0]), float(p.max_value[0])),
                          float(p0.value[0])) for p, p0, w in zip(params.values(), initial.values(), half)]
    fitted = joint_model(params)
    residuals, trajectories = heldout(problem, default, fitted)
    return FitResult(estimates, residuals, fitted, default, trajectories, iterations,
                     time.monotonic() - started, chunk_s, holdout_s, widening, model, dt)
