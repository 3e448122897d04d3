"""The evaluation protocol's rollout and table: fixed commands, a fixed ground, one batch, per-robot figures.

For each terrain, `robots` robots per command for `seconds`, one non-zero command component at a time (all
commands in one batch). The rough ground is the protocol's own (`PROTOCOL_GROUND`): the task's heightfield in
the graded layout (every slope of its range in even steps, up and down, a fifth of the tiles smooth, as the
training's mix) from a fixed ground seed, and each command's robots spread over all of its tiles in turn. The
protocol's seed then draws only the robots (their randomization and where on their tile they start), not the
ground. Per robot: the tracking error of the commanded component over the last 80 % of the rollout, whether it
fell (flipped, or base below 0.12 m for 1 s after standing), when it stood up (base above 0.2 m; the rollout's
length if never), its mean |torque|, and whether the joint-limit termination ended its episode (a robot it resets
lies down and stands up again, so its tracking error counts the stand-up; 0 throughout in a world without that
termination). Every figure is a mean over robots and is printed with the half-width of its 95 % interval.
"""

import time

import numpy as np
import torch

from legged_gym.evaluation.rollout import Falls, Observer, run_policy
from legged_gym.metrics.falls import STAND_HEIGHT
from legged_gym.metrics.intervals import half_width_95

COMMANDS = [(0.0, 0, 0), (0.5, 0, 0), (1.0, 0, 0), (1.5, 0, 0), (0, -0.3, 0), (0, 0.3, 0), (0, 0, -1.0), (0, 0, 1.0)]
SCORED_FRACTION = 0.8  # tracking is scored over the last 8 s of 10


class Tracking(Observer):
    """Per robot: when it stood up, the tracking error of its commanded component over the scored part, its
    mean |torque|, and whether the joint-limit termination ended its episode."""

    def __init__(self, commands: torch.Tensor, axis: np.ndarray, seconds: float):
        n = len(commands)
        self.commands, self.axis, self.seconds = commands.numpy(), axis, seconds
        self.stand_time = np.full(n, seconds)
        self.err_sum, self.err_n, self.torque_sum, self.steps = np.zeros(n), 0, np.zeros(n), 0
        self.limit_ended = np.zeros(n, dtype=bool)

    def after(self, env, t, actions, rewards, dones):
        height = env.base_height.numpy()
        self.stand_time = np.where((height > STAND_HEIGHT) & (self.stand_time == self.seconds) & (t > 0.5), t,
                                   self.stand_time)
        achieved = torch.stack([env.base_lin_vel[:, 0], env.base_lin_vel[:, 1], env.base_ang_vel[:, 2]], 1).numpy()
        if t >= self.seconds * (1 - SCORED_FRACTION):
            self.err_sum += np.abs(achieved - self.commands)[np.arange(len(height)), self.axis]
            self.err_n += 1
        self.torque_sum += env.actuator.tau.abs().mean(1).numpy()
        self.limit_ended |= env.termination_flags["joint_limit"].numpy()
        self.steps += 1
        return False


def rollout(env, policy, robots: int, seconds: float) -> dict:
    """Per-robot figures for one terrain, each (len(COMMANDS), robots); all commands in one batch."""
    commands = torch.tensor(COMMANDS, dtype=torch.float32).repeat_interleave(robots, 0)
    env.set_fixed_commands(commands)
    axis = np.argmax(np.abs(np.array(COMMANDS)), 1).repeat(robots)  # the zero command scores vx
    falls, track = Falls(env), Tracking(commands, axis, seconds)
    run_policy(env, policy, seconds, [falls, track], desc=f"{env.cfg.terrain.mesh_type}, {env.num_envs} robots")

    def per(x):
        return np.asarray(x, dtype=np.float64).reshape(len(COMMANDS), robots)

    return {"err": per(track.err_sum / max(track.err_n, 1)), "fall": per(falls.detector.fallen),
            "stand": per(track.stand_time), "torque": per(track.torque_sum / track.steps),
            "limit_ended": per(track.limit_ended), "cell": cells(env, robots)}


def cells(env, robots: int) -> np.ndarray:
    """(len(COMMANDS), robots) labels of what the protocol sets for each robot: its command and its tile (the
    nearest tile centre to its spawn origin), or its command alone where some tile has a single robot of it."""
    centres = np.asarray(env.terrain.tile_centres)
    origins = env.env_origins.numpy()[:, None, :]
    tile = np.argmin(((origins - centres[None]) ** 2).sum(-1), 1).reshape(len(COMMANDS), robots)
    command = np.arange(len(COMMANDS))[:, None].repeat(robots, 1)
    both = command * len(centres) + tile
    return both if np.unique(both, return_counts=True)[1].min() >= 2 else command


TERRAINS = (("flat", "plane"), ("rough", "heightfield"))


