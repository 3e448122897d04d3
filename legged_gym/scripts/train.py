"""Train a task with rsl-rl's OnPolicyRunner (unmodified).

    python legged_gym/scripts/train.py --task=go2_sata [--num_envs N] [--max_iterations N] [--resume [--widen]]

A run goes to logs/<experiment>/<date_time>_<run_name>/: checkpoints model_<it>.pt
(with the estimator, its optimizer and the growth step), the resolved configs
env.yaml and train.yaml, and TensorBoard events (`tensorboard --logdir logs`).
`--resume` loads the latest run's last checkpoint (or --load_run/--checkpoint)
into a new run folder and continues the iteration count and the G(t) curve;
with `--widen` the checkpoint may come from a task whose observation this one's
extends at its end (go2_sata_robot -> go2_sata_robot_sent): the new inputs
start with zero weights (learning/warm_start.py).
`--profile <file>` trains for the Go2 a robot profile describes (identify_go2.py):
its joints centre the joint randomization and its latency the latency range, for
a fine-tune, e.g. `--resume --load_run resources/policies/go2_sata_robot/training
--max_iterations 100` (docs/identification.md).
Ctrl-C and SIGTERM (a scheduler's preemption) save a checkpoint of the current
iteration before exiting.

Under torchrun (README, "Training on several processes or machines") each rank
simulates its share of --num_envs, rank 0 logs and saves, and every rank stops
at the same iteration.
"""

import signal
import sys

import torch

from legged_gym.envs import task_registry
from legged_gym.evaluation.conditions import profile_training_overrides
from legged_gym.learning.distributed import (DistributedRunner, StopRequest, TrainingStopped, end_process_group,
                                             ranks_from_env, share_work)
from legged_gym.learning.warm_start import load_widened
from legged_gym.utils import cli
from legged_gym.utils.config import apply_overrides, dump_yaml
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.memory import retain_freed_memory
from legged_gym.utils.runs import LOG_ROOT, find_checkpoint, load_checkpoint, new_run_dir, resolve_device


def parse_args(argv=None):
    p = cli.parser(__doc__.split("\n")[0])
    p.add_argument("--max_iterations", type=int, help="learning iterations to run (default: the task's)")
    p.add_argument("--resume", action="store_true", help="continue from a checkpoint")
    p.add_argument("--widen", action="store_true",
                   help="with --resume: the checkpoint's observation lacks terms appended to this task's; "
                        "they start with zero weights")
    p.add_argument("--log_root", default=str(LOG_ROOT), help="folder of the experiments (default: logs/ here)")
    p.add_argument("--profile", help="a robot profile (identify_go2.py): train for that Go2's joints and latency")
    return p.parse_args(argv)


def setup(args):
    """Configs, env, run folder and runner; raises ConfigError on user mistakes."""
    env_cfg = task_registry.get_env_cfg(args.task)
    train_cfg = task_registry.get_train_cfg(args.task)
    if args.profile:  # before the command line's own --set, which may refine it
        apply_overrides(env_cfg, profile_training_overrides(args.profile))
    cli.apply_args(args, env_cfg, train_cfg)
    ranks = ranks_from_env()
    share_work(ranks, env_cfg, train_cfg, sim_threads_given=args.sim_threads is not None)
    if args.max_iterations is not None:
        if args.max_iterations < 1:
            raise ConfigError(f"--max_iterations must be at least 1, got {args.max_iterations}.")
        train_cfg.runner.max_iterations = args.max_iterations
    device = resolve_device(args.rl_device)
    if ranks.distributed and device == "cuda":
        device = f"cuda:{ranks.local_rank}"  # each rank its own GPU
    if args.widen and not args.resume:
        raise ConfigError("--widen widens the checkpoint --resume loads; add --resume (and --load_run).")
    experiment = train_cfg.runner.experiment_name
    resume_from = find_checkpoint(args.log_root, experiment, args.load_run, args.checkpoint) if args.resume else None
    torch.manual_seed(train_cfg.seed)
    retain_freed_memory()
    env = task_registry.make_env(args.task, env_cfg, device=device)
    log_dir = None
    if ranks.main:
        log_dir = new_run_dir(args.log_root, experiment, train_cfg.runner.run_name)
        dump_yaml(env_cfg, log_dir / "env.yaml")
        dump_yaml(train_cfg, log_dir / "train.yaml")
    runner = DistributedRunner(env, train_cfg.to_rsl_rl(env_cfg.obs_scales.lin_vel),
                               None if log_dir is None else str(log_dir), device)
    runner.alg.stop_request = StopRequest(ranks, device)
    if resume_from is not None:
        if args.widen:
            load_widened(runner, resume_from, env.num_obs, env.get_observations()["critic"].shape[1])
        else:
            load_checkpoint(runner, resume_from)
        print(f"Resumed from {resume_from} at iteration {runner.current_learning_iteration}, G = {env.G:.4f}")
    return runner, train_cfg, log_dir


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        runner, train_cfg, log_dir = setup(args)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    end = runner.current_learning_iteration + train_cfg.runner.max_iterations  # rsl-rl counts on from a resume
    try:
        runner.learn(train_cfg.runner.max_iterations, init_at_random_ep_len=True)
    except KeyboardInterrupt:
        return save_and_exit(runner, log_dir, signal.SIGINT, end)
    except TrainingStopped as stop:
        return save_and_exit(runner, log_dir, stop.signum, end)
    except RuntimeError as err:  # torch.distributed's errors when another rank is lost or times out
        if not runner.is_distributed:
            raise
        print(f"error: rank {runner.gpu_global_rank} lost the other ranks ({str(err).splitlines()[0]}); the job "
              "stops. The other ranks' output says why; resume from the last checkpoint with --resume.",
              file=sys.stderr)
        return 1
    finally:
        end_process_group()
    if log_dir is not None:
        print(f"Run saved in {log_dir}")
    return 0


def save_and_exit(runner, log_dir, signum: int, end: int) -> int:
    """Save the current iteration (rank 0), say how to finish the run (`--max_iterations` counts iterations
    from the resumed one, so the rest of this run is `end` less it), exit 128 + the signal's number."""
    if log_dir is not None:
        it = runner.current_learning_iteration
        path = log_dir / f"model_{it}.pt"
        runner.save(str(path))
        if runner.logger.writer is not None:
            runner.logger.writer.flush()
        name = signal.Signals(signum).name
        print(f"\nStopped by {name}: saved {path}. Finish the run (iterations {it}-{end - 1}) with --resume "
              f"--load_run {log_dir.name} --max_iterations {end - it}", file=sys.stderr)
    return 128 + signum


if __name__ == "__main__":
    sys.exit(main())
