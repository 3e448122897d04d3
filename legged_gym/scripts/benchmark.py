"""Where the time goes: raw mujoco.batch physics vs the full environment, same model and threads.

    python legged_gym/scripts/benchmark.py --task go2_sata --num_envs 4096 --steps 300
    python legged_gym/scripts/benchmark.py --task go2_sata --num_envs 4096 --learner

(a) raw: a `mujoco.batch.Batch` of the task's compiled model (terrain included),
    random torques within the motor bounds, one `step()` per physics step;
(b) env: the task's `step()` with random actions (actuator on every substep,
    observations, rewards, resets, randomization; no policy).
Both count physics steps per second over all environments. The env's physics
is not the same workload as (a): its resets put robots in the air for a while
(no contacts), so the ratio can exceed 1. The share of the env's wall time
spent inside `Batch.step` measures the env's own overhead directly. The last
line is machine-readable.

`--learner` times whole training iterations of the task's own runner instead
(rsl-rl's collection and learning times, median over `--iterations` after the
compiling ones) against two floors measured in the same run: the last rollout's
physics replayed with nothing but `Batch.step()` (its start state, its controls
substep by substep), and the update's matrix products replayed alone at their
shapes and precision; its first line adds the update's ELU work timed alone
(`elementwise_floor_s`). Under torchrun (`--num_envs` the total, shared
over the ranks) it prints, from rank 0, collection, the update's gradient
all-reduce and the rest of the update, without the floors.
"""

import argparse
import resource
import sys
import time

import numpy as np
import torch
from mujoco import batch as mj_batch

from legged_gym.envs import task_registry
from legged_gym.learning.distributed import DistributedRunner, ranks_from_env, share_work
from legged_gym.learning.floors import (RolloutPhysics, elementwise_floor, hidden_layers, matmul_flops,
                                       record_matmuls, replay_matmuls, time_iterations)
from legged_gym.utils.config import apply_overrides
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.memory import retain_freed_memory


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


def _returns(alg, env) -> None:
    with torch.inference_mode():  # as the runner computes them
        alg.compute_returns(env.get_observations())


def update_work(alg, train_cfg, num_envs: int) -> list[tuple[int, list[int], int]]:
    """(rows, hidden widths, steps) of the update's mini-batch steps: PPO's actor and critic, then the
    estimator's regression."""
    a, e = train_cfg.algorithm, train_cfg.estimator
    samples = num_envs * train_cfg.runner.num_steps_per_env
    ppo = hidden_layers(alg._raw_actor.mlp) + hidden_layers(alg._raw_critic.mlp)
    return [(samples // a.num_mini_batches, ppo, a.num_learning_epochs * a.num_mini_batches),
            (samples // e.num_mini_batches, hidden_layers(alg._raw_actor.estimator), e.num_epochs * e.num_mini_batches)]


def learner_figures(env, train_cfg, iterations: int) -> dict:
    """One iteration of the task's training against its physics and matrix-product floors."""
    runner = DistributedRunner(env, train_cfg.to_rsl_rl(env.cfg.obs_scales.lin_vel), None, "cpu")
    physics = RolloutPhysics(env.sim)
    collection, update, _ = time_iterations(runner, warmup=2, measured=iterations, after_each=physics.end_rollout)
    (physics_floor, replay_match), substeps = physics.replay(), physics.substeps
    alg = runner.alg
    compiled = alg.actor, alg.critic
    alg.actor, alg.critic = alg._raw_actor, alg._raw_critic  # the products as eager mode dispatches them
    alg.storage.step = alg.storage.num_transitions_per_env  # replay the last rollout
    calls = record_matmuls(lambda: (_returns(alg, env), alg.update()))
    alg.actor, alg.critic = compiled
    gemm_floor = replay_matmuls(calls)
    elementwise = elementwise_floor(update_work(alg, train_cfg, env.num_envs),
                                    compiled=train_cfg.runner.torch_compile_mode is not None,
                                    dtype=torch.bfloat16 if alg.use_mixed_precision else torch.float32)
    return {"collection_s": collection, "physics_floor_s": physics_floor,
            "collection_ratio": collection / physics_floor, "update_s": update, "gemm_floor_s": gemm_floor,
            "update_ratio": update / gemm_floor, "elementwise_floor_s": elementwise, "iteration_s": collection + update,
            "threads": torch.get_num_threads(), "num_envs": env.num_envs, "mixed_precision": alg.use_mixed_precision,
            "gemm_tflops": matmul_flops(calls) / gemm_floor / 1e12, "substeps_per_rollout": substeps,
            "replay_match": replay_match}


def distributed_figures(env, train_cfg, iterations: int) -> str:
    runner = DistributedRunner(env, train_cfg.to_rsl_rl(env.cfg.obs_scales.lin_vel), None, "cpu")
    collection, update, reduce = time_iterations(runner, warmup=2, measured=iterations)
    return (f"distributed: collection_s={collection:.3f} allreduce_s={reduce:.3f} update_rest_s={update - reduce:.3f} "
            f"iteration_s={collection + update:.3f} ranks={runner.gpu_world_size} threads={torch.get_num_threads()} "
            f"num_envs_per_rank={env.num_envs}")


def run_learner(args, env_overrides: list[str]) -> int:
    train_cfg = task_registry.get_train_cfg(args.task)
    apply_overrides(train_cfg, [s[len("train."):] for s in args.set if s.startswith("train.")])
    env_cfg = task_registry.get_env_cfg(args.task, [s for s in env_overrides if not s.startswith("train.")])
    ranks = ranks_from_env()
    share_work(ranks, env_cfg, train_cfg, sim_threads_given=args.sim_threads != 0)
    torch.manual_seed(train_cfg.seed)
    retain_freed_memory()  # as train.py does
    env = task_registry.make_env(args.task, env_cfg)
    if ranks.distributed:
        line = distributed_figures(env, train_cfg, args.iterations)
        if ranks.main:
            print(line)
        return 0
    f = learner_figures(env, train_cfg, args.iterations)
    print(f"terrain={env.cfg.terrain.mesh_type} G={env.G:.3f} substeps_per_rollout={f['substeps_per_rollout']:.0f} "
          f"replay_match={f['replay_match']:.3f} elementwise_floor_s={f['elementwise_floor_s']:.3f} "
          f"gemm_tflops={f['gemm_tflops']:.2f} mixed_precision={f['mixed_precision']} "
          f"compile={train_cfg.runner.torch_compile_mode}")
    keys = ("collection_s", "physics_floor_s", "collection_ratio", "update_s", "gemm_floor_s", "update_ratio",
            "iteration_s")
    print("learner: " + " ".join(f"{k}={f[k]:.3f}" for k in keys) + f" threads={f['threads']} num_envs={f['num_envs']}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="go2_sata")
    parser.add_argument("--num_envs", type=int, default=4096)
    parser.add_argument("--steps", type=int, default=300, help="policy steps of the env; raw runs the same physics steps")
    parser.add_argument("--sim_threads", type=int, default=0, help="mujoco.batch threads (0: all cores)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override ('train.' prefix: training config, with --learner)")
    parser.add_argument("--learner", action="store_true", help="time training iterations against their floors")
    parser.add_argument("--iterations", type=int, default=3, help="measured iterations of --learner")
    args = parser.parse_args(argv)
    try:
        overrides = [f"env.num_envs={args.num_envs}", f"sim.threads={args.sim_threads}", *args.set]
        if args.learner:
            return run_learner(args, overrides)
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
