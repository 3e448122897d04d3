"""Where the time goes: raw mujoco.batch physics vs the full environment, same model and threads.

    python legged_gym/scripts/benchmark.py --task go2_sata --num_envs 4096 --steps 300

(a) raw: a `mujoco.batch.Batch` of the task's compiled model (terrain included),
    random torques within the motor bounds, one `step()` per physics step;
(b) env: the task's `step()` with random actions (actuator on every substep,
    observations, rewards, resets, randomization; no policy).
Both count physics steps per second over all environments. The env's physics
is not the same workload as (a): its resets put robots in the air for a while
(no contacts), so the ratio can exceed 1. The share of the env's wall time
spent inside `Batch.step` measures the env's own overhead directly. The last
line is machine-readable.
"""

import argparse
import resource
import sys
import time

import numpy as np
import torch
from mujoco import batch as mj_batch

from legged_gym.envs import task_registry
from legged_gym.utils.config import ConfigError


def raw_physics_rate(env, steps: int) -> float:
    """Batch steps/s from the env's current state, random torques within the env's torque limit."""
    sim = mj_batch.Batch(env.sim.model, env.num_envs, env.sim.threads)
    sim.bind("qpos")[:] = env.sim.qpos
    sim.bind("qvel")[:] = env.sim.qvel
    ctrl = sim.bind("ctrl")
    rng = np.random.default_rng(0)
    limit = env.growth.tau_limit
    torques = rng.uniform(-limit, limit, (16, env.num_envs, env.num_actions))
    sim.step()
    start = time.perf_counter()
    for i in range(steps):
        ctrl[:] = torques[i % 16]
        sim.step()
    return env.num_envs * steps / (time.perf_counter() - start)


def env_physics_rate(env, steps: int) -> tuple[float, float, float]:
    """Env physics steps/s, substeps per policy step, and the share of env time spent in Batch.step."""
    gen = torch.Generator().manual_seed(0)
    actions = torch.randn(16, env.num_envs, env.num_actions, generator=gen) * 3.0
    env.step(actions[0])
    physics = [0.0]
    sim_step = env.sim.step

    def timed_step():
        t = time.perf_counter()
        out = sim_step()
        physics[0] += time.perf_counter() - t
        return out

    env.sim.step = timed_step
    first = env.growth.step_count
    start = time.perf_counter()
    for i in range(steps):
        env.step(actions[i % 16])
    elapsed = time.perf_counter() - start
    env.sim.step = sim_step
    substeps = env.growth.step_count - first
    return env.num_envs * substeps / elapsed, substeps / steps, physics[0] / elapsed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="go2_sata")
    parser.add_argument("--num_envs", type=int, default=4096)
    parser.add_argument("--steps", type=int, default=300, help="policy steps of the env; raw runs the same physics steps")
    parser.add_argument("--sim_threads", type=int, default=0, help="mujoco.batch threads (0: all cores)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="config override")
    args = parser.parse_args(argv)
    try:
        overrides = [f"env.num_envs={args.num_envs}", f"sim.threads={args.sim_threads}", *args.set]
        env = task_registry.make_env(args.task, overrides=overrides)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    env_rate, substeps, physics_share = env_physics_rate(env, args.steps)
    raw_rate = raw_physics_rate(env, int(round(args.steps * substeps)))
    peak_gib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
    print(f"terrain={env.cfg.terrain.mesh_type} G={env.G:.3f} substeps_per_policy_step={substeps:.2f} "
          f"physics_share_of_env_step={physics_share:.3f} peak_rss_gib={peak_gib:.2f} diverged={env.diverged_count}")
    print(f"benchmark: raw_physics_steps_per_s={raw_rate:.0f} env_physics_steps_per_s={env_rate:.0f} "
          f"ratio={env_rate / raw_rate:.3f} threads={env.sim.threads} num_envs={env.num_envs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
