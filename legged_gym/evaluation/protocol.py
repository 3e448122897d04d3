"""The evaluation protocol's rollout and table: fixed commands, one batch, per-command figures.

For each terrain, `robots` robots per command for `seconds`, one non-zero
command component at a time (all commands in one batch). Per command: mean
tracking error of the commanded component over the last 80 % of the rollout,
fall rate (flipped, or base below 0.12 m for 1 s after standing), time to stand
up (base above 0.2 m; the rollout's length if never), mean |torque|, and the share of robots whose episode the
joint-limit termination ended (a robot it resets lies down and stands up again, so its tracking error counts the
stand-up; 0 throughout in a world with none, go2_sata_robot's recipe since session 39).
"""

import time

import numpy as np
import torch

from legged_gym.evaluation.rollout import Falls, Observer, run_policy
from legged_gym.metrics.falls import STAND_HEIGHT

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
    """Per-command figures for one terrain; all commands in one batch."""
    commands = torch.tensor(COMMANDS, dtype=torch.float32).repeat_interleave(robots, 0)
    env.set_fixed_commands(commands)
    axis = np.argmax(np.abs(np.array(COMMANDS)), 1).repeat(robots)  # the zero command scores vx
    falls, track = Falls(env), Tracking(commands, axis, seconds)
    run_policy(env, policy, seconds, [falls, track], desc=f"{env.cfg.terrain.mesh_type}, {env.num_envs} robots")

    def per(x):
        return x.reshape(len(COMMANDS), robots).mean(1)

    return {"err": per(track.err_sum / max(track.err_n, 1)), "fall": per(falls.detector.fallen.astype(float)),
            "stand": per(track.stand_time), "torque": per(track.torque_sum / track.steps),
            "limit_ended": per(track.limit_ended.astype(float))}


TERRAINS = (("flat", "plane"), ("rough", "heightfield"))


def protocol_overrides(mesh_type: str) -> list[str]:
    """The env of one terrain's rollout: that terrain, and no episode ending within it."""
    return [f"terrain.mesh_type={mesh_type}", "env.episode_length_s=1000"]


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
    lines = [f"{'terrain':8}{'command (vx, vy, yaw)':>24}{'err':>8}{'falls':>8}{'stand s':>9}{'|tau|':>8}"
             f"{'limit ends':>11}"]
    for terrain, r in results.items():
        for i, c in enumerate(COMMANDS):
            lines.append(f"{terrain:8}{str(tuple(float(x) for x in c)):>24}{r['err'][i]:>8.3f}{r['fall'][i]:>8.3f}"
                         f"{r['stand'][i]:>9.2f}{r['torque'][i]:>8.2f}{r['limit_ended'][i]:>11.3f}")
    lines.append(eval_line(results))
    return "\n".join(lines)


def eval_line(results: dict) -> str:
    """The protocol's machine-readable last line: the five figures the bars judge."""
    m = summary(results)
    return (f"eval: flat_vx_err={m['flat_vx_err']:.3f} rough_vx_err={m['rough_vx_err']:.3f} "
            f"fall_rate={m['fall_rate']:.3f} stand_up_s={m['stand_up_s']:.2f} yaw_err={m['yaw_err']:.3f}")


def mean_over_seeds(runs: list) -> dict:
    """The per-command figures averaged over `runs` (one protocol result per seed): every figure the bars judge
    is a mean of per-command figures, so `summary` of this is the mean of the runs' summaries."""
    return {terrain: {key: np.mean([run[terrain][key] for run in runs], axis=0) for key in runs[0][terrain]}
            for terrain in runs[0]}


def seed_spread(seeds: list, runs: list) -> str:
    """One line: each of the five figures' lowest and highest value over the seeds."""
    figures = [summary(run) for run in runs]
    ranges = " ".join(f"{key}={min(f[key] for f in figures):.3f}-{max(f[key] for f in figures):.3f}"
                      for key in figures[0])
    return f"over seeds {','.join(map(str, seeds))}: {ranges}"


def summary(results: dict) -> dict:
    """The five figures the bars judge: vx error on each terrain (the four vx commands), falls and stand-up
    over everything, yaw error over the two yaw commands on both terrains."""
    def both(key, idx):
        return float(np.mean([results[t][key][idx] for t in results]))

    return {"flat_vx_err": float(results["flat"]["err"][:4].mean()),
            "rough_vx_err": float(results["rough"]["err"][:4].mean()),
            "fall_rate": both("fall", slice(None)), "stand_up_s": both("stand", slice(None)),
            "yaw_err": both("err", slice(6, 8))}
