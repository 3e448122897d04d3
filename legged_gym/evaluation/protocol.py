"""The evaluation protocol's rollout and table: fixed commands, one batch, per-command figures.

For each terrain, `robots` robots per command for `seconds`, one non-zero
command component at a time (all commands in one batch). Per command: mean
tracking error of the commanded component over the last 80 % of the rollout,
fall rate (flipped, or base below 0.12 m for 1 s after standing), time to stand
up (base above 0.2 m; the rollout's length if never), mean |torque|.
"""

import time

import numpy as np
import torch

from legged_gym.metrics.falls import STAND_HEIGHT, FallDetector
from legged_gym.utils.progress import progress

COMMANDS = [(0.0, 0, 0), (0.5, 0, 0), (1.0, 0, 0), (1.5, 0, 0), (0, -0.3, 0), (0, 0.3, 0), (0, 0, -1.0), (0, 0, 1.0)]
SCORED_FRACTION = 0.8  # tracking is scored over the last 8 s of 10


def rollout(env, policy, robots: int, seconds: float) -> dict:
    """Per-command figures for one terrain; all commands in one batch."""
    commands = torch.tensor(COMMANDS, dtype=torch.float32).repeat_interleave(robots, 0)
    env.set_fixed_commands(commands)
    obs = env.get_observations()
    falls, t = FallDetector(env.num_envs, 0.0), 0.0
    stand_time = np.full(env.num_envs, seconds)
    err_sum, err_n, torque_sum, steps = np.zeros(env.num_envs), 0, np.zeros(env.num_envs), 0
    axis = np.argmax(np.abs(np.array(COMMANDS)), 1).repeat(robots)  # the zero command scores vx
    bar = progress(seconds, f"{env.cfg.terrain.mesh_type}, {env.num_envs} robots")
    while t < seconds - 1e-9:
        with torch.no_grad():
            obs, _, _, _ = env.step(policy(obs))
        t += env.step_dt
        falls.dt = env.step_dt
        height = env.base_height.numpy()
        falls.update(height, env.termination_flags["flipped"].numpy())
        stand_time = np.where((height > STAND_HEIGHT) & (stand_time == seconds) & (t > 0.5), t, stand_time)
        achieved = torch.stack([env.base_lin_vel[:, 0], env.base_lin_vel[:, 1], env.base_ang_vel[:, 2]], 1).numpy()
        if t >= seconds * (1 - SCORED_FRACTION):
            err_sum += np.abs(achieved - commands.numpy())[np.arange(env.num_envs), axis]
            err_n += 1
        torque_sum += env.actuator.tau.abs().mean(1).numpy()
        steps += 1
        bar.update(env.step_dt)
    bar.close()
    def per(x):
        return x.reshape(len(COMMANDS), robots).mean(1)

    return {"err": per(err_sum / max(err_n, 1)), "fall": per(falls.fallen.astype(float)),
            "stand": per(stand_time), "torque": per(torque_sum / steps)}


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
    lines = [f"{'terrain':8}{'command (vx, vy, yaw)':>24}{'err':>8}{'falls':>8}{'stand s':>9}{'|tau|':>8}"]
    for terrain, r in results.items():
        for i, c in enumerate(COMMANDS):
            lines.append(f"{terrain:8}{str(tuple(float(x) for x in c)):>24}{r['err'][i]:>8.3f}{r['fall'][i]:>8.3f}"
                         f"{r['stand'][i]:>9.2f}{r['torque'][i]:>8.2f}")
    flat, rough = results["flat"], results["rough"]

    def both(key, idx):
        return float(np.mean([results[t][key][idx] for t in results]))

    lines.append(f"eval: flat_vx_err={flat['err'][:4].mean():.3f} rough_vx_err={rough['err'][:4].mean():.3f} "
                 f"fall_rate={both('fall', slice(None)):.3f} stand_up_s={both('stand', slice(None)):.2f} "
                 f"yaw_err={both('err', slice(6, 8)):.3f}")
    return "\n".join(lines)
