"""The evaluation protocol's rollout and table: fixed commands, a fixed ground, one batch, per-robot figures.

For each terrain, each command's robots (`BLOCKS` of `robots`) for `seconds`, one non-zero command component at
a time (all commands in one batch). The rough ground is the protocol's own (`PROTOCOL_GROUND`): the task's heightfield in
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
# the five figures the bars judge, in the order and precision the eval line prints them
FORMATS = {"flat_vx_err": ".3f", "rough_vx_err": ".3f", "fall_rate": ".3f", "stand_up_s": ".2f", "yaw_err": ".3f"}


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


def rollout(env, policy, counts, seconds: float) -> dict:
    """Per-robot figures for one terrain, each a list of one array per command (`counts[i]` robots of command
    i); all commands in one batch."""
    commands = torch.repeat_interleave(torch.tensor(COMMANDS, dtype=torch.float32), torch.tensor(counts), 0)
    env.set_fixed_commands(commands)
    axis = np.argmax(np.abs(np.array(COMMANDS)), 1).repeat(counts)  # the zero command scores vx
    falls, track = Falls(env), Tracking(commands, axis, seconds)
    run_policy(env, policy, seconds, [falls, track], desc=f"{env.cfg.terrain.mesh_type}, {env.num_envs} robots")
    split = np.cumsum(counts)[:-1]

    def per(x):
        return np.split(np.asarray(x, dtype=np.float64), split)

    return {"err": per(track.err_sum / max(track.err_n, 1)), "fall": per(falls.detector.fallen),
            "stand": per(track.stand_time), "torque": per(track.torque_sum / track.steps),
            "limit_ended": per(track.limit_ended), "cell": [cells(t) for t in np.split(spawn_tiles(env), split)]}


def spawn_tiles(env) -> np.ndarray:
    """Each robot's tile: the tile centre nearest its spawn origin."""
    centres = np.asarray(env.terrain.tile_centres)
    return np.argmin(((env.env_origins.numpy()[:, None, :] - centres[None]) ** 2).sum(-1), 1)


def cells(tiles: np.ndarray) -> np.ndarray:
    """The strata of one command's robots for its interval: their tiles, which the protocol sets, where every
    tile holds two robots or more (a tile's spread is seen only then); else one stratum."""
    return tiles if np.unique(tiles, return_counts=True)[1].min() >= 2 else np.zeros_like(tiles)


TERRAINS = (("flat", "plane"), ("rough", "heightfield"))


# the rough ground, the same for every seed and policy: every slope and surface of the task's terrain, each
# command's robots on every tile in turn (64 tiles: one robot a tile for each block of 64 robots)
PROTOCOL_GROUND = ["terrain.layout=graded", "terrain.seed=1", "terrain.spawn=every_tile"]
# each command's robots in blocks of `robots` (64): more where robots differ most from one another (walking
# fast, on rough ground most), sized so that the recipe's robot policy's vx figures have 95 % intervals of
# 0.008 m/s at 1.5x the wall clock of 64 robots a command (docs/evaluation.md)
BLOCKS = {"flat": (1, 1, 2, 2, 1, 1, 1, 1), "rough": (1, 2, 4, 6, 1, 1, 1, 1)}


def robot_counts(terrain: str, robots: int) -> list[int]:
    """How many robots run each command on `terrain` ("flat" or "rough")."""
    return [blocks * robots for blocks in BLOCKS[terrain]]


def protocol_overrides(mesh_type: str) -> list[str]:
    """The env of one terrain's rollout: that terrain, the protocol's ground, and no episode ending within it."""
    return [f"terrain.mesh_type={mesh_type}", *PROTOCOL_GROUND, "env.episode_length_s=1000"]


def run_protocol(make, robots: int, seconds: float) -> dict:
    """Both terrains' figures; `make(mesh_type, num_envs)` returns (env, policy)."""
    results = {}
    for i, (name, terrain) in enumerate(TERRAINS, 1):
        start = time.perf_counter()
        counts = robot_counts(name, robots)
        env, policy = make(terrain, sum(counts))
        results[name] = rollout(env, policy, counts, seconds)
        print(f"[{i}/{len(TERRAINS)}] {name}: {env.num_envs} robots x {seconds:g} s in "
              f"{time.perf_counter() - start:.0f} s", flush=True)
    return results


