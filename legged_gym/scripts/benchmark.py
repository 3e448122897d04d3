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

import torch

from legged_gym.envs import task_registry
from legged_gym.learning.distributed import ranks_from_env, share_work
from legged_gym.learning.speed import distributed_figures, env_physics_rate, learner_figures, raw_physics_rate
from legged_gym.utils.config import apply_overrides
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.memory import retain_freed_memory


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