# the rough ground, the same for every seed and policy: every slope and surface of the task's terrain, each
# command's robots on every tile in turn (64 tiles: one robot a tile for each block of 64 robots)
PROTOCOL_GROUND = ["terrain.layout=graded", "terrain.seed=1", "terrain.spawn=every_tile"]


def protocol_overrides(mesh_type: str) -> list[str]:
    """The env of one terrain's rollout: that terrain, the protocol's ground, and no episode ending within it."""
    return [f"terrain.mesh_type={mesh_type}", *PROTOCOL_GROUND, "env.episode_length_s=1000"]


def run_protocol(make, robots: int, seconds: float) -> dict:
    """Both terrains' figures; `make(mesh_type)` returns (env, policy) with robots x len(COMMANDS) envs."""
    results = {}
    for i, (name, terrain) in enumerate(TERRAINS, 1):
        start = time.perf_counter()
        env, policy = make(terrain)
        results[name] = rollout(env, policy, robots, seconds)
        print(f"[{i}/{len(TERRAINS)}] {name}: {env.num_envs} robots x {seconds:g} s in "
              f"{time.perf_counter() - start:.0f} s", flush=True)
    return results


def report(results: dict) -> str:
    """The per-command table (each figure the mean over that command's robots; `+-` the 95 % half-width of
    its tracking error), then the five figures' intervals, then their machine-readable line."""
    lines = [f"{'terrain':8}{'command (vx, vy, yaw)':>24}{'err':>8}{'+-':>7}{'falls':>8}{'stand s':>9}{'|tau|':>8}"
             f"{'limit ends':>11}"]
    for terrain, r in results.items():
        for i, c in enumerate(COMMANDS):
            lines.append(f"{terrain:8}{str(tuple(float(x) for x in c)):>24}{r['err'][i].mean():>8.3f}"
                         f"{half_width_95(r['err'][i], r['cell'][i]):>7.3f}{r['fall'][i].mean():>8.3f}{r['stand'][i].mean():>9.2f}"
                         f"{r['torque'][i].mean():>8.2f}{r['limit_ended'][i].mean():>11.3f}")
    lines += [interval_line(results), eval_line(results)]
    return "\n".join(lines)


FORMATS = {"flat_vx_err": ".3f", "rough_vx_err": ".3f", "fall_rate": ".3f", "stand_up_s": ".2f", "yaw_err": ".3f"}


def eval_line(results: dict) -> str:
    """The protocol's machine-readable last line: the five figures the bars judge."""
    m = summary(results)
    return "eval: " + " ".join(f"{key}={m[key]:{fmt}}" for key, fmt in FORMATS.items())


def interval_line(results: dict) -> str:
    """The five figures' 95 % half-widths over robots, in the eval line's format: `figure +- this`."""
    h = intervals(results)
    robots = sum(r["err"].size for r in results.values())
    return ("ci95: " + " ".join(f"{key}={h[key]:{fmt}}" for key, fmt in FORMATS.items())
            + f" (+- over {robots} robots)")


def pooled_over_seeds(runs: list) -> dict:
    """One protocol result of every robot of `runs` (one result per seed, each with as many robots): every
    figure is a mean over robots, so `summary` of this is the mean of the runs' summaries."""
    return {terrain: {key: np.concatenate([run[terrain][key] for run in runs], axis=1) for key in runs[0][terrain]}
            for terrain in runs[0]}


def seed_spread(seeds: list, runs: list) -> str:
    """One line: each of the five figures' lowest and highest value over the seeds."""
    figures = [summary(run) for run in runs]
    ranges = " ".join(f"{key}={min(f[key] for f in figures):.3f}-{max(f[key] for f in figures):.3f}"
                      for key in figures[0])
    return f"over seeds {','.join(map(str, seeds))}: {ranges}"


def figure_samples(results: dict) -> dict:
    """The five figures the bars judge as (per-robot samples, their cells): vx error on each terrain (the four
    vx commands), falls and stand-up over everything, yaw error over the two yaw commands on both terrains."""
    def on(terrains, key, idx):
        offset = {t: i * 10 ** 6 for i, t in enumerate(results)}  # a terrain's cells are its own
        return (np.concatenate([results[t][key][idx].ravel() for t in terrains]),
                np.concatenate([results[t]["cell"][idx].ravel() + offset[t] for t in terrains]))

    return {"flat_vx_err": on(["flat"], "err", slice(0, 4)), "rough_vx_err": on(["rough"], "err", slice(0, 4)),
            "fall_rate": on(results, "fall", slice(None)), "stand_up_s": on(results, "stand", slice(None)),
            "yaw_err": on(results, "err", slice(6, 8))}


def summary(results: dict) -> dict:
    """The five figures: each the mean of its robots' samples."""
    return {key: float(samples.mean()) for key, (samples, _) in figure_samples(results).items()}


def intervals(results: dict) -> dict:
    """The half-width of each figure's 95 % interval over its robots, within the cells the protocol sets."""
    return {key: half_width_95(samples, strata) for key, (samples, strata) in figure_samples(results).items()}