def report(results: dict) -> str:
    """The per-command table (each figure the mean over that command's robots; `+-` the 95 % half-width of
    its tracking error), then the five figures' intervals, then their machine-readable line."""
    lines = [f"{'terrain':8}{'command (vx, vy, yaw)':>24}{'robots':>7}{'err':>8}{'+-':>7}{'falls':>8}{'stand s':>9}"
             f"{'|tau|':>8}{'limit ends':>11}"]
    for terrain, r in results.items():
        for i, c in enumerate(COMMANDS):
            lines.append(f"{terrain:8}{str(tuple(float(x) for x in c)):>24}{len(r['err'][i]):>7}"
                         f"{r['err'][i].mean():>8.3f}{half_width_95(r['err'][i], r['cell'][i]):>7.3f}"
                         f"{r['fall'][i].mean():>8.3f}{r['stand'][i].mean():>9.2f}{r['torque'][i].mean():>8.2f}"
                         f"{r['limit_ended'][i].mean():>11.3f}")
    lines += [interval_line(results), eval_line(results)]
    return "\n".join(lines)


def eval_line(results: dict) -> str:
    """The protocol's machine-readable last line: the five figures the bars judge."""
    m = summary(results)
    return "eval: " + " ".join(f"{key}={m[key]:{fmt}}" for key, fmt in FORMATS.items())


def interval_line(results: dict) -> str:
    """The five figures' 95 % half-widths over robots, in the eval line's format: `figure +- this`."""
    h = intervals(results)
    robots = sum(len(e) for r in results.values() for e in r["err"])
    return ("ci95: " + " ".join(f"{key}={h[key]:{fmt}}" for key, fmt in FORMATS.items())
            + f" (+- over {robots} robots)")


def pooled_over_seeds(runs: list) -> dict:
    """One protocol result of every robot of `runs` (one result per seed, each with as many robots): every
    figure is a mean of per-command means, so `summary` of this is the mean of the runs' summaries."""
    return {terrain: {key: [np.concatenate([run[terrain][key][i] for run in runs]) for i in range(len(COMMANDS))]
                      for key in runs[0][terrain]} for terrain in runs[0]}


def seed_spread(seeds: list, runs: list) -> str:
    """One line: each of the five figures' lowest and highest value over the seeds."""
    figures = [summary(run) for run in runs]
    ranges = " ".join(f"{key}={min(f[key] for f in figures):.3f}-{max(f[key] for f in figures):.3f}"
                      for key in figures[0])
    return f"over seeds {','.join(map(str, seeds))}: {ranges}"


def figure_commands(results: dict) -> dict:
    """The five figures the bars judge as the (terrain, command index) pairs they average, a command's figure
    the mean over its robots: vx error on each terrain (the four vx commands), falls and stand-up over
    everything, yaw error over the two yaw commands on both terrains."""
    def on(terrains, key, commands):
        return [(key, t, i) for t in terrains for i in commands]

    every = range(len(COMMANDS))
    return {"flat_vx_err": on(["flat"], "err", range(4)), "rough_vx_err": on(["rough"], "err", range(4)),
            "fall_rate": on(results, "fall", every), "stand_up_s": on(results, "stand", every),
            "yaw_err": on(results, "err", (6, 7))}


def summary(results: dict) -> dict:
    """The five figures: each the mean of its commands' means over their robots."""
    return {figure: float(np.mean([results[t][key][i].mean() for key, t, i in parts]))
            for figure, parts in figure_commands(results).items()}


def intervals(results: dict) -> dict:
    """The half-width of each figure's 95 % interval: its commands' robots are independent samples, so the
    variances of their means add."""
    return {figure: float(np.sqrt(sum(half_width_95(results[t][key][i], results[t]["cell"][i]) ** 2
                                      for key, t, i in parts)) / len(parts))
            for figure, parts in figure_commands(results).items()}
