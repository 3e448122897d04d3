"""Where the time goes, as figures: the env's physics against raw `mujoco.batch` on the same model and
threads, and a training iteration against its physics and matrix-product floors (`floors.py`).
`scripts/benchmark.py` prints them."""

import time

import numpy as np
import torch
from mujoco import batch as mj_batch

from legged_gym.learning.distributed import DistributedRunner
from legged_gym.learning.floors import (RolloutPhysics, elementwise_floor, hidden_layers, matmul_flops,
                                       record_matmuls, replay_matmuls, time_iterations)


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
